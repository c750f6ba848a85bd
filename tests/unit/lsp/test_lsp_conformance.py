"""Every front-end conformance case, opened in the editor, gets the diagnostics `abpl check`
gives it: same codes, positions and messages, same severities (recipes aside: they need a
blueprint)."""

from __future__ import annotations

import re

import pytest
from lsprotocol import types

from abpl.api import check_file, check_text
from abpl.conformance.case import suite_dir
from abpl.lift.reading import check_recipe
from abpl.lsp.documents import is_recipe

FRONTEND = suite_dir() / "frontend"  # the front-end conformance cases
CASES = sorted(FRONTEND.glob("*.abpl"))


def test_every_case_matches_abpl_check(editor) -> None:
    compared = 0
    for case in CASES:
        text = case.read_text(encoding="utf-8-sig")
        if is_recipe(text, str(case)):
            continue
        uri = editor.open(case, text)
        got = editor.wait_diagnostics(uri)
        editor.close(uri)
        want = [
            d
            for d in check_text(text, str(case), case.parent).diagnostics
            if d.span is None or d.span.file == str(case)
        ]
        lines = text.split("\n")
        assert [
            (d.code, d.range.start.line, d.range.start.character, d.message.split("\n")[0])
            for d in got
        ] == [
            (d.code, d.span.line - 1, col16(lines, d.span.line, d.span.column), d.message)
            if d.span
            else (d.code, 0, 0, d.message)
            for d in want
        ], case.name
        for d, w in zip(got, want):
            severity = (
                types.DiagnosticSeverity.Error if w.is_error else types.DiagnosticSeverity.Warning
            )
            assert d.severity == severity, case.name
        compared += 1
    assert compared > 50


def col16(lines: list[str], line: int, col: int) -> int:
    """A 1-based character column as the protocol's 0-based UTF-16 offset."""
    return len(lines[line - 1][: col - 1].encode("utf-16-le")) // 2


RECIPES = FRONTEND.parent / "recipes"
PROGRAM_LINE = re.compile(r"^//! program: (\S+)", re.M)


def test_every_recipe_case_matches_abpl_check_recipe(editor) -> None:
    cases = sorted(RECIPES.rglob("*.recipe")) if RECIPES.is_dir() else []  # accepted/, rejected/
    if not cases:
        pytest.skip(f"no recipe cases in this checkout ({RECIPES} is absent)")
    for case in cases:
        text = case.read_text(encoding="utf-8")
        program = case.parent / PROGRAM_LINE.search(text).group(1)
        checked = check_file(program)
        assert checked.model is not None, program
        sink = checked.sink
        check_recipe(checked.model, text, str(case), sink)
        want = [d for d in sink.sorted() if d.span is not None and d.span.file == str(case)]
        uri = editor.open(case, text)
        got = editor.wait_diagnostics(uri)
        editor.close(uri)
        assert [(d.code, d.range.start.line, d.message.split("\n")[0]) for d in got] == [
            (d.code, d.span.line - 1, d.message) for d in want
        ], case.name
