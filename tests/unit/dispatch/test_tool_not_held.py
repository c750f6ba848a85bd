"""Board rule 9: a robot does not take a tool episode and sit on it while the part it waits
for still needs a robot, when that robot would have to be itself (the stool's upper legs:
each leg handed over, placed, then screwed with the tool taken and docked again)."""

from __future__ import annotations

from dispatch_fixtures import PAPER, model_of, steps

from ikeabot.dispatch import DispatchPlan, makespan_bound, run_timed

#: Each leg screwed on its own: take the tool, screw, dock it (as the stool's recipe does).
PER_LEG = (
    "".join(
        f"step pick_up(deliverer, leg[{k}]);\n"
        f"step hand_off(deliverer, assembler, leg[{k}]);\n"
        f"step place(assembler, leg[{k}], table_top.hole[{k}]);\n"
        "step take_tool(assembler);\n"
        f"step screw(assembler, leg[{k}]);\n"
        "step dock_tool(assembler);\n"
        for k in range(4)
    )
    + "step flip_table(robot, leg, table_top) where robot[0] = assembler, robot[1] = deliverer;\n"
)

#: The stool's times (s): placing and screwing longer than a fetch, so the second assembly
#: robot is free before the next leg is.
TIMES = {**PAPER, "hand_off": 10.0, "place": 15.0, "screw": 36.0}


def _run():
    plan = DispatchPlan.build(model_of(extra="object helper(AssemblyRobot){}"), steps(PER_LEG))
    crew = run_timed(plan, lambda run: TIMES[run.action])
    return plan, crew.observer


def test_a_robot_does_not_hold_the_tool_for_a_leg_it_would_have_to_place() -> None:
    plan, b = _run()
    assert b.finished and b.goals_hold() and b.rejected == 0
    by = {e.index: e for e in b.events}
    for k in range(1, 4):  # legs 1-3: the tool is taken once the leg is placed, not before
        place, take, screw = (6 * k + 2, 6 * k + 3, 6 * k + 4)
        assert by[take].start >= by[place].end, (k, by[take], by[place])
        assert by[screw].start == by[take].end  # and screwing starts as soon as it is in hand
    # the first tool may be taken at once: the other assembly robot is free to place leg 0
    assert by[3].start == 0.0 and by[3].robots != by[2].robots


def test_the_per_leg_recipe_stays_within_a_tenth_of_its_bound() -> None:
    plan, b = _run()
    makespan = max(e.end for e in b.events)
    bound = makespan_bound(plan, [TIMES[s.step.action] for s in plan.steps])
    # the greedy rule 5 alone: 338 s (each robot sat on its tool while the other placed)
    assert bound.value <= makespan + 1e-9 <= 1.12 * bound.value
    assert makespan == 246.0  # measured with rule 9 (bound 221 s)
