"""A re-plan starts from the observed state, where a robot may be mid-episode (the deliverer
still holding the leg it was to hand over when the assembler broke down): its episodes end
when it is back at its rest state of the first plan, so the crew is not stuck."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the Lack kit is not here")

#: Observed at 100.5 s of `ikeabot demo lack --faults breakdown=assembler@100` (seed 0): three
#: legs in their holes (two screwed), the deliverer holding the last one.
OBSERVED = {
    ("deliverer.arm", "holding"): "leg[3]",
    ("leg[3]", "held"): True,
    **{(f"leg[{k}].end", "attached_to"): f"table_top.hole[{k}]" for k in range(3)},
    **{(f"table_top.hole[{k}]", "attached_to"): f"leg[{k}].end" for k in range(3)},
    ("leg[0].end", "fastened"): True,
    ("leg[1].end", "fastened"): True,
}


def test_a_replan_from_a_robot_mid_episode_runs_to_the_end() -> None:
    from ikeabot.demo import make_blueprint
    from ikeabot.dispatch import DispatchPlan, run_timed
    from ikeabot.kit import load_kit
    from ikeabot.recovery import replan

    bp = make_blueprint(load_kit(KIT), ("deliverer", "assembler", "assembler_2"))
    first = DispatchPlan.build(*_solved(bp))
    rp = replan(bp, ["deliverer", "assembler_2"], OBSERVED)
    model, steps = rp.solution.lowered.model, rp.solution.steps

    plan = DispatchPlan.build(model, steps, rest=first.rest)
    ep = next(e for e in plan.episodes if e.robot == "deliverer")
    assert [plan.steps[j].step.action for j in ep.steps] == ["hand_off"]  # ends arm empty
    crew = run_timed(plan, lambda run: 10.0)
    assert crew.observer.finished and crew.observer.goals_hold(), crew.observer.aborted

    # the rest state taken from the observed start: the deliverer's episode runs from the
    # hand-off to the flip and waits on the screws, which wait on its hand-off: stuck
    stuck = run_timed(DispatchPlan.build(model, steps), lambda run: 10.0)
    assert not stuck.observer.finished and "no step can start" in str(stuck.observer.aborted)


def _solved(bp):
    from ikeabot.demo.run import solve_blueprint

    sol = solve_blueprint(bp)
    return sol.lowered.model, sol.steps
