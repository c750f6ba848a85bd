"""Board rule 8: one-robot steps handed out in the same moment get their robots jointly."""

from __future__ import annotations

from dispatch_fixtures import steps

from abpl.api import check_text
from ikeabot.dispatch import DispatchPlan, makespan_bound, run_timed
from ikeabot.dispatch.assign import Choice, Route, conflict, joint_assignment, route_gap

CELL = """
type Robot { object arm { property(Object) holding = None; } }
type Shelf { property(bool) placed = False; }
object a(Robot){}
object b(Robot){}
object c(Robot){}
group shelf(Shelf)[3]{}
action slide(robot(Robot), shelf(Shelf)) {
  pre { robot.arm.holding == None; shelf.placed == False; }
  post { shelf.placed = True; }
}
goal g() { shelf[0].placed; shelf[1].placed; shelf[2].placed; }
"""

RECIPE = """
step slide(a, shelf[0]);
step slide(a, shelf[1]);
step slide(a, shelf[2]);
"""

#: Robots waiting in a column at x = 0 (a lowest), the shelves' stances in a column at x = 4
#: the other way up (shelf[0] highest): by name, a drives up to shelf[0] and c down to
#: shelf[2], across each other's way.
START = {"a": (0.0, 0.0), "b": (0.0, 1.0), "c": (0.0, 2.0)}
LANE = {"shelf[0]": (4.0, 2.0), "shelf[1]": (4.0, 1.0), "shelf[2]": (4.0, 0.0)}
WIDTH = 0.36


class Straight:
    """Routes as straight lines from where each robot waits to the shelf's stance."""

    def __init__(self) -> None:
        self.asked = 0

    def route(self, run, robot: str) -> Route:
        self.asked += 1
        return Route(robot, (START[robot], LANE[run.args["shelf"]]), WIDTH)


def _plan() -> DispatchPlan:
    checked = check_text(CELL, "cell.abpl")
    assert checked.ok, [d.message for d in checked.diagnostics]
    return DispatchPlan.build(checked.model, steps(RECIPE))


def _who(crew) -> dict[str, str]:
    """Shelf -> the robot that slid it."""
    b = crew.observer
    return {b.plan.steps[e.index].step.args[1]: e.robots[0] for e in b.events if e.ok}


def _routes(who: dict[str, str]) -> list[Route]:
    return [Route(r, (START[r], LANE[s]), WIDTH) for s, r in who.items()]


def test_greedy_by_name_sends_crossing_routes() -> None:
    crew = run_timed(_plan(), lambda run: 10.0)
    who = _who(crew)
    assert who == {"shelf[0]": "a", "shelf[1]": "b", "shelf[2]": "c"}
    routes = _routes(who)
    assert route_gap(routes[0], routes[2]) == 0.0  # a's and c's routes cross


def test_joint_rule_gives_each_lane_the_robot_that_reaches_it_without_crossing() -> None:
    model = Straight()
    plan = _plan()
    crew = run_timed(plan, lambda run: 10.0, routes=model)
    b = crew.observer
    assert b.finished and b.goals_hold() and b.rejected == 0
    who = _who(crew)
    assert who == {"shelf[0]": "c", "shelf[1]": "b", "shelf[2]": "a"}
    routes = _routes(who)
    assert not any(conflict(x, y) for i, x in enumerate(routes) for y in routes[i + 1 :])
    assert all(e.start == 0.0 for e in b.events)  # the three start together
    assert model.asked > 0
    # the bound does not depend on who does what
    bound = makespan_bound(plan, [10.0] * 3)
    assert max(e.end for e in b.events) >= bound.value


def test_a_claim_made_earlier_in_the_moment_counts_as_a_fixed_route() -> None:
    # shelf[1]'s robot is already chosen (b); a and c still choose between shelf[0] and
    # shelf[2]: going straight, a to shelf[0] crosses b's route, as c to shelf[2] does
    fixed = [Route("b", (START["b"], LANE["shelf[1]"]), WIDTH)]
    choices = [Choice(0, ("a", "c"), "a"), Choice(2, ("a", "c"), "c")]
    names = {0: "shelf[0]", 2: "shelf[2]"}
    chosen = joint_assignment(
        choices, lambda j, q: Route(q, (START[q], LANE[names[j]]), WIDTH), fixed
    )
    assert chosen == {0: "c", 2: "a"}


def test_without_routes_the_greedy_choice_stands() -> None:
    choices = [Choice(0, ("a", "b"), "a"), Choice(1, ("a", "b"), "b")]
    assert joint_assignment(choices, lambda j, q: None) == {0: "a", 1: "b"}
    # equal lengths and no conflict: the greedy order breaks the tie
    same = lambda j, q: Route(q, ((0.0, 5.0 * j), (1.0, 5.0 * j)), WIDTH)  # noqa: E731
    assert joint_assignment(choices, same) == {0: "a", 1: "b"}


def test_conflict_is_a_crossing_or_a_shared_lane_not_a_neighbouring_one() -> None:
    up = Route("a", ((0.0, 0.0), (4.0, 2.0)), WIDTH)
    down = Route("c", ((0.0, 2.0), (4.0, 0.0)), WIDTH)
    assert conflict(up, down)
    # side by side 0.4 m apart (two slid shelves' stances): each keeps its lane
    left = Route("a", ((0.0, 0.0), (3.0, 0.0)), WIDTH)
    right = Route("b", ((0.0, 0.4), (3.0, 0.4)), WIDTH)
    assert not conflict(left, right)
    # one behind the other in the same lane, head on
    head_on = Route("b", ((3.0, 0.1), (0.5, 0.1)), WIDTH)
    assert conflict(left, head_on)
    # a robot that stays where it stands (a one-point route) in another's way
    standing = Route("c", ((1.5, 0.2),), WIDTH)
    assert conflict(left, standing) and not conflict(right, Route("c", ((1.5, 1.2),), WIDTH))
