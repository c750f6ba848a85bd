"""Semantic tokens: each name classified by what it declares or refers to, and comments."""

from __future__ import annotations

from abpl.diagnostics import Span
from abpl.lsp.index import Index
from abpl.syntax import ast

TOKEN_TYPES = ("type", "property", "variable", "function", "parameter", "namespace", "comment")
TOKEN_MODIFIERS = ("declaration", "defaultLibrary")
_BY_KIND = {
    "type": "type",
    "property": "property",
    "object": "variable",
    "group": "variable",
    "action": "function",
    "goal": "function",
    "relation": "function",
    "parameter": "parameter",
    "module": "namespace",
}


def semantic_tokens(
    index: Index | None,
    tree: ast.Program | ast.Recipe | None,
    file: str,
    lines: list[str],
    units,
    stdlib_prefix: str | None,
) -> list[int]:
    """The protocol's relative encoding; `units(text)` counts the client's code units."""
    raw: list[tuple[int, int, int, int, int]] = []  # line0, start char, length chars, type, mods

    def add(span: Span, kind: str, mods: int) -> None:
        if span.line != span.end_line:
            return
        raw.append(
            (
                span.line - 1,
                span.column - 1,
                span.end_column - span.column,
                TOKEN_TYPES.index(kind),
                mods,
            )
        )

    if index is not None:
        symbols, refs = index.in_file(file)
        for s in symbols:
            if s.kind != "module":
                add(s.name_span, _BY_KIND[s.kind], 1)
        for r in refs:
            lib = stdlib_prefix is not None and r.target.span.file.startswith(stdlib_prefix)
            add(r.span, _BY_KIND[r.target.kind], 2 if lib else 0)
    if tree is not None:
        for c in tree.comments:
            s = c.span
            for i, text in enumerate(c.text.split("\n")):
                col = s.column - 1 if i == 0 else 0
                raw.append((s.line - 1 + i, col, len(text), TOKEN_TYPES.index("comment"), 0))
    raw.sort()
    data: list[int] = []
    prev_line = prev_start = 0
    last_end = (-1, -1)
    for line, start, length, kind, mods in raw:
        if (line, start) < last_end or length <= 0:
            continue  # overlapping tokens are not allowed
        text = lines[line] if 0 <= line < len(lines) else ""
        u_start = units(text[:start])
        u_len = units(text[start : start + length])
        delta_line = line - prev_line
        data += [delta_line, u_start - (prev_start if delta_line == 0 else 0), u_len, kind, mods]
        prev_line, prev_start = line, u_start
        last_end = (line, start + length)
    return data
