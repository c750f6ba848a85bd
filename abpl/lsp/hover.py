"""Hover: what a name is (its declaration, type, default, size, signature, doc comment), and
the long explanation of a diagnostic code."""

from __future__ import annotations

import re

from abpl.diagnostics import Diagnostic
from abpl.diagnostics.codes import CODES
from abpl.diagnostics.explain import explanation
from abpl.lsp.index import Index, Ref, Symbol

_CODE = re.compile(r"[EW]\d{4}")


def hover_text(
    index: Index | None,
    diagnostics: tuple[Diagnostic, ...],
    line_text: str,
    file: str,
    line: int,
    column: int,
) -> str | None:
    """Markdown for the hover at a 1-based position, or None when there is nothing to say."""
    parts: list[str] = []
    code = _code_at(line_text, column)
    if code is not None:
        parts.append(explain_markdown(code))
    elif index is not None:
        hit = index.at(file, line, column)
        if hit is not None:
            parts.append(describe(*hit))
    for diag in diagnostics:
        s = diag.span
        if s is None or s.file != file or not s.line <= line <= s.end_line:
            continue
        if (line == s.line and column < s.column) or (line == s.end_line and column > s.end_column):
            continue
        parts.append(f"**{diag.severity.value}[{diag.code}]**: {diag.message}")
        if code is None:
            parts.append(explain_markdown(diag.code))
    return "\n\n---\n\n".join(parts) if parts else None


def _code_at(line_text: str, column: int) -> str | None:
    for m in _CODE.finditer(line_text):
        if m.start() < column <= m.end() + 1 and m.group(0) in CODES:
            return m.group(0)
    return None


def explain_markdown(code: str) -> str:
    info = CODES.get(code)
    title = f"**{code}**: {info.title}" if info else f"**{code}**"
    text = explanation(code)
    return f"{title}\n\n{text}" if text else title


def describe(sym: Symbol, ref: Ref | None) -> str:
    lines = [f"```abpl\n{sym.detail}\n```"]
    facts = []
    if ref is not None and ref.path and ref.type_text and sym.kind != "type":
        facts.append(f"`{ref.path}`: `{ref.type_text}`")
    if sym.kind == "property":
        vt = sym.detail.split("(", 1)[1].split(")", 1)[0]
        default = sym.detail.split(" = ", 1)[1] if " = " in sym.detail else None
        facts.append(f"property of `{sym.parent.qualified}`" if sym.parent else "property")
        facts.append(f"type `{vt}`")
        facts.append(f"default `{default}`" if default else "no default: set it in each object")
    elif sym.kind == "group":
        size = sym.detail.rsplit("[", 1)[1].rstrip("]")
        t = sym.value_type.name if sym.value_type else "?"
        facts.append(f"group of {size} `{t}`" + (f" in `{sym.parent.name}`" if sym.parent else ""))
    elif sym.kind == "object":
        t = sym.value_type.name if sym.value_type else "?"
        where = f"part of `{sym.parent.name}`" if sym.parent else "top-level object"
        facts.append(f"{where}, type `{t}`")
    elif sym.kind == "parameter":
        facts.append(f"parameter of {sym.parent.kind} `{sym.parent.name}`" if sym.parent else "")
    elif sym.kind == "type" and sym.value_type is not None:
        chain = [t.name for t in sym.value_type.ancestors()]
        if chain:
            facts.append("inherits " + " → ".join(f"`{n}`" for n in chain))
        members = sorted(sym.value_type.all_members())
        if members:
            facts.append("members: " + ", ".join(f"`{m}`" for m in members))
    elif sym.kind == "module":
        facts.append(f"`{sym.span.file}`")
    elif sym.kind == "relation":
        if sym.parent is not None:
            facts.append(f"relation of `{sym.parent.qualified}`: its first argument is the object")
        else:
            facts.append("top-level relation")
        facts.append("static: no action changes it" if "static " in sym.detail else "")
    lines += [f for f in facts if f]
    if sym.doc:
        lines.append(sym.doc)
    return "\n\n".join(lines)
