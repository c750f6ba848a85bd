"""Panel fasteners: a robot with the Torq tool drives wood screws through a cleat's
pass-through holes into the plank under it, which draws the cleat home and fixes it."""

from __future__ import annotations

import math

import numpy as np
import pytest
from sim_scenes import resting_on_holes, root_on_platform

from ikeabot.sim.joins import HolePair, JoinState, pair_errors
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import TakeTool, run_skills
from ikeabot.sim.skills.fasten import Fasten, Fastener
from ikeabot.sim.world import World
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
    root_on_platform(w, "plank", PLANK, 0.3, TOP)
    resting_on_holes(w, "cleat", "plank", (CLEAT, 0.05), TARGET, PAIRS, gap)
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


#: A panel standing on its end edge on the plank (0.018 m thick), on a cam bolt in the plank:
#: the cam sits in its outer face 24 mm above the edge, turned about a level axis.
PANEL = (0.009, 0.15, 0.1)
LOW = 0.05  # the low platform: the tool comes from above, its ring low beside the face
PANEL_AT = trans(0.34, 0.0, 0.03)
CAM_PAIR = (HolePair((0.009, 0.15, 0.0), (0.349, 0.15, 0.03), (0.0, 0.0, -1.0)),)
CAM = Fastener("cam", "panel", "panel", (0.018, 0.15, 0.024), (-1.0, 0.0, 0.0))


def _standing(w: World, gap: float):
    root_on_platform(w, "plank", PLANK, 0.3, LOW)
    resting_on_holes(w, "panel", "plank", (PANEL, 0.1), PANEL_AT, CAM_PAIR, gap)
    return add_robot(w, "r0", (1.0, 0.15, math.pi))


@pytest.mark.slow
@pytest.mark.parametrize(("gap", "caught"), [(0.003, True), (0.006, False)])
def test_a_cam_turned_from_above_draws_a_standing_panel_home(gap: float, caught: bool) -> None:
    """The cam's axis is level: the tool comes from above. A 3 mm gap is drawn home within
    the cam's 4 mm draw; a 6 mm one is not caught, and the panel stays where it rests."""
    with World() as w:
        r = _standing(w, gap)
        (res,) = run_skills(w, [TakeTool(r)], 60.0)
        assert res.ok, res.message
        (res,) = run_skills(w, [Fasten(r, "panel", (CAM,))], 120.0)
        state = w.threads["panel"]
        assert isinstance(state, JoinState)
        depth = state.measured_depth(w)
        if caught:
            assert res.ok, res.message
            assert state.fastened and abs(depth) < 5e-4
        else:
            assert not res.ok and "does not catch its bolt: 6.0 mm short" in res.message
            assert not state.fastened and depth > 0.005
