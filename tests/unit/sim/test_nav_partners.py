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


def test_a_partner_in_the_final_approach_is_not_waited_for_a_stranger_is() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        add_robot(w, "b", (2.1, 0.0, math.pi))  # where a's straight final approach ends
        w.step(2)
        alone = _Coarse(a, (1.0, 0.0, 0.0), 0.7, final=(1.6, 0.0))
        alone.enter(w)
        assert not alone.legs and alone.blocked.startswith("b in the way")
        partner = _Coarse(a, (1.0, 0.0, 0.0), 0.7, final=(1.6, 0.0))
        partner.team = ("a", "b")  # a hand-off's giver, a team step's other robot
        partner.enter(w)
        assert partner.legs and not partner.blocked
