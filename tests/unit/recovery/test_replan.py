"""Re-planning from an observed state through the compiler's pipeline (no simulation)."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the Lack kit is not here")


@pytest.fixture(scope="module")
def bp():
    from ikeabot.demo import make_blueprint
    from ikeabot.kit import load_kit

    return make_blueprint(load_kit(KIT), ("deliverer", "assembler", "assembler_2"))


def test_replan_starts_from_the_observed_state(bp) -> None:
    from ikeabot.recovery import replan

    spot = sorted(bp.spots)[0]
    leg = bp.spots[spot]
    observed = {
        (f"{leg}.end", "attached_to"): spot,
        (spot, "attached_to"): f"{leg}.end",
        (f"{leg}.end", "fastened"): True,
        (f"{leg}", "held"): False,
        ("assembler.arm", "holding"): "assembler.torq",
        ("assembler", "tool_docked"): False,
    }
    rp = replan(bp, ["deliverer", "assembler", "assembler_2"], observed)
    texts = [s.text() for s in rp.solution.steps]
    assert not any(f"pick_up(deliverer, {leg})" in t for t in texts)  # it is in its hole
    assert not any(f"screw(assembler, {leg})" in t for t in texts)  # and fastened
    assert not any("take_tool(assembler)" in t for t in texts)  # the tool is in its hand
    assert sum("pick_up" in t for t in texts) == len(bp.spots) - 1
    assert (f"{leg}.end", "fastened", "True") in rp.initial
    assert rp.solution.replayed  # the interpreter confirmed it from the new initial state


def test_replan_without_a_broken_robot(bp) -> None:
    from ikeabot.recovery import replan

    rp = replan(bp, ["deliverer", "assembler"], {})
    robots = {r for s in rp.solution.steps for r in s.text().split("(")[1].split(",")}
    assert "assembler_2" not in {r.strip(" );") for r in robots}
    assert [d.name for d in rp.blueprint.robots] == ["deliverer", "assembler"]


def test_a_crew_that_cannot_finish_gets_a_verdict(bp) -> None:
    from ikeabot.recovery import CrewCannotFinish, replan

    with pytest.raises(CrewCannotFinish) as e:
        replan(bp, ["assembler"], {})
    assert "assembler" in e.value.message


def test_the_replans_team_step_is_staffed_by_the_robots_still_working(bp) -> None:
    """The dispatcher gives a team step to whichever robots fit: after a breakdown the
    re-plan's dispatch plan knows only the robots still working, so the flip cannot go to
    the broken one (in its text, its slots, or the robots the dispatcher can choose from)."""
    from ikeabot.dispatch import DispatchPlan
    from ikeabot.recovery import replan

    rp = replan(bp, ["deliverer", "assembler"], {})
    plan = DispatchPlan.build(rp.solution.lowered.model, rp.solution.steps)
    assert set(plan.robots) == {"deliverer", "assembler"}
    team = [j for j in range(len(plan.steps)) if plan.is_team(j)]  # hand-offs, the flip
    assert any(plan.steps[j].step.action == rp.blueprint.team_action for j in team)
    for j in team:
        assert "assembler_2" not in plan.steps[j].text()
        assert {sl.robot for sl in plan.slots[j]} <= {"deliverer", "assembler"}
    assert all("assembler_2" not in s.text() for s in rp.solution.steps)


def test_the_replan_is_checked_with_the_first_plans_work_frame(bp, monkeypatch) -> None:
    """The new recipe is checked against the way up the first plan was (session 6 review:
    it was checked without the work frame, as if the base part lay as in the kit)."""
    import numpy as np

    import ikeabot.demo.capability as capability
    from ikeabot.demo.cell import cell_work_frame
    from ikeabot.recovery import replan

    seen = []
    real = capability.check_buildable

    def spy(b, steps, work=None):
        seen.append(work)
        return real(b, steps, work)

    monkeypatch.setattr(capability, "check_buildable", spy)
    work = cell_work_frame(bp)
    replan(bp, ["deliverer", "assembler"], {}, work=work)
    assert len(seen) == 1 and seen[0] is not None and np.allclose(seen[0], work)
