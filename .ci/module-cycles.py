#!/usr/bin/env python3
"""Fails when the library's top-level modules import each other in a cycle (issue 10): every
`crate::x` in a module's code (comments aside) is an edge from that module to `x`."""
import collections, glob, re, sys

edges = collections.defaultdict(set)
for path in glob.glob("src/**/*.rs", recursive=True):
    if path.startswith("src/bin/"):
        continue
    top = path[len("src/"):].split("/")[0].removesuffix(".rs")
    code = "\n".join(l for l in open(path) if not l.strip().startswith("//"))
    edges[top] |= {m for m in re.findall(r"crate::(\w+)", code) if m != top}

cycles = set()
def walk(node, stack):
    for nxt in sorted(edges.get(node, ())):
        if nxt in stack:
            cycles.add(" -> ".join(stack[stack.index(nxt):] + [nxt]))
        else:
            walk(nxt, stack + [nxt])
for m in sorted(edges):
    walk(m, [m])
if cycles:
    print("import cycles among the library's modules:\n  " + "\n  ".join(sorted(cycles)))
    sys.exit(1)
print(f"no import cycle among the library's {len(edges)} top-level modules")
