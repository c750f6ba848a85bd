"""The stances a panel's fasten skill will still work at (`Fasten.stances_ahead`) are space
it claims: a robot at rest on the second fastener's stance is found in its way
(ikeabot/demo/aside.py) while the first one is driven, and no longer once both are."""

from __future__ import annotations

import math

import numpy as np
from sim_scenes import resting_on_holes, root_on_platform

from ikeabot.demo.aside import Asides, blocking, drives, in_claim
from ikeabot.sim.joins import HolePair
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import SkillStatus, TakeTool, run_skills
from ikeabot.sim.skills.fasten import Fasten, Fastener
from ikeabot.sim.world import World
from ikeabot.transforms import trans

PLANK = (0.2, 0.15, 0.015)
CLEAT = (0.05, 0.1, 0.01)
TARGET = trans(0.1, 0.05, 0.03)
PAIRS = (
    HolePair((0.05, 0.05, 0.0), (0.15, 0.10, 0.03), (0.0, 0.0, -1.0)),
    HolePair((0.05, 0.15, 0.0), (0.15, 0.20, 0.03), (0.0, 0.0, -1.0)),
)
#: Two screws driven down through the cleat, 0.1 m apart: two stances 0.1 m apart.
SCREWS = (
    Fastener("screw", "cleat", "cleat", (0.05, 0.05, 0.02), (0.0, 0.0, -1.0), free=0.03),
    Fastener("screw", "cleat", "cleat", (0.05, 0.15, 0.02), (0.0, 0.0, -1.0), free=0.03),
)


def test_a_robot_at_rest_on_a_stance_ahead_is_in_the_fasten_skills_way() -> None:
    with World() as w:
        root_on_platform(w, "plank", PLANK, 0.3, 0.30)
        resting_on_holes(w, "cleat", "plank", (CLEAT, 0.05), TARGET, PAIRS, 0.004)
        r = add_robot(w, "r0", (0.2 + 0.62, 0.15, math.pi))
        (res,) = run_skills(w, [TakeTool(r)], 60.0)
        assert res.ok, res.message
        fasten = Fasten(r, "cleat", SCREWS)
        assert fasten.stances_ahead() == {}  # not planned yet
        fasten.start(w)
        ahead = fasten.stances_ahead()["r0"]
        assert len(ahead) == 2  # both, before the first drive
        # a robot at rest elsewhere, whose waiting spot would be the second stance
        other = add_robot(w, "o", (3.0, 3.0, 0.0))
        w.step(2)
        second = ahead[1]
        ways = drives({1: fasten})
        assert [d.stance for d in ways].count(True) == 2
        # a stance counts whole, even for a robot already standing there
        assert blocking(w, other, second, ways, final_only=True)
        assert in_claim(w, other, (3.0, 3.0, 0.0), ways) is False
        # run it to the first fastener's drive: the stance ahead is the second one only
        for _ in range(int(90.0 / w.dt)):
            fasten.tick(w)
            for rb in w.robots.values():
                rb.apply()
            w.step(1)
            if fasten.state.startswith("ring_pre_0") or fasten.status is not SkillStatus.RUNNING:
                break
        assert fasten.state == "ring_pre_0", fasten.result
        assert fasten.stances_ahead() == {"r0": [second]}
        assert np.allclose(second[:2], ahead[1][:2])
        # the aside rule sends a robot at rest that would wait there elsewhere, off it
        asides = Asides()
        spot = asides.spot(w, "o", other, second, {1: fasten}, {})
        assert math.dist(spot[:2], second[:2]) > 0.5 and not in_claim(w, other, spot, ways)
