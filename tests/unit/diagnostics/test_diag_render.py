"""Rendering diagnostics: rustc-style text with a caret under the token, and JSON."""

from __future__ import annotations

import json

from abpl.api import check_text
from abpl.diagnostics import Diagnostic, DiagnosticSink, Label, SourceFile, Span
from abpl.diagnostics.render import render_all_text, render_json, render_text, summary_line

SOURCE = SourceFile("lamp.abpl", "type Lamp {\n  property(bool) on = None;\n}\n")


def test_text_has_header_location_line_and_caret() -> None:
    diag = Diagnostic(
        "E0303",
        "`on` is a bool and cannot be None",
        Span("lamp.abpl", 2, 23, 2, 27),
        help="use `True` or `False`",
    )
    assert render_text(diag, {"lamp.abpl": SOURCE}) == (
        "error[E0303]: `on` is a bool and cannot be None\n"
        " --> lamp.abpl:2:23\n"
        "  |\n"
        "2 |   property(bool) on = None;\n"
        "  |                       ^^^^\n"
        "  help: use `True` or `False`\n"
        "  = help: run `abpl explain E0303` for an explanation"
    )


def test_labels_notes_and_gutter_width() -> None:
    lines = "\n".join(f"object o{i}(A){{}}" for i in range(1, 12))
    source = SourceFile("f.abpl", lines)
    diag = Diagnostic(
        "E0202",
        "`o` is declared twice",
        Span("f.abpl", 11, 1, 11, 7),
        notes=("objects and groups share one namespace",),
        labels=(Label(Span("f.abpl", 2, 8, 2, 10), "first declared here"),),
    )
    assert render_text(diag, {"f.abpl": source}).split("\n") == [
        "error[E0202]: `o` is declared twice",
        "  --> f.abpl:11:1",
        "   |",
        "11 | object o11(A){}",
        "   | ^^^^^^",
        "  --> f.abpl:2:8",
        "   |",
        " 2 | object o2(A){}",
        "   |        -- first declared here",
        "  = note: objects and groups share one namespace",
        "  = help: run `abpl explain E0202` for an explanation",
    ]


def test_multi_line_span_underlines_to_end_of_line() -> None:
    diag = Diagnostic("W0002", "never useful", Span("lamp.abpl", 1, 1, 3, 2))
    assert render_text(diag, {"lamp.abpl": SOURCE}).split("\n")[-2] == "  | " + "^" * 11


def test_caret_under_tabs() -> None:
    source = SourceFile("t.abpl", "\tgoal g() { x; }")
    diag = Diagnostic("E0102", "undefined name `x`", Span("t.abpl", 1, 13, 1, 14))
    assert render_text(diag, {"t.abpl": source}).split("\n")[-2] == "  | \t           ^"


def test_warning_header_and_no_source() -> None:
    diag = Diagnostic("W0003", "no goal", Span("gone.abpl", 1, 1, 1, 2))
    assert render_text(diag, {}) == (
        "warning[W0003]: no goal\n --> gone.abpl:1:1\n"
        "  = help: run `abpl explain W0003` for an explanation"
    )


def test_colour_only_when_asked() -> None:
    diag = Diagnostic("E0102", "undefined", Span("lamp.abpl", 1, 6, 1, 10))
    assert "\x1b[" not in render_text(diag, {"lamp.abpl": SOURCE})
    assert "\x1b[1;31merror" in render_text(diag, {"lamp.abpl": SOURCE}, colour=True)


def test_crlf_source_line_is_shown_without_cr() -> None:
    source = SourceFile("c.abpl", "type A {}\r\ngoal g() { x; }\r\n")
    diag = Diagnostic("E0102", "undefined", Span("c.abpl", 2, 12, 2, 13))
    assert "2 | goal g() { x; }\n" in render_text(diag, {"c.abpl": source}) + "\n"


def test_all_errors_rendered_in_order() -> None:
    result = check_text("type A { property(B) x; property(C) y; }\nobject a(D){}\n", "m.abpl")
    text = render_all_text(result.diagnostics, result.sink.sources)
    assert [line for line in text.split("\n") if line.startswith("error")] == [
        "error[E0101]: undefined type `B`",
        "error[E0101]: undefined type `C`",
        "error[E0101]: undefined type `D`",
    ]
    assert text.index("m.abpl:1:19") < text.index("m.abpl:1:34") < text.index("m.abpl:2:10")
    assert summary_line(result.diagnostics) == "3 errors"


def test_summary_line() -> None:
    e = Diagnostic("E0102", "x", None)
    w = Diagnostic("W0002", "y", None)
    assert summary_line([e]) == "1 error"
    assert summary_line([e, e, w]) == "2 errors, 1 warning"
    assert summary_line([w, w]) == "2 warnings"
    assert summary_line([]) == ""


def test_json_shape() -> None:
    result = check_text("type A {}\ntype A {}\n", "d.abpl")
    (obj,) = json.loads(render_json(result.diagnostics))
    assert obj == {
        "code": "E0201",
        "severity": "error",
        "message": "type `A` is defined twice",
        "span": {"file": "d.abpl", "line": 2, "column": 1, "end_line": 2, "end_column": 10},
        "help": None,
        "notes": [],
        "labels": [
            {
                "span": {"file": "d.abpl", "line": 1, "column": 1, "end_line": 1, "end_column": 10},
                "message": "first defined here",
            }
        ],
    }


def test_sink_rejects_unregistered_codes_and_deduplicates() -> None:
    sink = DiagnosticSink()
    span = Span("f", 1, 1, 1, 2)
    sink.report("E0102", "same", span)
    sink.report("E0102", "same", span)
    assert len(sink.diagnostics) == 1 and sink.has_errors
    try:
        sink.report("E4242", "nope", span)
    except KeyError:
        pass
    else:
        raise AssertionError("an unregistered code was accepted")


def test_every_rendered_diagnostic_hints_at_abpl_explain() -> None:
    result = check_text("type A { property(B) x; }\n", "h.abpl")
    text = render_all_text(result.diagnostics, result.sink.sources)
    headers = [line for line in text.split("\n") if line.startswith(("error[", "warning["))]
    hints = [line for line in text.split("\n") if "abpl explain" in line]
    assert headers and len(hints) == len(headers)
    assert hints[0] == "  = help: run `abpl explain E0101` for an explanation"
