#!/usr/bin/env python3
"""Import cycles between the top-level modules of crates/seafrost/src.

Each file belongs to its top-level module (`water/reflection.rs` -> `water`, `lib.rs` is the
crate root and ignored). Every `crate::NAME` in code (comments and doc comments ignored) is an
edge from the file's module to NAME. Prints the edges, the cycles (strongly connected
components of more than one module), and exits 1 if there is any cycle.

    python3 scripts/module_cycles.py [crates/seafrost/src]
"""
import os
import re
import sys

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
    os.path.dirname(__file__), "..", "crates", "seafrost", "src")
root = os.path.normpath(root)
edges = {}
for dirpath, _, files in os.walk(root):
    for f in files:
        if not f.endswith(".rs"):
            continue
        path = os.path.join(dirpath, f)
        rel = os.path.relpath(path, root)
        parts = rel.split(os.sep)
        if parts == ["lib.rs"]:
            continue
        module = parts[0][:-3] if len(parts) == 1 else parts[0]
        src = open(path, encoding="utf-8").read()
        # Drop comments (line comments, doc comments) and string literals.
        src = re.sub(r"//[^\n]*", "", src)
        src = re.sub(r'"(\\.|[^"\\])*"', '""', src)
        # Test modules count too: a cycle through tests is still a cycle of the build.
        for m in re.finditer(r"\bcrate::([a-z_][a-z0-9_]*)\b(?!\s*!)", src):
            target = m.group(1)
            if target != module:
                edges.setdefault(module, set()).add(target)

modules = sorted(set(edges) | {t for ts in edges.values() for t in ts})
# Tarjan's strongly connected components.
index, low, on, stack, sccs = {}, {}, set(), [], []
counter = [0]
def visit(v):
    index[v] = low[v] = counter[0]; counter[0] += 1
    stack.append(v); on.add(v)
    for w in sorted(edges.get(v, ())):
        if w not in index:
            visit(w); low[v] = min(low[v], low[w])
        elif w in on:
            low[v] = min(low[v], index[w])
    if low[v] == index[v]:
        comp = []
        while True:
            w = stack.pop(); on.discard(w); comp.append(w)
            if w == v:
                break
        sccs.append(sorted(comp))
sys.setrecursionlimit(10000)
for v in modules:
    if v not in index:
        visit(v)
for m in modules:
    print(f"{m:12} -> {', '.join(sorted(edges.get(m, ())))}")
cycles = [c for c in sccs if len(c) > 1]
print(f"\nimport cycles between modules: {len(cycles)}")
for c in cycles:
    print("  cycle:", " <-> ".join(c))
    for a in c:
        for b in sorted(edges.get(a, ())):
            if b in c:
                print(f"    {a} -> {b}")
sys.exit(1 if cycles else 0)
