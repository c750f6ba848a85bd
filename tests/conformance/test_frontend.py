"""Every conformance case: the diagnostics it gets are exactly the ones its markers state,
and `abpl fmt` is idempotent on it."""

from __future__ import annotations

import pytest
from case import Case, all_cases

from abpl.api import check_file
from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.diagnostics.codes import CODES
from abpl.fmt import format_program
from abpl.syntax.parser import parse_program

CASES = all_cases()


def _ids(cases):
    return [c.name for c in cases]


@pytest.mark.parametrize("case", CASES, ids=_ids(CASES))
def test_diagnostics_match_markers(case: Case) -> None:
    result = check_file(case.path)
    got = set()
    for d in result.diagnostics:
        assert d.span is not None, f"{d.code} has no location"
        assert d.span.file == str(case.path), f"{d.code} points into {d.span.file}"
        got.add((d.code, d.span.line))
    assert got == set(case.expected), "\n".join(
        [f"missing: {c} on line {n}" for c, n in sorted(set(case.expected) - got)]
        + [f"unexpected: {c} on line {n}" for c, n in sorted(got - set(case.expected))]
    )
    if case.expect == "ok":
        assert result.ok
    else:
        assert not result.ok
        assert any(CODES[c].severity.value == "error" for c, _ in case.expected)


@pytest.mark.parametrize("case", CASES, ids=_ids(CASES))
def test_fmt_is_idempotent(case: Case) -> None:
    text = case.path.read_text(encoding="utf-8")
    sink = DiagnosticSink()
    tree = parse_program(SourceFile("a.abpl", text), sink)
    if tree is None:
        pytest.skip("does not parse; nothing to format")
    once = format_program(tree, text)
    tree2 = parse_program(SourceFile("b.abpl", once), DiagnosticSink())
    assert tree2 is not None, "formatted output does not parse"
    assert tree2.items == tree.items, "formatting changed the meaning"
    assert format_program(tree2, once) == once
    assert [c.text for c in tree2.comments] == [c.text for c in tree.comments]


# Codes no program can provoke in `abpl check`: they belong to later phases, whose own tests
# cover them (recipes are checked against a model, lowering runs after the front end).
RECIPE_CODES = {"E0105"}  # and every E07xx
UNTESTABLE = {"E9999"}  # internal errors have no input that provokes them on purpose
# Limits and options a case file cannot show (a 1 MiB program, a chain of 65 files,
# `confine_imports`): tests/unit/sema/test_sema_limits.py provokes each and asserts its line.
UNIT_TESTED = {"E0007", "E0606", "E0608"}


def _later_phase(code: str) -> bool:
    return code in RECIPE_CODES or code.startswith(("E07", "E08"))


def test_every_code_has_a_case() -> None:
    covered = {code for case in CASES for code, _ in case.expected}
    missing = sorted(
        c for c in set(CODES) - covered - UNTESTABLE - UNIT_TESTED if not _later_phase(c)
    )
    assert not missing, f"codes without a conformance case: {missing}"


def test_enough_cases() -> None:
    assert len(all_cases("frontend")) >= 60
