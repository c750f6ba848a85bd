"""The solve cases: every case with `optimal-length: N` is solved optimally in N steps with
and without symmetry breaking (and in the positive STRIPS profile), its recipe replays in
the ABPL interpreter and its lowered plan passes unified-planning's validator; every
`unsolvable: true` case is proven unsolvable in each of these; `snapshot: true` cases emit exactly the stored PDDL
(`pytest --bless` rewrites it). Listing 2 of the paper is read in place."""

from __future__ import annotations

import functools
from pathlib import Path
from unittest import mock

import pytest
from reference_material import SHARED, shared_file

from abpl.api import check_file, check_text
from abpl.conformance.case import Case, all_cases, suite_dir
from abpl.diagnostics import DiagnosticSink
from abpl.lift.reading import check_recipe
from abpl.lift.recipe import recipe_text
from abpl.lower import LowerOptions, lower_model
from abpl.pipeline import Solution, solve_checked
from abpl.solve import engine

CASES = all_cases("solve")
OPTIMAL = [c for c in CASES if c.optimal_length is not None]
UNSOLVABLE = [c for c in CASES if c.unsolvable]
SNAPSHOTS = [c for c in CASES if c.snapshot]
# `strips` (no negative preconditions, no equality, unit costs) must keep the optimal
# length too: its only extra steps are bookkeeping that every plan has equally often
# `counting` is the default (groups as counts where they qualify, symmetry breaking for the
# rest); `no-counting` names every member (`--no-counting`); `no-symmetry` neither counts nor
# breaks symmetry (`--no-symmetry --no-counting`): all must agree on the optimal length
MODES = {
    "counting": LowerOptions(),
    "no-counting": LowerOptions(counting=False),
    "no-symmetry": LowerOptions(symmetry=False, counting=False),
    "strips": LowerOptions(positive=True),
}
TIMEOUT = 120  # seconds per planner call; no case here needs more than a few
LISTING2 = SHARED / "paper" / "listing2-lack-blueprint.abpl"  # read in place


def _ids(cases: list[Case]) -> list[str]:
    return [c.path.stem for c in cases]


@functools.cache
def _solved(path: Path, mode: str) -> tuple[Solution, engine.SolveResult]:
    """The pipeline's answer for one case and option set, with the planner's own result
    (whose lowered plan the validator checks); each pair is computed once per session."""
    results: list[engine.SolveResult] = []
    real = engine.solve

    def spy(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    with mock.patch.object(engine, "solve", spy):
        sol = solve_checked(check_file(path), optimal=True, options=MODES[mode], timeout=TIMEOUT)
    assert sol.status != "errors", [str(d) for d in sol.sink.sorted()]
    return sol, results[-1]


def test_every_case_states_one_outcome() -> None:
    for case in CASES:
        assert case.expect == "ok", f"{case.name}: solve cases must check clean"
        assert (case.optimal_length is not None) != case.unsolvable, (
            f"{case.name}: needs exactly one of `optimal-length: N` and `unsolvable: true`"
        )


def test_enough_cases() -> None:
    assert len(CASES) >= 65
    assert len(UNSOLVABLE) >= 5 and len(SNAPSHOTS) >= 8


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("case", OPTIMAL, ids=_ids(OPTIMAL))
def test_optimal_length(case: Case, mode: str) -> None:
    sol, _ = _solved(case.path, mode)
    assert sol.status == "solved-optimally", sol.detail
    assert len(sol.steps) == case.optimal_length, recipe_text(sol.steps)
    assert sol.replayed


@pytest.mark.parametrize("case", OPTIMAL, ids=_ids(OPTIMAL))
def test_same_length_with_and_without_counting_and_symmetry(case: Case) -> None:
    lengths = {mode: len(_solved(case.path, mode)[0].steps) for mode in MODES}
    assert len(set(lengths.values())) == 1, lengths


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("case", OPTIMAL, ids=_ids(OPTIMAL))
def test_recipe_replays(case: Case, mode: str) -> None:
    """Replayed again here, from the steps and from the recipe's text, independently of
    the pipeline's own check."""
    from abpl.interp import Interpreter

    sol, _ = _solved(case.path, mode)
    model = sol.lowered.model
    replay = Interpreter(model).replay(sol.steps)
    assert replay.ok, replay.failures
    sink = DiagnosticSink()
    assert check_recipe(model, recipe_text(sol.steps), "plan.abpl", sink), [
        str(d) for d in sink.sorted()
    ]


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("case", OPTIMAL, ids=_ids(OPTIMAL))
def test_lowered_plan_validates(case: Case, mode: str) -> None:
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator

    from abpl.lower.to_up import to_up

    sol, result = _solved(case.path, mode)
    up = to_up(sol.lowered.task)
    plan = SequentialPlan(
        [ActionInstance(up.actions[s.action], [up.objects[a] for a in s.args]) for s in result.plan]
    )
    with PlanValidator(name="sequential_plan_validator") as validator:
        outcome = validator.validate(up.problem, plan)
    assert outcome.status == ValidationResultStatus.VALID, outcome.reason


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("case", UNSOLVABLE, ids=_ids(UNSOLVABLE))
def test_proven_unsolvable(case: Case, mode: str) -> None:
    sol, result = _solved(case.path, mode)
    assert sol.status == "unsolvable", (sol.status, sol.detail)
    assert result.detail == "UNSOLVABLE_PROVEN"


# ---- PDDL snapshots ----


def _snapshot_dir(case: Case) -> Path:
    return case.snapshot_dir


@pytest.mark.parametrize("case", SNAPSHOTS, ids=_ids(SNAPSHOTS))
def test_pddl_snapshot(case: Case, request: pytest.FixtureRequest) -> None:
    from abpl.lower.pddl import pddl_name, write_pddl

    checked = check_file(case.path)
    lowered = lower_model(checked.model, checked.sink)
    name = pddl_name(Path(case.path).stem)  # as `abpl compile` names them
    text = write_pddl(lowered, name, name)
    folder = _snapshot_dir(case)
    got = {"domain.pddl": text.domain, "problem.pddl": text.problem}
    if request.config.getoption("--bless"):
        folder.mkdir(exist_ok=True)
        for name, content in got.items():
            (folder / name).write_text(content, encoding="utf-8")
        return
    for name, content in got.items():
        stored = folder / name
        assert stored.exists(), (
            f"no snapshot {stored.relative_to(suite_dir())}: run `pytest --bless`"
        )
        assert content == stored.read_text(encoding="utf-8"), (
            f"{stored.relative_to(suite_dir())} differs from the emitted PDDL (`pytest --bless` if meant)"
        )


def test_no_stale_snapshots() -> None:
    wanted = {_snapshot_dir(c) for c in SNAPSHOTS}
    stored = {p for p in (suite_dir() / "solve").rglob("*.pddl") if p.is_dir()}
    assert stored <= wanted, f"snapshots without a `snapshot: true` case: {sorted(stored - wanted)}"


# ---- Listing 2 of the paper, read in place ----


def test_listing2_solves_in_nine_steps_flip_last() -> None:
    text = shared_file("paper", "listing2-lack-blueprint.abpl").read_text(encoding="utf-8")
    for mode in MODES.values():
        sol = solve_checked(
            check_text(text, str(LISTING2), LISTING2.parent),
            optimal=True,
            options=mode,
            timeout=TIMEOUT,
        )
        assert sol.status == "solved-optimally" and sol.replayed
        assert len(sol.steps) == 9
        assert [s.action for s in sol.steps].count("flip_table") == 1
        assert sol.steps[-1].action == "flip_table"


def test_listing2_with_one_robot_is_proven_unsolvable() -> None:
    text = shared_file("paper", "listing2-lack-blueprint.abpl").read_text(encoding="utf-8")
    one_robot = text.replace("group robot(Robot)[2]{}", "group robot(Robot)[1]{}")
    assert one_robot != text, "Listing 2 no longer declares `group robot(Robot)[2]{}`"
    for mode in MODES.values():
        checked = check_text(one_robot, str(LISTING2), LISTING2.parent)
        assert checked.ok
        codes = {d.code for d in checked.diagnostics}
        assert codes == {"W0001"}, codes  # flip_table's `robot(Robot)[2]` can never be filled
        sol = solve_checked(checked, optimal=True, options=mode, timeout=TIMEOUT)
        assert sol.status == "unsolvable", (sol.status, sol.detail)
