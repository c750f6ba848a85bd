"""Every conformance case: the diagnostics it gets are exactly the ones its markers state,
and `abpl fmt` is idempotent on it."""

from __future__ import annotations

import pytest

from abpl.api import check_file
from abpl.conformance.case import Case, all_cases
from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.diagnostics.codes import CODES
from abpl.fmt import format_program
from abpl.syntax.parser import parse_program

CASES = [c for c in all_cases() if c.kind != "recipe"]  # programs; recipes: test_runner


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


def test_every_code_has_a_case() -> None:
    """Recipe cases (`.recipe`) cover E0105 and E07xx; only the exempt codes have none."""
    from abpl.conformance.coverage import EXEMPT

    covered = {code for case in all_cases() for code, _ in case.expected}
    assert sorted(set(CODES) - covered - set(EXEMPT)) == []
    assert not covered & set(EXEMPT), "an exempt code has a case: drop its exemption"


def test_enough_cases() -> None:
    assert len(all_cases("frontend")) >= 60
