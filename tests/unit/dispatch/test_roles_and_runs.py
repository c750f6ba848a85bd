"""Roles from ABPL types, episodes, and dispatching the Lack recipe with fixed durations."""

from __future__ import annotations

import pytest
from dispatch_fixtures import LACK_RECIPE, PAPER, model_of, steps

from abpl.interp import Interpreter
from ikeabot.dispatch import (
    Bus,
    Claim,
    DispatchError,
    DispatchPlan,
    makespan_bound,
    robots_of,
    run_timed,
)
from ikeabot.dispatch.board import Board


def _run(plan, table=PAPER, **kw):
    crew = run_timed(plan, lambda run: table[run.action], **kw)
    return crew.observer


def test_roles_come_from_the_types(lack_model, lack_steps) -> None:
    robots = robots_of(lack_model)
    assert {r: i.role for r, i in robots.items()} == {
        "deliverer": "DeliveryRobot",
        "assembler": "AssemblyRobot",
    }
    plan = DispatchPlan.build(lack_model, lack_steps)
    assert [(s.symbol, s.robot) for s in plan.slots[1]] == [
        ("giver", "deliverer"),
        ("taker", "assembler"),
    ]
    assert [s.symbol for s in plan.slots[18]] == ["robot[0]", "robot[1]"]
    assert plan.is_team(1) and plan.is_team(18) and not plan.is_team(0)


def test_episodes_run_from_rest_to_rest(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    eps = {(e.robot, e.steps) for e in plan.episodes}
    assert ("deliverer", (0, 1)) in eps and ("assembler", (1, 3)) in eps
    assert ("assembler", (12, 13, 14, 15, 16, 17)) in eps  # take the tool ... dock it
    assert ("deliverer", (18,)) in eps and ("assembler", (18,)) in eps
    hand0 = {plan.slot_episode[(1, "deliverer")], plan.slot_episode[(1, "assembler")]}
    assert any(set(g) == hand0 for g in plan.groups)  # a hand-off joins two episodes


def test_one_of_each_runs_every_step_by_role(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    b = _run(plan)
    assert b.finished and b.aborted is None and b.goals_hold()
    for e in b.events:
        if e.action in ("pick_up",):
            assert e.robots == ("deliverer",)
        if e.action in ("place", "take_tool", "screw", "dock_tool"):
            assert e.robots == ("assembler",)
    # the lone assembly robot does not take the tool while legs still need placing
    start = {e.index: e.start for e in b.events}
    end = {e.index: e.end for e in b.events}
    assert start[12] >= end[11]
    # what ran, in the order it started, is a valid plan
    ran = sorted(b.events, key=lambda e: (e.start, e.index))
    interp = Interpreter(lack_model)
    concrete = [
        plan.concrete(e.index, dict(zip([s.robot for s in plan.slots[e.index]], e.robots)))
        for e in ran
    ]
    assert interp.replay(concrete).ok
    makespan = max(end.values())
    bound = makespan_bound(plan, [PAPER[s.step.action] for s in plan.steps])
    assert bound.value <= makespan + 1e-9
    assert makespan <= 1.01 * bound.value  # the lone assembler: its tool episode after placing


def test_a_second_assembly_robot_screws_while_the_first_places(lack_steps) -> None:
    model = model_of(extra="object helper(AssemblyRobot){}")
    plan = DispatchPlan.build(model, lack_steps)
    b = _run(plan)
    assert b.finished and b.goals_hold()
    by = {e.index: e for e in b.events}
    screwer = by[13].robots[0]
    placer = by[3].robots[0]
    assert screwer != placer and {screwer, placer} == {"assembler", "helper"}
    assert all(by[j].robots == (screwer,) for j in (12, 13, 14, 15, 16, 17))
    assert by[12].start == 0.0  # the tool is taken at once: another robot can place
    assert by[13].start < by[6].end  # screwing leg0 overlaps placing leg1
    makespan = max(e.end for e in b.events)
    one = _run(DispatchPlan.build(model_of(), lack_steps))
    assert makespan < max(e.end for e in one.events) - 50
    bound = makespan_bound(plan, [PAPER[s.step.action] for s in plan.steps])
    assert bound.value <= makespan + 1e-9 <= 1.1 * bound.value + 1e-9


def test_a_failed_step_is_retried_by_the_same_robots(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    b = _run(
        plan,
        fail=lambda run, k: (
            "fingers closed on nothing"
            if run.action == "hand_off" and run.index == 4 and k == 1
            else None
        ),
    )
    assert b.finished and b.goals_hold()
    tries = [e for e in b.events if e.index == 4]
    assert [e.ok for e in tries] == [False, True]
    assert tries[0].robots == tries[1].robots


def test_a_step_that_keeps_failing_aborts_the_run(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    b = _run(plan, fail=lambda run, k: "no grasp" if run.action == "place" else None)
    assert not b.finished and b.aborted is not None
    assert "failed 3 times: no grasp" in b.aborted


def test_the_world_must_show_what_the_step_says(lack_model, lack_steps) -> None:
    from ikeabot.dispatch import Done, Start

    plan = DispatchPlan.build(lack_model, lack_steps)
    b = Board(plan)
    assert b.apply(Claim(0, "deliverer", (("deliverer", "deliverer"),), 0.0))
    assert b.apply(Start(0, "deliverer", 0.0))
    b.apply(Done(0, "deliverer", True, 20.0, "", ((("deliverer.arm", "holding"), None),)))
    assert b.status[0] == "pending" and b.mismatches
    assert "deliverer.arm.holding is None, expected leg[0]" in b.events[-1].message


def test_racing_claims_are_settled_the_same_way_everywhere(lack_model, lack_steps) -> None:
    model = model_of(extra="object helper(AssemblyRobot){}")
    plan = DispatchPlan.build(model, lack_steps)
    bus = Bus()
    boards = [Board(plan) for _ in range(3)]
    bus.publish(Claim(12, "assembler", (("assembler", "assembler"),), 0.0))
    bus.publish(Claim(12, "helper", (("assembler", "helper"),), 0.0))  # the same step: loses
    bus.publish(Claim(0, "assembler", (("deliverer", "assembler"),), 0.0))  # wrong role
    for b in boards:
        for m in bus.subscribe().drain():
            b.apply(m)
    assert all(b.claims.keys() == {12} and b.claims[12].lead == "assembler" for b in boards)
    assert all(b.rejected == 2 for b in boards)


def test_a_step_without_robot_cannot_be_dispatched() -> None:
    text = """
type Robot { property(bool) busy = False; }
type Box { property(bool) open = False; }
object r(Robot){}
object b(Box){}
action open_box(box(Box)) { pre { box.open == False; } post { box.open = True; } }
goal g() { b.open == True; }
"""
    from abpl.api import check_text

    model = check_text(text, "t.abpl").model
    with pytest.raises(DispatchError, match="uses no robot"):
        DispatchPlan.build(model, steps("step open_box(b);"))


def test_recipe_text_helper_matches_the_fixture() -> None:
    assert LACK_RECIPE.count("step ") == 19


def test_the_lone_robot_bound_orders_its_episodes(lack_model, lack_steps) -> None:
    from ikeabot.dispatch.bound import bound_order

    plan = DispatchPlan.build(lack_model, lack_steps)
    order = bound_order(plan)
    added = {(e.before, e.after) for e in order.edges.values() if e.reason == "lone robot"}
    assert (11, 12) in added  # the last place before take_tool (the assembler is alone)
    assert (17, 18) in added  # docking the tool before the flip
    two = DispatchPlan.build(model_of(extra="object helper(AssemblyRobot){}"), lack_steps)
    assert not any(
        e.reason == "lone robot" and e.after == 12 for e in bound_order(two).edges.values()
    )
