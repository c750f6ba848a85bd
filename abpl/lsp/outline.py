"""Document symbols: the outline of a program (types with their members, objects, groups,
actions with their parameters, goals)."""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.lsp.index import Index, Symbol


@dataclass
class Node:
    symbol: Symbol
    children: list[Node] = field(default_factory=list)


def outline(index: Index, file: str) -> list[Node]:
    symbols, _ = index.in_file(file)
    nodes = {id(s): Node(s) for s in symbols if s.kind != "module"}
    roots: list[Node] = []
    for s in symbols:
        node = nodes.get(id(s))
        if node is None:
            continue
        parent = nodes.get(id(s.parent)) if s.parent is not None else None
        (parent.children if parent is not None else roots).append(node)
    return roots
