"""Rule 6: a step that gave up on a robot busy with another step waits for that step."""

from __future__ import annotations

from dispatch_fixtures import PAPER

from ikeabot.dispatch import DispatchPlan, Outcome, run_timed
from ikeabot.sim.skills.navigate import IN_THE_WAY, robots_blocking

BLOCKED = f"navigate: deliverer {IN_THE_WAY} (waited 41 s)"


def _blocked_once(step: int):
    """The first attempt of `step` gives up on the deliverer in its way."""

    def fail(run, k):
        if run.index == step and k == 1:
            return Outcome(False, BLOCKED, blocked_by=("deliverer",))
        return None

    return fail


def test_a_step_blocked_by_a_busy_robot_waits_for_its_step(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    # place(assembler, leg[0]) (step 4, 26-39 s) runs while the deliverer picks up leg[1]
    # (step 3, 26-46 s): blocked by it, it is held until step 3 ends, and costs no attempt.
    crew = run_timed(plan, lambda run: PAPER[run.action], fail=_blocked_once(3), max_attempts=1)
    b = crew.observer
    assert b.finished and b.goals_hold() and b.aborted is None
    tries = [e for e in b.events if e.index == 3]
    assert [e.ok for e in tries] == [False, True]
    assert "held until step 3 ends" in tries[0].message
    pick = next(e for e in b.events if e.index == 2 and e.ok)
    assert tries[1].start >= pick.end
    assert tries[0].attempt == 0 and tries[1].attempt == 1
    assert not b.held


def test_a_step_blocked_by_an_idle_robot_counts_as_a_failed_attempt(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    # take_tool (step 13) runs after the deliverer's last hand-off: nothing else runs then.
    crew = run_timed(plan, lambda run: PAPER[run.action], fail=_blocked_once(12), max_attempts=1)
    b = crew.observer
    assert not b.finished and b.aborted is not None and "failed 1 times" in b.aborted


def test_the_blockers_are_read_from_the_navigation_message() -> None:
    names = ["deliverer", "assembler", "assembler_2"]
    msg = f"navigate: assembler_2, deliverer {IN_THE_WAY} (waited 41 s)"
    assert robots_blocking(msg, names) == ("deliverer", "assembler_2")
    assert robots_blocking("navigate: no path to the goal", names) == ()


def test_a_held_step_waits_for_its_blocker_to_be_done_not_just_to_end(
    lack_model, lack_steps
) -> None:
    # place(assembler, leg[0]) (step 4) gives up on the deliverer, busy picking up leg[1]
    # (step 3), and that pick-up fails once and is retried: the place stays held until the
    # pick-up is done (two steps that gave up on each other must not start again together:
    # seed 26 of the default fault model did, four times over)
    def fail(run, k):
        if run.index == 3 and k == 1:
            return Outcome(False, BLOCKED, blocked_by=("deliverer",))
        if run.index == 2 and k == 1:
            return "deliverer lost its grip on leg[1] (fingers closed, nothing held)"
        return None

    plan = DispatchPlan.build(lack_model, lack_steps)
    crew = run_timed(plan, lambda run: PAPER[run.action], fail=fail, max_attempts=2)
    b = crew.observer
    assert b.finished and b.goals_hold() and b.aborted is None
    picks = [e for e in b.events if e.index == 2]
    places = [e for e in b.events if e.index == 3]
    assert [e.ok for e in picks] == [False, True] and [e.ok for e in places] == [False, True]
    assert places[1].start >= picks[1].end  # not at the failed pick-up's end
    assert places[1].attempt == 1 and not b.held
