#!/usr/bin/env python3
"""Fails when a function in the team play (`src/strategy/`) runs longer than 80 lines, tests
aside: its stages stay small enough to read at once. Counts from the `fn` line to the line of
its closing brace, by matching braces outside strings, chars and comments."""
import glob, re, sys

LIMIT = 80
FN = re.compile(r"^\s*(pub(\([^)]*\))?\s+)?(const\s+)?fn\s+(\w+)")

def code_only(line):
    # Drop a line comment and the contents of string and char literals.
    line = re.sub(r'"(\\.|[^"\\])*"', '""', line)
    line = re.sub(r"'(\\.|[^'\\])'", "''", line)
    return line.split("//")[0]

long = []
for path in sorted(glob.glob("src/strategy/**/*.rs", recursive=True)):
    lines = open(path).read().split("\n")
    # Tests are not the stages.
    end = next((i for i, l in enumerate(lines) if l.startswith("#[cfg(test)]")), len(lines))
    i = 0
    while i < end:
        m = FN.match(lines[i])
        if not m:
            i += 1
            continue
        depth, opened, j = 0, False, i
        while j < end:
            c = code_only(lines[j])
            if not opened and ";" in c and "{" not in c:
                break  # a declaration without a body
            depth += c.count("{") - c.count("}")
            opened = opened or "{" in c
            if opened and depth <= 0:
                break
            j += 1
        n = j - i + 1
        if n > LIMIT:
            long.append(f"{path}:{i + 1}: fn {m.group(4)} is {n} lines")
        i += 1
if long:
    print(f"functions in src/strategy/ longer than {LIMIT} lines:\n  " + "\n  ".join(long))
    sys.exit(1)
print(f"every function in src/strategy/ is at most {LIMIT} lines")
