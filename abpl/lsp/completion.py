"""Completion: members after `.`, types where a type is written, actions after `step`, and
the names in scope elsewhere. It reads the text before the cursor, which need not parse, and
resolves it in the latest index that did."""

from __future__ import annotations

import re
from dataclasses import dataclass

from abpl.keywords import RESERVED
from abpl.lsp.index import Index, Symbol

_NAME = r"[A-Za-z_]\w*(?:-\w+)*"
_PATH_BEFORE_DOT = re.compile(rf"({_NAME}(?:\s*(?:\.\s*{_NAME}|\[\s*\d+\s*\]))*)\s*\.\s*(\w*)$")
_TYPE_PLACES = (
    re.compile(r"\b(?:property|object|group)\s*\(\s*(\w*)$"),  # property(T / object o(T
    re.compile(rf"\b(?:object|group)\s+{_NAME}\s*\(\s*(\w*)$"),
    re.compile(rf"\btype\s+{_NAME}\s*:\s*(\w*)$"),
    re.compile(rf"[(,]\s*{_NAME}\s*\(\s*(\w*)$"),  # a parameter: action a(p(T
)
_STEP = re.compile(r"^\s*step\s+(\w*)$")


@dataclass(frozen=True)
class Item:
    label: str
    kind: str  # a Symbol kind, or "keyword"
    detail: str = ""


def complete(index: Index | None, file: str, line: int, before: str, recipe: bool) -> list[Item]:
    """Completions at a 1-based line whose text up to the cursor is `before`."""
    if index is None:
        return [Item(k, "keyword") for k in sorted(RESERVED)] if not recipe else []
    m = _STEP.search(before)
    if m is not None:
        return [_item(s) for s in sorted(index.actions.values(), key=lambda s: s.name)]
    for pattern in _TYPE_PLACES:
        if pattern.search(before):
            items = [_item(s) for s in sorted(index.types.values(), key=lambda s: s.name)]
            items.append(Item("Object", "type", "the root type"))
            if "property" in before:
                items.append(Item("bool", "type", "True or False"))
            return items
    m = _PATH_BEFORE_DOT.search(before)
    if m is not None:
        names = _parts(m.group(1))
        t = index.type_after(names, index.scope_at(file, line))
        if t is None:
            return []
        return [_item(s) for s in index.member_symbols(t)]
    scope = index.scope_at(file, line)
    symbols: list[Symbol] = list(scope.params.values()) if scope else []
    symbols += sorted(index.top.values(), key=lambda s: s.name)
    items = [_item(s) for s in symbols]
    if not recipe:
        items += [Item(k, "keyword") for k in sorted(RESERVED)]
    return items


def _parts(path: str) -> list[str | int]:
    out: list[str | int] = []
    for tok in re.findall(rf"{_NAME}|\d+", path):
        out.append(int(tok) if tok.isdigit() else tok)
    return out


def _item(sym: Symbol) -> Item:
    return Item(sym.name, sym.kind, sym.detail)
