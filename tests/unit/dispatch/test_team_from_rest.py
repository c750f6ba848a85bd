"""Rule 7: a robot named in a pending team step that its robots begin at rest (a carry, a
flip) takes no episode the plan puts after it.

The stool: while the two-robot carry of the lower top waited for the assembler to finish
screwing, the idle deliverer fetched the next lower leg (a later episode), so it was not at
rest when the carry could start, and the leg's hand-off waited on the carry: a deadlock.
Here `a` could start `solo(box[0])` at once, but the plan puts it after the lift it is named
in, which waits for `b` to prepare the crate: `a` waits and lifts first.
"""

from __future__ import annotations

from dispatch_fixtures import steps
from test_team_priority import CELL, TIMES

from abpl.api import check_text
from ikeabot.dispatch import DispatchPlan, run_timed

RECIPE = """
step prepare(b, crate);
step lift(robot, crate) where robot[0] = a, robot[1] = b;
step solo(a, box[0]);
step solo(b, box[1]);
step solo(a, box[2]);
"""


def test_a_robot_named_in_a_pending_lift_does_not_start_a_later_episode() -> None:
    checked = check_text(CELL, "cell.abpl")
    assert checked.ok
    plan = DispatchPlan.build(checked.model, steps(RECIPE))
    crew = run_timed(plan, lambda run: TIMES[run.action])
    b = crew.observer
    assert b.finished and b.goals_hold()
    ev = {e.index: e for e in b.events}
    assert ev[0].end == 5.0 and ev[1].start == 5.0  # the lift as soon as the crate is ready
    assert all(ev[j].start >= ev[1].end for j in (2, 3, 4))
