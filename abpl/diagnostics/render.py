"""Rendering diagnostics: rustc-style text for people, JSON for tools."""

from __future__ import annotations

import json
from collections.abc import Iterable

from abpl.diagnostics.diagnostic import Diagnostic
from abpl.diagnostics.span import SourceFile, Span

_MAX_SHOWN = 120  # longer source lines are shown in part
_COLOURS = {
    "error": "\x1b[1;31m",
    "warning": "\x1b[1;33m",
    "help": "\x1b[1;36m",
    "arrow": "\x1b[1;34m",
    "bold": "\x1b[1m",
    "reset": "\x1b[0m",
}


def render_text(diag: Diagnostic, sources: dict[str, SourceFile], colour: bool = False) -> str:
    c = _COLOURS if colour else {k: "" for k in _COLOURS}
    sev = diag.severity.value
    lines = [f"{c[sev]}{sev}[{diag.code}]{c['reset']}{c['bold']}: {diag.message}{c['reset']}"]
    spans = ([diag.span] if diag.span is not None else []) + [lbl.span for lbl in diag.labels]
    width = max((len(str(sp.line)) for sp in spans), default=1)
    if diag.span is not None:
        lines += _snippet(diag.span, sources, c, width, primary=True)
    for label in diag.labels:
        lines += _snippet(label.span, sources, c, width, primary=False, message=label.message)
    for note in diag.notes:
        lines.append(f"  = note: {note}")
    if diag.help:
        lines.append(f"  {c['help']}help{c['reset']}: {diag.help}")
    lines.append(explain_hint(diag.code))
    return "\n".join(lines)


def explain_hint(code: str) -> str:
    """The last line of every rendered diagnostic: where its long explanation is."""
    return f"  = help: run `abpl explain {code}` for an explanation"


def _snippet(
    span: Span,
    sources: dict[str, SourceFile],
    c: dict[str, str],
    gutter_width: int,
    *,
    primary: bool,
    message: str = "",
) -> list[str]:
    gutter = " " * gutter_width
    out = [f"{gutter}{c['arrow']}-->{c['reset']} {span}"]
    source = sources.get(span.file)
    text = source.line_text(span.line) if source else ""
    if not text:
        return out
    width = max(
        1,
        (span.end_column - span.column)
        if span.end_line == span.line
        else len(text) - span.column + 1,
    )
    column = span.column
    if len(text) > _MAX_SHOWN:  # a window around the offending column, marked with `...`
        first = max(0, column - 1 - _MAX_SHOWN // 3)
        shown = text[first : first + _MAX_SHOWN]
        lead = "..." if first else ""
        text = lead + shown + ("..." if first + _MAX_SHOWN < len(text) else "")
        column = column - first + len(lead)
        width = min(width, len(shown) - (column - len(lead)) + 1)
    mark = ("^" if primary else "-") * max(1, width)
    out.append(f"{gutter} {c['arrow']}|{c['reset']}")
    out.append(f"{c['arrow']}{span.line:>{gutter_width}} |{c['reset']} {text}")
    tail = f" {message}" if message else ""
    pad = "".join("\t" if ch == "\t" else " " for ch in text[: column - 1])  # tabs align
    out.append(f"{gutter} {c['arrow']}|{c['reset']} {pad}{mark}{tail}")
    return out


def render_all_text(
    diags: Iterable[Diagnostic], sources: dict[str, SourceFile], colour: bool = False
) -> str:
    parts = [render_text(d, sources, colour) for d in diags]
    return "\n\n".join(parts)


def to_json_obj(diag: Diagnostic) -> dict:
    def span_obj(span: Span | None) -> dict | None:
        if span is None:
            return None
        return {
            "file": span.file,
            "line": span.line,
            "column": span.column,
            "end_line": span.end_line,
            "end_column": span.end_column,
        }

    return {
        "code": diag.code,
        "severity": diag.severity.value,
        "message": diag.message,
        "span": span_obj(diag.span),
        "help": diag.help,
        "notes": list(diag.notes),
        "labels": [{"span": span_obj(lbl.span), "message": lbl.message} for lbl in diag.labels],
    }


def render_json(diags: Iterable[Diagnostic]) -> str:
    return json.dumps([to_json_obj(d) for d in diags], indent=2)


def summary_line(diags: list[Diagnostic]) -> str:
    errors = sum(d.is_error for d in diags)
    warnings = len(diags) - errors
    parts = []
    if errors:
        parts.append(f"{errors} error{'s' if errors != 1 else ''}")
    if warnings:
        parts.append(f"{warnings} warning{'s' if warnings != 1 else ''}")
    return ", ".join(parts)
