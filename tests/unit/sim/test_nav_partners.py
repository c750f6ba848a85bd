"""A driving robot does not stop for the partner of the step it is doing (a hand-off's giver,
a team step's other robot): that robot is meant to be close."""

from __future__ import annotations

import math

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.base import Skill
from ikeabot.sim.skills.navigate import _Coarse
from ikeabot.sim.world import World


class _Drive(Skill):
    """One coarse drive as a skill of robots `a` and `b` (its phases get that team)."""

    name = "drive"

    def __init__(self, a, b) -> None:
        super().__init__([a, b])
        self.a = a

    def plan(self, world):
        return [("coarse", lambda w: _Coarse(self.a, (3.0, 0.0, 0.0), 0.7))]


def test_the_skill_gives_its_phases_the_team() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        b = add_robot(w, "b", (0.0, 2.0, 0.0))
        sk = _Drive(a, b)
        sk.start(w)
        assert sk._phase is not None and sk._phase.team == ("a", "b")


def test_a_partner_that_steps_into_the_path_does_not_stop_the_driver() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = _Coarse(a, (3.0, 0.0, 0.0), 0.7, give_way=True)
        nav.team = ("a", "b")
        nav.enter(w)
        first = nav.legs[0]
        add_robot(w, "b", (1.6, 0.0, math.pi))  # the partner arrives on the path
        t = 0.0
        for _ in range(int(3.0 / w.dt)):
            nav.update(w, t)
            a.apply()
            w.step(1)
            t += w.dt
        # a drove into b's look-ahead zone (a stranger stops it 0.35 m short, see
        # test_nav_lookahead) and on along its first path: no stop, no new plan round b
        assert float(a.q_cmd[0]) > 0.7
        assert nav.legs and nav.legs[0] is first
