"""Panel fasteners: a robot with the Torq tool drives wood screws through a cleat's
pass-through holes into the plank under it, which draws the cleat home and fixes it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.sim.joins import HolePair, JoinState, pair_errors
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import TakeTool, run_skills
from ikeabot.sim.skills.fasten import Fasten, Fastener
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import inv, trans

PLANK = (0.2, 0.15, 0.015)  # half extents: 0.4 x 0.3 x 0.03 m
CLEAT = (0.05, 0.1, 0.01)  # 0.1 x 0.2 x 0.02 m, lying flat on the plank
TOP = 0.30  # the platform's height (the level hand reaches 0.3 m up and higher)
TARGET = trans(0.1, 0.05, 0.03)  # the cleat's frame in the plank's (the blueprint pose)
#: The cleat's two pass-through holes, from its upper face down into the plank.
PAIRS = (
    HolePair((0.05, 0.05, 0.0), (0.15, 0.10, 0.03), (0.0, 0.0, -1.0)),
    HolePair((0.05, 0.15, 0.0), (0.15, 0.20, 0.03), (0.0, 0.0, -1.0)),
)
SCREWS = tuple(
    Fastener("screw", "cleat", "cleat", (0.05, y, 0.02), (0.0, 0.0, -1.0), free=0.03)
    for y in (0.05, 0.15)
)


def _cell(w: World, gap: float):
    w.add_floor()
    w.add_static_box("platform", (0.2, 0.15, TOP / 2), (0.2, 0.15, TOP / 2))
    w.add_part(PartSpec("plank", "root", trans(0.0, 0.0, TOP), PLANK, 0.3))
    T = w.part_pose("plank") @ trans(0.0, 0.0, gap) @ TARGET
    w.add_part(PartSpec("cleat", "panel", T, CLEAT, 0.05))
    w.threads["cleat"] = JoinState.rest(w, "cleat", "plank", TARGET, PAIRS)
    return add_robot(w, "r0", (0.2 + 0.62, 0.15, math.pi))


def _error_mm(w: World) -> float:
    T = inv(TARGET) @ inv(w.part_pose("plank")) @ w.part_pose("cleat")
    return float(np.linalg.norm(T[:3, 3])) * 1000


@pytest.mark.slow
def test_two_screws_draw_a_cleat_home_and_fix_it() -> None:
    with World() as w:
        r = _cell(w, 0.004)
        (res,) = run_skills(w, [TakeTool(r)], 60.0)
        assert res.ok, res.message
        assert _error_mm(w) > 3.5
        (res,) = run_skills(w, [Fasten(r, "cleat", SCREWS)], 180.0)
        assert res.ok, res.message
        state = w.threads["cleat"]
        assert isinstance(state, JoinState) and state.fastened
        w.step(120)
        print(
            "pose error", _error_mm(w), [p.name for p in res.phases if p.name.startswith("drive")]
        )
        assert _error_mm(w) < 0.5
        assert max(e[1] for e in pair_errors(w, "cleat", "plank", PAIRS)) < 5e-4
        assert {a.kind for a in w.attachments.values() if a.child == "cleat"} == {"attached"}
