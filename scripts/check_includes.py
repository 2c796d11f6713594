#!/usr/bin/env python3
"""Checks that the quoted includes of the C++ sources form no circle.

Builds the graph of `#include "..."` lines over every .hpp/.cpp below native/ (or the folder
given), each include resolved as the compiler does here: beside the including file first, then in
include/, src/ and testing/ of that folder. Exits 1 naming every circle found (one per strongly
connected set of headers) and every quoted include that resolves to no file; 0 otherwise.

    scripts/check_includes.py [NATIVE_DIR]
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

INCLUDE = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.MULTILINE)
SEARCH = ("include", "src", "testing")  # the include directories CMakeLists.txt gives
SUFFIXES = {".hpp", ".h", ".cpp", ".cc", ".hh"}


def include_graph(root: Path) -> tuple[dict[Path, list[Path]], list[str]]:
    """{file: files it includes}, and the includes that resolve to no file."""
    graph: dict[Path, list[Path]] = {}
    unresolved = []
    for path in sorted(p for p in root.rglob("*") if p.suffix in SUFFIXES and p.is_file()):
        edges = []
        for name in INCLUDE.findall(path.read_text(encoding="utf-8", errors="replace")):
            candidates = [path.parent / name] + [root / d / name for d in SEARCH]
            found = next((c.resolve() for c in candidates if c.is_file()), None)
            if found is None:
                unresolved.append(f'{path.relative_to(root)}: #include "{name}" is no file')
            else:
                edges.append(found)
        graph[path.resolve()] = edges
    return graph, unresolved


def cycles(graph: dict[Path, list[Path]]) -> list[list[Path]]:
    """One circle through each strongly connected set of more than one file (or a file that
    includes itself), by Tarjan's algorithm, iteratively so that deep chains need no recursion."""
    index: dict[Path, int] = {}
    low: dict[Path, int] = {}
    on_stack: set[Path] = set()
    stack: list[Path] = []
    found = []
    for start in graph:
        if start in index:
            continue
        work = [(start, iter(graph.get(start, ())))]
        index[start] = low[start] = len(index)
        stack.append(start), on_stack.add(start)
        while work:
            node, edges = work[-1]
            nxt = next(edges, None)
            if nxt is not None:
                if nxt not in index:
                    index[nxt] = low[nxt] = len(index)
                    stack.append(nxt), on_stack.add(nxt)
                    work.append((nxt, iter(graph.get(nxt, ()))))
                elif nxt in on_stack:
                    low[node] = min(low[node], index[nxt])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[node])
            if low[node] == index[node]:
                component = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    component.append(member)
                    if member == node:
                        break
                if len(component) > 1 or node in graph.get(node, ()):
                    found.append(circle_in(set(component), graph))
    return found


def circle_in(component: set[Path], graph: dict[Path, list[Path]]) -> list[Path]:
    """A shortest circle from the component's first file (by name) back to it, inside it."""
    first = min(component)
    previous: dict[Path, Path] = {}
    frontier = [first]
    while frontier:
        following = []
        for node in frontier:
            for nxt in graph.get(node, ()):
                if nxt == first:
                    path = [node]
                    while path[-1] != first:
                        path.append(previous[path[-1]])
                    return [first, *reversed(path[:-1]), first]
                if nxt in component and nxt not in previous:
                    previous[nxt] = node
                    following.append(nxt)
        frontier = following
    return [first, first]


def main(argv: list[str]) -> int:
    root = Path(argv[1] if len(argv) > 1 else Path(__file__).resolve().parent.parent / "native").resolve()
    if not root.is_dir():
        print(f"check_includes: {root} is no folder", file=sys.stderr)
        return 2
    graph, unresolved = include_graph(root)
    circles = cycles(graph)
    for line in unresolved:
        print(line)
    for circle in circles:
        print("include circle: " + " -> ".join(str(p.relative_to(root)) for p in circle))
    if not (circles or unresolved):
        print(f"no include circle among {len(graph)} files under {root}")
    return 1 if circles or unresolved else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
