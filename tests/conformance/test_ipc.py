"""IPC domains written in ABPL (examples/abpl/ipc/): each instance solves to the optimal cost
that Fast Downward's astar(lmcut()) finds on the original IPC PDDL (computed here, from
../shared/ipc), its recipe replays in the ABPL interpreter, and the lowered plan passes
unified-planning's plan validator against the PDDL we emit; and the PDDL we emit has at
most 1.5x the IPC domain's actions as schemas, grounding to as many operators in Fast
Downward's translator as the original (bench/ipc_domains.py prints both side by side)."""

from __future__ import annotations

from pathlib import Path

import pytest
from reference_material import SHARED, shared_file

from abpl.api import check_file
from abpl.pipeline import solve_checked
from abpl.solve import downward

ROOT = Path(__file__).resolve().parents[2]
IPC_ABPL = ROOT / "examples" / "abpl" / "ipc"
# (ABPL instance, IPC folder, IPC problem file)
INSTANCES = [
    ("visitall/problem02_full.abpl", "visitall-opt11-strips", "problem02-full.pddl"),
    ("visitall/problem03_full.abpl", "visitall-opt11-strips", "problem03-full.pddl"),
    ("visitall/problem04_full.abpl", "visitall-opt11-strips", "problem04-full.pddl"),
    ("miconic/s1_0.abpl", "miconic", "s1-0.pddl"),
    ("miconic/s2_0.abpl", "miconic", "s2-0.pddl"),
    ("miconic/s3_0.abpl", "miconic", "s3-0.pddl"),
    ("miconic/s4_0.abpl", "miconic", "s4-0.pddl"),
    ("logistics/logistics_4_0.abpl", "logistics00", "probLOGISTICS-4-0.pddl"),
    ("logistics/logistics_4_1.abpl", "logistics00", "probLOGISTICS-4-1.pddl"),
    ("logistics/logistics_5_0.abpl", "logistics00", "probLOGISTICS-5-0.pddl"),
    ("satellite/p01.abpl", "satellite", "p01-pfile1.pddl"),
    ("satellite/p02.abpl", "satellite", "p02-pfile2.pddl"),
    ("satellite/p03.abpl", "satellite", "p03-pfile3.pddl"),
    ("elevators/p01.abpl", "elevators-opt08-strips", "p01.pddl"),
    ("elevators/p02.abpl", "elevators-opt08-strips", "p02.pddl"),
    ("driverlog/p01.abpl", "driverlog", "p01.pddl"),
    ("driverlog/p02.abpl", "driverlog", "p02.pddl"),
    ("driverlog/p03.abpl", "driverlog", "p03.pddl"),
]


def _translator_operators(domain: Path, problem: Path) -> int:
    """The operators Fast Downward's translator grounds for a task."""
    run = downward.translate(domain, problem, timeout=300)
    assert run.ok and run.operators is not None, run.output[-2000:]
    return run.operators


def _ipc_optimum(folder: str, problem: str) -> int:
    """The optimal plan cost of the original IPC task, by Fast Downward astar(lmcut())."""
    ipc = shared_file("ipc", folder)
    result = downward.solve_files(ipc / "domain.pddl", ipc / problem, optimal=True, timeout=120)
    assert result.status == "solved-optimally" and result.cost is not None, result.detail
    return result.cost


@pytest.mark.parametrize("instance, folder, problem", INSTANCES, ids=[i[0] for i in INSTANCES])
def test_ipc_instance_solves_to_the_ipc_optimum(
    instance: str, folder: str, problem: str, tmp_path: Path
) -> None:
    from unified_planning.engines import ValidationResultStatus
    from unified_planning.plans import ActionInstance, SequentialPlan
    from unified_planning.shortcuts import PlanValidator

    from abpl.lower.to_up import to_up
    from abpl.solve import engine

    want = _ipc_optimum(folder, problem)
    checked = check_file(IPC_ABPL / instance)
    assert checked.model is not None, [str(d) for d in checked.diagnostics]
    results: list = []
    real = engine.solve

    def spy(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    from unittest import mock

    with mock.patch.object(engine, "solve", spy):
        sol = solve_checked(checked, optimal=True, timeout=120)
    assert sol.status == "solved-optimally", sol.status
    assert sol.replayed
    assert sol.plan_cost == want
    up = to_up(sol.lowered.task)
    plan = SequentialPlan(
        [
            ActionInstance(up.actions[s.action], [up.objects[a] for a in s.args])
            for s in results[-1].plan
        ]
    )
    with PlanValidator(name="sequential_plan_validator") as validator:
        outcome = validator.validate(up.problem, plan)
    assert outcome.status == ValidationResultStatus.VALID, outcome.reason


def test_ipc_folder_is_beside_the_suite() -> None:
    if not (SHARED / "ipc").exists():
        pytest.skip("../shared/ipc is absent")
    assert (IPC_ABPL / "visitall" / "domain.abpl").exists()


@pytest.mark.parametrize("instance, folder, problem", INSTANCES, ids=[i[0] for i in INSTANCES])
def test_ipc_instance_schemas_and_operators_match_the_original(
    instance: str, folder: str, problem: str, tmp_path: Path
) -> None:
    from abpl.diagnostics import DiagnosticSink
    from abpl.lower import lower_model
    from abpl.solve.pddl_text import task_pddl

    ipc = shared_file("ipc", folder)
    checked = check_file(IPC_ABPL / instance)
    assert checked.model is not None, [str(d) for d in checked.diagnostics]
    lowered = lower_model(checked.model, DiagnosticSink())
    schemas = [s for s in lowered.task.schemas if not s.bookkeeping]
    actions = (ipc / "domain.pddl").read_text().lower().count("(:action")
    assert len(schemas) <= 1.5 * actions, [s.name for s in schemas]
    text = task_pddl(lowered.task)
    (tmp_path / "domain.pddl").write_text(text.domain)
    (tmp_path / "problem.pddl").write_text(text.problem)
    ours = _translator_operators(tmp_path / "domain.pddl", tmp_path / "problem.pddl")
    assert ours == _translator_operators(ipc / "domain.pddl", ipc / problem)
