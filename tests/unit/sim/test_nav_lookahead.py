"""A robot that gives way (idle, going to its waiting spot) stops for a robot that came into
its way after it planned its path: it waits while that robot moves, and plans round it once
it stands still. A robot doing a step drives on."""

from __future__ import annotations

import math

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.navigate import LOOKAHEAD, _Coarse, robots_in_the_way
from ikeabot.sim.world import World


def _drive(w: World, nav: _Coarse, a, seconds: float, t: float = 0.0, each=None) -> float:
    for _ in range(int(seconds / w.dt)):
        nav.update(w, t)
        for r in w.robots.values():
            r.apply()
        w.step(1)
        t += w.dt
        if each is not None:
            each(t)
    return t


def test_a_robot_that_steps_into_the_path_stops_the_driver_short() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = _Coarse(a, (3.0, 0.0, 0.0), 0.7, give_way=True)
        nav.enter(w)
        assert nav.legs  # planned straight along x while the way was clear
        add_robot(w, "b", (1.6, 0.0, math.pi))  # then b arrives on the path
        stops: list[float] = []
        touched: list[float] = []

        def each(t: float) -> None:
            if nav._held is not None and not stops:
                stops.append(float(a.base_pose()[0]))
            if robots_in_the_way(w, a, [a.base_pose()], margin=0.0):
                touched.append(t)

        _drive(w, nav, a, 6.0, each=each)
        # a stopped before touching b (bases 0.58 m long): b's rear at 1.31, a's front at x + 0.29
        assert stops and stops[0] + 0.29 < 1.31 - 0.005
        assert stops[0] > 1.31 - 0.29 - LOOKAHEAD - 0.3  # it did drive until b was near
        assert not touched
        # and, b standing still, planned again from there, round b
        assert nav.legs and 1.31 - 0.29 - LOOKAHEAD - 0.3 < float(nav.legs[0].path[0][0])
        assert min(math.hypot(p[0] - 1.6, p[1]) for p in nav.legs[0].path) > 0.4


def test_a_robot_that_crosses_the_path_is_waited_for_not_planned_round() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        b = add_robot(w, "b", (1.4, -0.9, math.pi / 2))
        w.step(2)
        nav = _Coarse(a, (3.0, 0.0, 0.0), 0.7, give_way=True)
        nav.enter(w)
        b_nav = _Coarse(b, (1.4, 1.2, math.pi / 2), 0.7)  # b drives across a's path
        b_nav.enter(w)
        held: list[float] = []
        t = 0.0
        for _ in range(int(9.0 / w.dt)):
            nav.update(w, t)
            b_nav.update(w, t)
            for r in w.robots.values():
                r.apply()
            w.step(1)
            t += w.dt
            if nav._held is not None:
                held.append(t)
        assert held  # a stopped for b
        # once b had passed, a planned again straight on, not round where b crossed
        assert nav.legs and max(abs(float(p[1])) for p in nav.legs[0].path) < 0.05
        assert float(a.base_pose()[0]) > 2.5


def test_a_robot_doing_a_step_does_not_stop_for_one_that_steps_into_its_path() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = _Coarse(a, (3.0, 0.0, 0.0), 0.7)  # give_way=False
        nav.enter(w)
        first = nav.legs[0]
        add_robot(w, "b", (1.6, 0.0, math.pi))
        _drive(w, nav, a, 3.0)
        assert nav._held is None and nav.legs[0] is first
        assert float(a.q_cmd[0]) > 0.7
