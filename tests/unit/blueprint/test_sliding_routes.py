"""The bookshelf's three slides handed out together: the simulation's route model
(`ikeabot/demo/routes.py`, navigation's A* to each pushing stance) and the dispatcher's joint
rule give each lane the robot that reaches it without crossing another's route."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from ikeabot.dispatch import StepRun
from ikeabot.dispatch.assign import Choice, joint_assignment, overlap, route_gap

ROOT = Path(__file__).resolve().parents[3]
BOOKSHELF = ROOT / "examples" / "kits" / "bookshelf" / "bookshelf.yaml"
SHELVES = ("shelf[0]", "shelf[1]", "shelf[2]")


@pytest.fixture(scope="module")
def routes():
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, cell_work_frame, plan_layout
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.sim.world import World

    bp = make_blueprint(load_kit(BOOKSHELF), DEFAULT_ROBOTS, work=cell_work_frame)
    action = next(a.name for a in bp.model.actions if bp.kinds[a.name] == "slide_place")
    robots = {d.name: d.type for d in bp.robots}
    layout = plan_layout(bp, robots)
    with World() as w:
        cell = build_cell(w, bp, layout, 0)
        w.step(10)
        ex = SimExecutor(cell)

        def run(robot: str, shelf: str) -> StepRun:
            args = {"robot": robot, "shelf": shelf}
            return StepRun(0, None, action, (robot,), args, frozenset(), frozenset())  # type: ignore[arg-type]

        yield {(s, r): ex.route(run(r, s), r) for s in SHELVES for r in robots}


def test_every_slide_has_an_a_star_route_to_its_pushing_stance(routes) -> None:
    for (shelf, robot), route in routes.items():
        assert route is not None and route.robot == robot, (shelf, robot)
        assert len(route.points) >= 2 and route.length > 0.5, (shelf, robot)
    # the stances are the shelves' trailing ends, side by side 0.4 m apart
    ends = sorted((routes[(s, "assembler")].points[-1] for s in SHELVES), key=lambda p: p[1])
    gaps = [math.dist(a, b) for a, b in zip(ends, ends[1:])]
    assert all(0.35 <= g <= 0.45 for g in gaps), ends


def test_greedy_by_name_crosses_and_the_joint_choice_does_not(routes) -> None:
    order = ("assembler", "assembler_2", "deliverer")  # free since 0 s: by name
    greedy = dict(zip(SHELVES, order))
    # assembler_2 (from the far side) to shelf[1] and the deliverer to shelf[2] cross
    assert route_gap(routes[("shelf[1]", "assembler_2")], routes[("shelf[2]", "deliverer")]) == 0
    choices = [Choice(j, order, greedy[s]) for j, s in enumerate(SHELVES)]
    chosen = joint_assignment(choices, lambda j, q: routes[(SHELVES[j], q)])
    who = {SHELVES[j]: q for j, q in chosen.items()}
    # the assignment that built it in 80.8 s = its bound
    assert who == {"shelf[0]": "assembler", "shelf[1]": "deliverer", "shelf[2]": "assembler_2"}
    picked = [routes[(s, who[s])] for s in SHELVES]
    before = [routes[(s, greedy[s])] for s in SHELVES]
    # no two cross; their lanes overlap less than the greedy rule's (the deliverer passes
    # 0.24 m from the assembler's final approach, which it reaches first)
    assert all(route_gap(x, y) > 0.1 for i, x in enumerate(picked) for y in picked[i + 1 :])
    assert sum(overlap(x, y) for i, x in enumerate(picked) for y in picked[i + 1 :]) < sum(
        overlap(x, y) for i, x in enumerate(before) for y in before[i + 1 :]
    )
