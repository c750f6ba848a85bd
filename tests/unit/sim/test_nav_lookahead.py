"""A driving robot stops for a robot that came into its way after it planned its path."""

from __future__ import annotations

import math

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.navigate import LOOKAHEAD, _Coarse
from ikeabot.sim.world import World


def test_a_robot_that_steps_into_the_path_stops_the_driver_short() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = _Coarse(a, (3.0, 0.0, 0.0), 0.7)
        nav.enter(w)
        assert nav.legs  # planned straight along x while the way was clear
        add_robot(w, "b", (1.6, 0.0, math.pi))  # then b arrives on the path
        t = 0.0
        for _ in range(int(6.0 / w.dt)):
            nav.update(w, t)
            a.apply()
            w.step(1)
            t += w.dt
        x = float(a.base_pose()[0])
        # a stopped before touching b (bases 0.58 m long): b's rear at 1.31, a's front at x + 0.29
        assert x + 0.29 < 1.31 - 0.005
        assert x > 1.31 - 0.29 - LOOKAHEAD - 0.3  # it did drive until b was near
        # and planned again from there, round b
        assert nav.legs and 1.31 - 0.29 - LOOKAHEAD - 0.3 < float(nav.legs[0].path[0][0]) <= x
        assert min(math.hypot(p[0] - 1.6, p[1]) for p in nav.legs[0].path) > 0.4
