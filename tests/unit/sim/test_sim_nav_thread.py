"""Navigation among robots and parts, and a screw turning without dragging the top round."""

from __future__ import annotations

import math

import numpy as np

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.navigate import occupancy, oriented_occupancy, robots_in_the_way
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import trans


def test_driving_straight_uses_the_outline_not_a_disc() -> None:
    with World() as w:
        w.add_floor()
        # two bars on the floor 0.7 m apart: a robot 0.36 m wide fits between them sideways
        w.add_part(PartSpec("a", "Leg", trans(0.0, 0.0, 0.0), (0.2, 0.025, 0.025), 0.045))
        w.add_part(PartSpec("b", "Leg", trans(0.0, 0.7, 0.0), (0.2, 0.025, 0.025), 0.045))
        r = add_robot(w, "r", (-1.5, 0.375, 0.0))
        w.step(2)
        disc = occupancy(w, r)
        exact = oriented_occupancy(w, r, 0.0)
        mid = np.array([0.2, 0.375])
        assert disc.occ[disc.cell(mid)] and not exact.occ[exact.cell(mid)]
        assert exact.occ[exact.cell(np.array([0.2, 0.05]))]


def test_a_robot_in_the_final_approach_is_seen() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        add_robot(w, "b", (1.2, 0.0, math.pi))
        w.step(2)
        assert robots_in_the_way(w, a, [(0.3, 0.0, 0.0)]) == []
        assert robots_in_the_way(w, a, [(0.7, 0.0, 0.0)]) == ["b"]


def test_spinning_a_leg_home_leaves_the_top_where_it_is() -> None:
    from ikeabot.sim.scenario import leg_in_top
    from ikeabot.sim.skills.manipulation import LEG
    from ikeabot.sim.skills.screw import Spin
    from ikeabot.sim.thread import ThreadState

    with World() as w:
        w.add_floor()
        w.add_static_box("platform", (0.275, 0.0, 0.09), (0.3, 0.25, 0.09))
        top = trans(0.0, -0.2755, 0.18)
        w.add_part(PartSpec("top", "TableTop", top, (0.2755, 0.2755, 0.025), 0.23))
        target = leg_in_top((0.026, 0.026))
        T_leg = top @ target @ trans(0.011, 0, 0)  # the screw tip 11 mm out: 11 turns to go
        w.add_part(PartSpec("leg", "Leg", T_leg, (0.2, 0.025, 0.025), 0.045))
        th = ThreadState.engage(w, "leg", "top", target, LEG)  # as Place leaves it
        w.threads["leg"] = th
        r = add_robot(w, "r", (1.5, -1.5, 0.0))
        w.step(5)
        before = w.part_pose("top")
        spin = Spin(r, th, 4.0 * math.pi)
        spin.enter(w)
        t = 0.0
        while not spin.update(w, t):
            w.step()
            t += w.dt
        th.seat(w)
        w.step(30)
        after = w.part_pose("top")
        assert 4.0 < t < 8.0  # 11 turns at 2 rev/s
        assert np.linalg.norm(after[:3, 3] - before[:3, 3]) < 0.001
        assert abs(math.atan2(after[1, 0], after[0, 0])) < math.radians(0.1)
        E = np.linalg.inv(after) @ w.part_pose("leg")
        assert np.linalg.norm(E[:3, 3] - target[:3, 3]) < 0.002
