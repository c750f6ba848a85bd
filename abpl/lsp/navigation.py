"""Go to definition, find references and rename: a symbol's declaration and its uses."""

from __future__ import annotations

from collections.abc import Iterable

from abpl.diagnostics import Span
from abpl.keywords import RESERVED
from abpl.lsp.index import Index, Symbol

_BUILTIN_NAMES = {"bool", "Object"}


class RenameError(ValueError):
    """A rename that cannot be done; the message says why."""


def references(sym: Symbol, indexes: Iterable[Index], include_declaration: bool) -> list[Span]:
    """Every use of `sym` in the given indexes (the program's and the recipes on it)."""
    out: list[Span] = [sym.name_span] if include_declaration and sym.kind != "module" else []
    seen = set()
    for index in indexes:
        for ref in index.uses(sym):
            key = (ref.span.file, ref.span.line, ref.span.column)
            if key not in seen:
                seen.add(key)
                out.append(ref.span)
    return sorted(out, key=lambda s: (s.file, s.line, s.column))


def rename_spans(
    sym: Symbol, indexes: Iterable[Index], new_name: str, read_only: Iterable[str]
) -> list[Span]:
    """The spans to rewrite to rename `sym`; raises RenameError when it cannot be done."""
    if not new_name.isidentifier() or not new_name.isascii():
        raise RenameError(f"`{new_name}` is not a name")
    if new_name in RESERVED or new_name in _BUILTIN_NAMES:
        raise RenameError(f"`{new_name}` is a reserved word")
    if sym.kind == "module":
        raise RenameError("an import names a file; rename the file instead")
    indexes = list(indexes)
    if new_name != sym.name and indexes and _taken(sym, indexes[0], new_name):
        raise RenameError(f"`{new_name}` is already declared where `{sym.name}` is")
    frozen = [str(p) for p in read_only]
    spans = references(sym, indexes, include_declaration=True)
    for span in spans:
        if any(span.file.startswith(p) for p in frozen):
            raise RenameError(
                f"`{sym.name}` is declared or used in the standard library, which is read-only"
            )
    return spans


def _taken(sym: Symbol, index: Index, name: str) -> bool:
    """Would `name` clash with a declaration in the namespace of `sym`?"""
    if sym.kind == "type":
        return name in index.types
    if sym.kind == "action":
        return name in index.actions
    if sym.kind == "parameter":
        scope = next((s for s in index.scopes if sym.parent and s.span == sym.parent.span), None)
        return scope is not None and name in scope.params
    if sym.kind in ("object", "group", "property"):
        if sym.parent is None:
            return name in index.top
        owner = sym.parent.value_type
        return owner is not None and owner.member(name) is not None
    return False
