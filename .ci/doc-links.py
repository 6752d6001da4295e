#!/usr/bin/env python3
"""The docs hold together: every relative link and anchor in README.md and the book (docs/src)
resolves, every page of the book is in its SUMMARY, every `docs/src/...` path the code names
exists, and nothing in the repository points outside it (a design file, a sibling folder)."""
import glob, os, re, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
os.chdir(ROOT)
problems = []

def anchor(heading):
    # mdBook's ids: lower case, spaces to '-', everything but letters, digits, '-' and '_' gone.
    h = re.sub(r"`|\*\*|\*", "", heading.strip().lower())
    h = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", h)
    return re.sub(r"[^\w\- ]", "", h).replace(" ", "-")

def anchors_of(path):
    text = open(path, encoding="utf-8").read()
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    found, seen = set(), {}
    for h in re.findall(r"^#{1,6}\s+(.*)$", text, re.M):
        a = anchor(h)
        n = seen.get(a, 0)
        found.add(a if n == 0 else f"{a}-{n}")
        seen[a] = n + 1
    return found

LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")
pages = ["README.md"] + sorted(glob.glob("docs/src/**/*.md", recursive=True))
for page in pages:
    text = open(page, encoding="utf-8").read()
    body = re.sub(r"```.*?```", "", text, flags=re.S)
    body = re.sub(r"`[^`\n]*`", "", body)
    for target in LINK.findall(body):
        if re.match(r"^[a-z]+:", target):
            continue  # a URL: not checked offline
        path, _, frag = target.partition("#")
        dest = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
        if not os.path.abspath(dest).startswith(ROOT + os.sep):
            problems.append(f"{page}: {target} points outside the repository")
            continue
        if not os.path.exists(dest):
            problems.append(f"{page}: {target}: no such file")
            continue
        if frag and dest.endswith(".md") and frag not in anchors_of(dest):
            problems.append(f"{page}: {target}: no heading #{frag} in {dest}")

summary = open("docs/src/SUMMARY.md", encoding="utf-8").read()
listed = {os.path.normpath(os.path.join("docs/src", t)) for t in LINK.findall(summary)}
for page in glob.glob("docs/src/**/*.md", recursive=True):
    if page != "docs/src/SUMMARY.md" and os.path.normpath(page) not in listed:
        problems.append(f"{page} is not in docs/src/SUMMARY.md")

tracked = subprocess.run(["git", "ls-files"], capture_output=True, text=True).stdout.split()
for f in tracked:
    if f.startswith(("fuzz/corpus/", "docs/src/")) and not f.endswith(".md"):
        continue
    if f == ".ci/doc-links.py":
        continue
    try:
        text = open(f, encoding="utf-8").read()
    except (UnicodeDecodeError, IsADirectoryError, FileNotFoundError):
        continue
    for m in re.findall(r"docs/src/[\w./-]+\.md", text):
        if not os.path.exists(m):
            problems.append(f"{f}: names {m}, which does not exist")
    if re.search(r"\bDESIGN\b|\.\./shared\b", text):
        problems.append(f"{f}: refers to a design file or folder outside the repository")

if problems:
    print("the docs do not hold together:\n  " + "\n  ".join(problems))
    sys.exit(1)
print(f"docs: {len(pages)} pages, every link, anchor and docs path resolves")
