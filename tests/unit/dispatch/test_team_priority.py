"""Team steps first: once a team step can go, its robots finish their step and join."""

from __future__ import annotations

from dispatch_fixtures import steps

from abpl.api import check_text
from ikeabot.dispatch import DispatchPlan, makespan_bound, run_timed

CELL = """
type Robot { object arm { property(Object) holding = None; } }
type Box { property(bool) done = False; }
type Crate { property(bool) ready = False; property(bool) lifted = False; }
object a(Robot){}
object b(Robot){}
group box(Box)[3]{}
object crate(Crate){}
action prepare(robot(Robot), crate(Crate)) {
  pre { robot.arm.holding == None; }
  post { crate.ready = True; }
}
action solo(robot(Robot), box(Box)) {
  pre { robot.arm.holding == None; box.done == False; }
  post { box.done = True; }
}
action lift(robot(Robot)[2], crate(Crate)) {
  pre { crate.ready; robot[0].arm.holding == None; robot[1].arm.holding == None; }
  post { crate.lifted = True; }
}
goal g() { box[0].done; box[1].done; box[2].done; crate.lifted; }
"""

RECIPE = """
step prepare(a, crate);
step solo(b, box[0]);
step solo(b, box[1]);
step solo(a, box[2]);
step lift(robot, crate) where robot[0] = a, robot[1] = b;
"""

TIMES = {"prepare": 5.0, "solo": 10.0, "lift": 7.0}


def _plan() -> DispatchPlan:
    checked = check_text(CELL, "cell.abpl")
    assert checked.ok, [d.message for d in checked.diagnostics]
    return DispatchPlan.build(checked.model, steps(RECIPE))


def test_team_step_reserves_robots_and_waits_for_the_busy_one() -> None:
    plan = _plan()
    crew = run_timed(plan, lambda run: TIMES[run.action])
    b = crew.observer
    assert b.finished and b.goals_hold()
    ev = {e.index: e for e in b.events}
    # t=5: `a` is free and a singleton (solo box[1] or box[2]) is ready, but the lift is
    # ready too: `a` waits for `b` to finish solo(box[0]) at t=10 and both lift.
    assert ev[0].end == 5.0 and ev[1].end == 10.0
    assert ev[4].start == 10.0 and set(ev[4].robots) == {"a", "b"}
    assert all(ev[j].start >= ev[4].end for j in (2, 3))
    # after the lift, the two singletons go to the two robots, whoever the plan named
    assert {ev[2].robots[0], ev[3].robots[0]} == {"a", "b"}
    claims = [m for m in crew.bus.log if type(m).__name__ == "Claim"]
    assert claims[2].step == 4 and claims[2].t == 5.0  # claimed (reserved) as soon as ready


def test_without_robot_fluents_the_order_is_only_the_crate() -> None:
    plan = _plan()
    red = plan.order.reduced()
    assert red.preds(4) == [0] and red.preds(1) == red.preds(2) == red.preds(3) == []
    bound = makespan_bound(plan, [TIMES[s.step.action] for s in plan.steps])
    # both robots are needed by the lift: work (5 + 3*10 + 2*7) / 2 = 24.5
    assert bound.parts["work:crew"] == 24.5
    assert bound.critical_path == 12.0
