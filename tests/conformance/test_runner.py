"""The shipped runner (`abpl conformance`): our compiler passes every case in process and
through the command-line contract, a deliberately broken implementation is caught case by
case, the reports are well formed, and docs/conformance.md's coverage table is the
runner's own output with no feature uncovered."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

from abpl.cli import main
from abpl.conformance.case import CaseError, all_cases, discover, suite_dir
from abpl.conformance.coverage import compute, markdown
from abpl.conformance.implementations import Builtin, Command
from abpl.conformance.reports import as_json, junit_xml
from abpl.conformance.runner import run_cases, select, stale_snapshots

ROOT = Path(__file__).resolve().parents[2]
BROKEN = Path(__file__).resolve().parent / "fixtures" / "broken_impl.py"
OURS = {
    "check": f"{sys.executable} -m abpl check --format json {{file}}",
    "solve": f"{sys.executable} -m abpl solve --optimal --json --timeout 120 {{file}}",
    "recipe": f"{sys.executable} -m abpl check --format json {{file}} --recipe {{recipe}}",
}
CASES = all_cases()


def _ours() -> Command:
    return Command(OURS["check"], OURS["solve"], OURS["recipe"])


# one case of each kind the contract has a question for
CONTRACT_SAMPLE = [
    "frontend/ok_warning_unused_action.abpl",
    "frontend/e0301_bool_vs_reference.abpl",
    "recipes/accepted/assembly_one_leg.recipe",
    "recipes/rejected/e0703_member_chosen_twice.recipe",
    "solve/groups/group_param_team.abpl",
    "solve/unsolvable/unsolvable_one_way.abpl",
]


def test_the_suite_is_shipped_and_organised() -> None:
    assert suite_dir() == ROOT / "conformance"
    kinds = {c.kind for c in CASES}
    assert kinds == {"check", "solve", "recipe"}
    assert len(CASES) >= 170
    assert not stale_snapshots(suite_dir(), CASES)


def test_builtin_passes_every_front_end_and_recipe_case() -> None:
    cases = [c for c in CASES if c.kind != "solve"]
    outcomes = run_cases(cases, Builtin())
    assert [o.case.name for o in outcomes if o.status != "pass"] == []
    assert all(o.checks for o in outcomes)


@pytest.mark.slow
def test_builtin_passes_every_case() -> None:
    outcomes = run_cases(CASES, Builtin())
    failed = {o.case.name: o.problems for o in outcomes if o.status != "pass"}
    assert not failed


def test_our_compiler_through_the_contract() -> None:
    """Every kind of question, through `python -m abpl ...` subprocesses (all cases: the
    slow test below)."""
    outcomes = run_cases(select(CASES, CONTRACT_SAMPLE), _ours())
    assert len(outcomes) == len(CONTRACT_SAMPLE)
    failed = {o.case.name: o.problems + o.skipped for o in outcomes if o.status != "pass"}
    assert not failed
    solved = [o for o in outcomes if o.case.kind == "solve"]
    assert solved and all([c.name for c in o.checks] == ["check", "solve"] for o in solved)


@pytest.mark.slow
def test_our_compiler_through_the_contract_on_every_case() -> None:
    outcomes = run_cases(CASES, _ours())
    assert {o.case.name: o.problems for o in outcomes if o.status != "pass"} == {}


def test_a_broken_implementation_is_caught_case_by_case() -> None:
    impl = Command(
        f"{sys.executable} {BROKEN} check {{file}}", f"{sys.executable} {BROKEN} solve {{file}}"
    )
    names = [
        "frontend/ok_warning_no_goal.abpl",
        "frontend/e0301_bool_vs_reference.abpl",
        "frontend/e0003_unterminated_string.abpl",
        "frontend/e0201_duplicate_type.abpl",
        "solve/structure/zero_param_action.abpl",
        "solve/unsolvable/unsolvable_one_way.abpl",
    ]
    outcomes = {o.case.name: o for o in run_cases(select(CASES, names), impl)}
    assert sorted(outcomes) == sorted(names)
    assert outcomes["frontend/e0201_duplicate_type.abpl"].status == "pass"
    problems = {name: " | ".join(o.problems) for name, o in outcomes.items()}
    assert "missing W0003 on line 1" in problems["frontend/ok_warning_no_goal.abpl"]
    e0301 = problems["frontend/e0301_bool_vs_reference.abpl"]
    assert "missing E0301 on line" in e0301 and "unexpected E0301 on line" in e0301
    assert (
        "check must exit with 0 or 1, got 70" in problems["frontend/e0003_unterminated_string.abpl"]
    )
    solve = problems["solve/structure/zero_param_action.abpl"]
    assert "optimal length 1, got 2" in solve and "does not replay: E0705" in solve
    assert "expected proven unsolvable" in problems["solve/unsolvable/unsolvable_one_way.abpl"]


def test_cli_reports_a_broken_implementation(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    report = tmp_path / "report.json"
    status = main(
        [
            "conformance",
            "-k",
            "ok_warning_no_goal",
            "-k",
            "e0201",
            "--impl",
            f"{sys.executable} {BROKEN} check {{file}}",
            "--json",
            str(report),
        ]
    )
    out = capsys.readouterr().out
    assert status == 1
    assert "FAIL frontend/ok_warning_no_goal.abpl" in out and "missing W0003 on line 1" in out
    assert "2 cases: 1 passed, 1 failed, 0 skipped" in out
    data = json.loads(report.read_text(encoding="utf-8"))
    assert data["summary"] == {"cases": 2, "pass": 1, "fail": 1, "skip": 0}


def test_cli_passes_and_says_what_it_skipped(tmp_path, monkeypatch, capsys) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    monkeypatch.chdir(tmp_path)
    junit = tmp_path / "junit.xml"
    status = main(
        ["conformance", "-k", "solve/symmetry", "--impl", OURS["check"], "--junit", str(junit)]
    )
    out = capsys.readouterr().out
    assert status == 0, out
    assert "solve/symmetry" in out and "skipped 7x solve: no --impl-solve command" in out
    from defusedxml.ElementTree import fromstring

    suites = fromstring(junit.read_text(encoding="utf-8"))
    (suite,) = suites.findall("testsuite")
    assert suite.get("name") == "solve/symmetry" and suite.get("failures") == "0"
    assert len(suite.findall("testcase")) == 7


def test_reports_cover_every_outcome() -> None:
    cases = select(CASES, ["frontend/e0201", "recipes/accepted"])
    outcomes = run_cases(cases, Builtin())
    data = as_json(outcomes, "ours")
    assert data["summary"]["cases"] == len(cases) == len(data["cases"])
    assert {c["kind"] for c in data["cases"]} == {"check", "recipe"}
    from defusedxml.ElementTree import fromstring

    root = fromstring(junit_xml(outcomes, "ours"))
    assert sum(int(s.get("tests")) for s in root.findall("testsuite")) == len(cases)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["no/such/dir"], "no such case folder"),
        (["-k", "nothing-matches-this"], "no case selected"),
        (["--impl", "abpl check"], "needs a {file} placeholder"),
        (["--impl-solve", "x {file}"], "need --impl"),
        (["--timeout", "0"], "--timeout must be positive"),
    ],
)
def test_cli_usage_errors(args, message, capsys, monkeypatch) -> None:
    monkeypatch.chdir(ROOT)
    assert main(["conformance", *args]) == 2
    assert message in capsys.readouterr().err


def test_a_malformed_case_is_reported_with_its_location(tmp_path, capsys) -> None:
    bad = tmp_path / "bad.abpl"
    bad.write_text("//! expect: ok\n//! colour: blue\n", encoding="utf-8")
    with pytest.raises(CaseError, match=r"bad\.abpl:2: unknown front-matter key 'colour'"):
        discover(tmp_path)
    assert main(["conformance", str(tmp_path)]) == 2
    assert "bad.abpl:2: unknown front-matter key" in capsys.readouterr().err


def test_a_case_folder_of_ones_own(tmp_path, capsys, monkeypatch) -> None:
    monkeypatch.setenv("COLUMNS", "200")
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "wrong_marker.abpl").write_text(
        "//! expect: error\ntype T {}\ntype T {} // error[E0202]\n", encoding="utf-8"
    )
    assert main(["conformance", str(tmp_path)]) == 1
    out = capsys.readouterr().out
    assert "missing E0202 on line 3" in out and "unexpected E0201 on line 3" in out


# ---- coverage ----


def test_every_feature_is_covered() -> None:
    table = compute(CASES)
    assert table.complete, [r.feature for r in table.uncovered]
    groups = {r.group for r in table.rows}
    assert groups == {"grammar", "diagnostics", "groups and symmetry", "recipes", "stdlib"}
    from abpl.diagnostics.codes import CODES

    assert {r.feature.split()[0] for r in table.rows if r.group == "diagnostics"} == set(CODES)


def test_the_docs_table_is_the_runners_output() -> None:
    text = (ROOT / "docs" / "conformance.md").read_text(encoding="utf-8")
    begin, end = "<!-- coverage:begin -->\n", "<!-- coverage:end -->"
    assert begin in text and end in text
    shown = text.split(begin, 1)[1].split(end, 1)[0]
    assert shown == markdown(compute(CASES)), (
        "docs/conformance.md is out of date: paste `abpl conformance --coverage` between the markers"
    )


def test_an_uncovered_feature_is_reported(tmp_path, capsys) -> None:
    (tmp_path / "only.abpl").write_text("//! expect: ok\ngoal g() {}\n", encoding="utf-8")
    assert main(["conformance", "--coverage", str(tmp_path)]) == 1
    assert "**UNCOVERED**" in capsys.readouterr().out


# ---- independent PDDL readers ----


def test_readers_read_our_pddl_and_a_missing_one_is_skipped(monkeypatch) -> None:
    from abpl.conformance import readers
    from abpl.conformance.runner import run_case

    (case,) = select(CASES, ["solve/groups/group_param_team.abpl"])
    monkeypatch.setitem(readers._MODULES, "pyperplan", "no_such_reader_module")
    outcome = run_case(case, Builtin(readers=True))
    states = {c.name: (c.status, c.detail) for c in outcome.checks}
    assert outcome.status == "pass", outcome.problems
    for reader in ("fast-downward", "unified-planning", "pddl"):
        assert states[f"reader {reader}"] == ("pass", "")
    assert states["reader pyperplan"] == ("skip", "no_such_reader_module is not installed")


# ---- the case format ----


@pytest.mark.parametrize(
    ("name", "text", "message"),
    [
        ("a.abpl", "type T {}\n", r"a\.abpl:1: front matter needs `//! expect: ok`"),
        ("a.abpl", "//! expect: ok\n//! optimal-length: many\n", "must be a whole number"),
        (
            "a.abpl",
            "//! expect: ok\n//! optimal-length: 2\n//! unsolvable: true\n",
            "either `optimal-length: N` or `unsolvable: true`",
        ),
        ("a.abpl", "//! expect: error\n//! unsolvable: true\n", "solve case must check clean"),
        ("a.abpl", "//! expect: error\ntype T {}\n", "no `error\\[CODE\\]` marker"),
        ("a.abpl", "//! expect: ok\ntype T {} // error[E0201]\n", "`expect: ok` but an `error"),
        ("a.abpl", "//! expect: ok\ntype T {} // warning[E0201]\n", r"a\.abpl:2: marker"),
        ("a.abpl", "//! expect: ok\n//! program: b.abpl\n", "only a `.recipe` case"),
        ("a.recipe", "//! expect: ok\n", "needs `//! program: FILE.abpl`"),
        (
            "a.recipe",
            "//! expect: ok\n//! program: none.abpl\n",
            "program none.abpl does not exist",
        ),
    ],
)
def test_malformed_cases_are_refused(tmp_path, name, text, message) -> None:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    with pytest.raises(CaseError, match=message):
        discover(path)


def test_case_names_kinds_and_areas() -> None:
    by_name = {c.name: c for c in CASES}
    team = by_name["solve/groups/group_param_team.abpl"]
    assert (team.kind, team.area, team.optimal_length, team.snapshot) == (
        "solve",
        "solve/groups",
        3,
        True,
    )
    assert by_name["frontend/e0301_bool_vs_reference.abpl"].area == "frontend/types"
    recipe = by_name["recipes/rejected/e0703_member_chosen_twice.recipe"]
    assert recipe.kind == "recipe" and recipe.program.name == "pegs.abpl"
    assert recipe.expected == {("E0703", 5), ("E0703", 6)}


def test_a_crash_of_the_built_in_compiler_fails_only_its_case(monkeypatch) -> None:
    import abpl.api

    cases = select(CASES, ["frontend/e0201_duplicate_type.abpl", "frontend/ok_logic_ops.abpl"])

    def crash(path, sink=None):
        if "e0201" in str(path):
            raise RuntimeError("boom")
        return real(path, sink)

    real = abpl.api.check_file
    monkeypatch.setattr(abpl.api, "check_file", crash)
    outcomes = {o.case.name: o for o in run_cases(cases, Builtin())}
    assert outcomes["frontend/e0201_duplicate_type.abpl"].problems == [
        "check: internal error: RuntimeError: boom"
    ]
    assert outcomes["frontend/ok_logic_ops.abpl"].status == "pass"
