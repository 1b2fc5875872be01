"""The import graph between the project's modules, read from the source with
``ast``: module and import counts, cycles, and imports against the layers.

Layers: ``surfacing`` (0) <- ``landmarks``, ``patterns`` (1) <- ``scanblock``
(2); a module may import from its own package or a lower layer only.

Run: ``python docs/import_graph.py [ROOT]``; ``tests/test_architecture.py``
asserts the same rules.
"""
from __future__ import annotations
import ast
import sys
from pathlib import Path

PACKAGES = ("surfacing", "landmarks", "patterns", "scanblock")
LAYER = {"surfacing": 0, "landmarks": 1, "patterns": 1, "scanblock": 2}

def modules(root: Path) -> dict[str, Path]:
    out = {}
    for pkg in PACKAGES:
        for path in sorted((root / pkg).rglob("*.py")):
            rel = path.relative_to(root).with_suffix("")
            parts = list(rel.parts)
            if parts[-1] == "__init__":
                parts = parts[:-1]
            out[".".join(parts)] = path
    return out

def resolve(name: str, mods: dict) -> str | None:
    while name:
        if name in mods:
            return name
        name = name.rpartition(".")[0]
    return None

def graph(root: Path):
    mods = modules(root)
    edges, inner = set(), 0
    for mod, path in mods.items():
        tree = ast.parse(path.read_text())
        is_pkg = path.name == "__init__.py"
        base = mod if is_pkg else mod.rpartition(".")[0]
        for node in ast.walk(tree):
            targets = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    b = base
                    for _ in range(node.level - 1):
                        b = b.rpartition(".")[0]
                    src = f"{b}.{node.module}" if node.module else b
                else:
                    src = node.module or ""
                targets = [src] + [f"{src}.{a.name}" for a in node.names]
            else:
                continue
            hit = False
            for t in targets:
                r = resolve(t, mods)
                if r and r != mod:
                    edges.add((mod, r)); hit = True
            if hit and not _toplevel(tree, node):
                inner += 1
    return mods, edges, inner

def _toplevel(tree, node):
    for n in tree.body:
        if n is node:
            return True
        if isinstance(n, (ast.If, ast.Try)):
            for sub in ast.walk(n):
                if sub is node:
                    return True
    return False

def cycles(mods, edges):
    adj = {m: set() for m in mods}
    for a, b in edges:
        adj[a].add(b)
    # Tarjan SCC
    index, low, stack, on, out, i = {}, {}, [], set(), [], [0]
    sys.setrecursionlimit(10000)
    def strong(v):
        index[v] = low[v] = i[0]; i[0] += 1; stack.append(v); on.add(v)
        for w in adj[v]:
            if w not in index:
                strong(w); low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop(); on.discard(w); comp.append(w)
                if w == v: break
            if len(comp) > 1: out.append(sorted(comp))
    for v in mods:
        if v not in index: strong(v)
    return out

if __name__ == "__main__":
    root = Path(sys.argv[1] if len(sys.argv) > 1 else ".")
    mods, edges, inner = graph(root)
    pk = lambda m: m.split(".")[0]
    up = [(a, b) for a, b in edges if LAYER[pk(b)] > LAYER[pk(a)] or (pk(a) != pk(b) and LAYER[pk(a)] == LAYER[pk(b)])]
    print(f"modules {len(mods)}  internal imports {len(edges)}  imports inside functions {inner}")
    for c in cycles(mods, edges): print("cycle:", " <-> ".join(c))
    for a, b in sorted(up): print("upward/sideways:", a, "->", b)
    pkg_edges = sorted({(pk(a), pk(b)) for a, b in edges if pk(a) != pk(b)})
    print("package edges:", pkg_edges)
