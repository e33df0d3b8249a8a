#!/usr/bin/env python3
"""Prints the include graph between the folders of the library (pipeline/) and fails on a cycle.

Each folder holding sources is a node (pipeline/detection/signals, pipeline/core, ...); an arrow
A -> B means a file directly in A includes a header of B. Usage: folder-include-graph.py [root]
[--under detection]. Exit 1 when some folder reaches itself, with the cycle printed.
"""
import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def graph(library: Path):
    edges = {}
    for source in sorted(library.rglob("*")):
        if source.suffix not in (".hpp", ".cpp", ".h"):
            continue
        folder = source.parent.relative_to(library).as_posix()
        targets = edges.setdefault(folder, set())
        for header in INCLUDE.findall(source.read_text(errors="replace")):
            target = (library / header).parent
            if (library / header).exists() and target.relative_to(library).as_posix() != folder:
                targets.add(target.relative_to(library).as_posix())
    return edges


def find_cycle(edges):
    state, stack = {}, []

    def visit(node):
        state[node] = 1
        stack.append(node)
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = 2
        return None

    for node in sorted(edges):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def main():
    args = sys.argv[1:]
    under = None
    if "--under" in args:
        under = args[args.index("--under") + 1]
        del args[args.index("--under"):args.index("--under") + 2]
    root = Path(args[0]) if args else Path(__file__).resolve().parent.parent
    edges = graph(root / "pipeline")
    for folder in sorted(edges):
        if under and not folder.startswith(under):
            continue
        print(f"{folder} -> {', '.join(sorted(edges[folder])) or '(nothing)'}")
    cycle = find_cycle(edges)
    if cycle:
        print("cycle: " + " -> ".join(cycle))
        return 1
    print("no cycle")
    return 0


if __name__ == "__main__":
    sys.exit(main())
