"""Fast Downward run directly: statuses from its exit codes, the plan in IR names, limits."""

from __future__ import annotations

import time
from pathlib import Path

import pytest
from hard_problems import gripper
from reference_material import shared_file

from abpl.api import check_file, check_text
from abpl.conformance.case import suite_dir
from abpl.lower import lower_model
from abpl.solve import downward
from abpl.solve.limits import Deadline
from abpl.solve.result import NO_ANSWER, SOLVED, SOLVED_OPTIMALLY, UNSOLVABLE

ROOT = Path(__file__).resolve().parents[3]
SOLVE_CASES = suite_dir() / "solve"


def _lowered(text: str, name: str = "t.abpl"):
    checked = check_text(text, name)
    assert checked.ok, [str(d) for d in checked.diagnostics]
    return lower_model(checked.model, checked.sink)


def _solve(lowered, optimal=True, seconds=None, memory=None):
    return downward.solve_task(
        lowered.task, optimal=optimal, deadline=Deadline(seconds), memory=memory
    )


def test_plan_names_the_tasks_schemas_and_objects() -> None:
    checked = check_file(SOLVE_CASES / "domains" / "blocks_reverse_4.abpl")
    lowered = lower_model(checked.model, checked.sink)
    result = _solve(lowered)
    assert result.status == SOLVED_OPTIMALLY and result.detail == "SOLVED_OPTIMALLY"
    assert len([s for s in result.plan if not lowered.schemas[s.action].bookkeeping]) == 8
    for step in result.plan:
        schema = lowered.schemas[step.action]
        assert len(step.args) == len(schema.params)
        assert all(a in lowered.task.objects for a in step.args)
    assert result.expanded_states and result.expanded_states > 0
    assert "Translator operators" in result.log and result.via == "direct"


def test_satisficing_uses_the_drivers_lama_first_alias() -> None:
    inst = downward.find_installation()
    options = inst.search_options(optimal=False)
    assert options[0] == "--search" and "lazy_greedy" in options[1]
    checked = check_file(SOLVE_CASES / "domains" / "blocks_reverse_4.abpl")
    result = _solve(lower_model(checked.model, checked.sink), optimal=False)
    assert result.status == SOLVED and result.planner == "fast-downward"


def test_proven_unsolvable() -> None:
    listing2 = shared_file("paper", "listing2-lack-blueprint.abpl").read_text(encoding="utf-8")
    one_robot = listing2.replace("group robot(Robot)[2]{}", "group robot(Robot)[1]{}")
    result = _solve(_lowered(one_robot))
    assert result.status == UNSOLVABLE and result.detail == "UNSOLVABLE_PROVEN"


def test_empty_goal_is_the_empty_plan() -> None:
    result = _solve(_lowered("type A {}\nobject a(A){}\ngoal g() { True; }\n"))
    assert result.status == SOLVED_OPTIMALLY and result.plan == []


def test_deadline_gives_no_answer_and_leaves_no_scratch(tmp_path: Path, monkeypatch) -> None:
    monkeypatch.setenv("TMPDIR", str(tmp_path))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)  # re-read TMPDIR
    start = time.monotonic()
    result = _solve(_lowered(gripper(14)), seconds=1.0)
    assert result.status == NO_ANSWER and "ran out of time" in result.detail
    assert time.monotonic() - start < 20
    assert not list(tmp_path.glob("abpl-solve-*"))


def test_a_child_that_cannot_start_is_no_answer(monkeypatch) -> None:
    def refuse(*args, **kwargs):
        raise OSError(12, "Cannot allocate memory")

    monkeypatch.setattr(downward, "run_child", refuse)
    result = _solve(_lowered(gripper(2)))
    assert result.status == NO_ANSWER and "could not start" in result.detail


@pytest.mark.parametrize("code, words", [(12, "not complete"), (22, "memory"), (23, "time")])
def test_fd_exit_codes_are_mapped(monkeypatch, code: int, words: str) -> None:
    from abpl.solve.processes import ChildOutcome

    calls = []

    def fake(cmd, **kwargs):
        calls.append(cmd)
        return ChildOutcome(0 if len(calls) == 1 else code, 0.01)

    monkeypatch.setattr(downward, "run_child", fake)
    result = _solve(_lowered(gripper(2)), memory=2**30)
    assert result.status == NO_ANSWER and words in result.detail
    assert len(calls) == 2 and calls[0][1:4] == ["-S", "-m", "fast_downward.translate"]


def _pddl_pair(lowered, folder: Path) -> tuple[Path, Path]:
    from abpl.solve.pddl_text import task_pddl

    text = task_pddl(lowered.task)
    (folder / "domain.pddl").write_text(text.domain, encoding="utf-8")
    (folder / "problem.pddl").write_text(text.problem, encoding="utf-8")
    return folder / "domain.pddl", folder / "problem.pddl"


def test_translate_counts_operators_and_leaves_no_scratch(tmp_path: Path, monkeypatch) -> None:
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setenv("TMPDIR", str(scratch))
    import tempfile

    monkeypatch.setattr(tempfile, "tempdir", None)  # re-read TMPDIR
    domain, problem = _pddl_pair(_lowered(gripper(2)), tmp_path)
    run = downward.translate(domain, problem, timeout=60)
    assert run.ok and run.operators and run.operators > 0, run.output[-1000:]
    assert run.sas_bytes > 0 and not list(scratch.iterdir())
    # the same task through the files: FD's plan file's cost, in FD's own names
    solved = downward.solve_files(domain, problem, optimal=True, timeout=60)
    assert solved.status == SOLVED_OPTIMALLY and solved.cost == len(solved.plan) > 0
    assert not list(scratch.iterdir())


def test_translate_is_killed_at_its_timeout(tmp_path: Path) -> None:
    domain, problem = _pddl_pair(_lowered(gripper(14)), tmp_path)
    start = time.monotonic()
    run = downward.translate(domain, problem, timeout=0.02)  # Python starts slower
    assert run.returncode is None and not run.ok
    assert time.monotonic() - start < 10


def test_translate_reports_a_broken_file(tmp_path: Path) -> None:
    (tmp_path / "domain.pddl").write_text("(define (domain d) (:action", encoding="utf-8")
    (tmp_path / "problem.pddl").write_text("(define (problem p))", encoding="utf-8")
    run = downward.translate(tmp_path / "domain.pddl", tmp_path / "problem.pddl", timeout=60)
    assert run.returncode not in (0, None) and not run.ok and run.output
