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


#: The same standing panel with its cam higher up (0.05 m above its edge) on a platform as
#: high as the cell's (0.18 m): the ring 0.26 m up, as the cube shelf's are built on its back.
HIGH = 0.18
HIGH_CAM = Fastener("cam", "panel", "panel", (0.018, 0.15, 0.05), (-1.0, 0.0, 0.0))


def _high_cam_with_tool(w: World):
    """The plank on the platform, the panel resting on its cam holes (ring 0.26 m up, driven
    level), and a robot that has taken the tool."""
    root_on_platform(w, "plank", PLANK, 0.3, HIGH)
    resting_on_holes(w, "panel", "plank", (PANEL, 0.1), PANEL_AT, CAM_PAIR, 0.003)
    r = add_robot(w, "r0", (1.0, 0.15, math.pi))
    (res,) = run_skills(w, [TakeTool(r)], 60.0)
    assert res.ok, res.message
    return r


def test_a_ring_too_high_for_the_tool_from_above_gets_a_rolled_level_stance() -> None:
    """0.26 m up and driven level, the ring is above what the tool from above holds: the
    fasten skill takes the level hand with its wrist rolled a quarter turn (TCP x along the
    cam's axis), its base on the approach across the axis, clear of the platform and the
    parts; and the arm from there holds the ring (IK), the wrist rolled."""
    from ikeabot.sim.skills.fasten_pose import SIDE_PRE, choose_pose, ring_target
    from ikeabot.sim.skills.recover import base_clear
    from ikeabot.sim.skills.stance import first_config

    with World() as w:
        r = _high_cam_with_tool(w)
        p, u = HIGH_CAM.world_head(w)
        assert float(p[2]) == pytest.approx(0.263, abs=0.002)
        pose = choose_pose(w, r, HIGH_CAM, 0.48)
        assert pose.how == "side" and pose.approach is not None and pose.arm_pre is not None
        a = np.asarray(pose.approach)
        assert abs(float(a @ u)) < 1e-6 and abs(float(a[2])) < 1e-9  # level, across the axis
        assert base_clear(w, r, pose.base)
        targets = [ring_target(w, r, HIGH_CAM, b, pose) for b in (SIDE_PRE, 0.0)]
        q = first_config(r, targets, pose.base)
        assert q is not None
        assert abs(float(r.fk(q)[:3, 0] @ u)) > 0.99  # the wrist rolled: TCP x on the axis


def test_robots_at_rest_on_every_clear_stance_leave_a_stance_beside_one_of_them() -> None:
    """Robots at rest, holding nothing, standing on each rolled level stance in turn: once
    none is clear of them, the stance is one a robot at rest stands on (the executor sends it
    off the driving robot's way), still clear of the fixtures and the parts and held by the
    arm with its wrist rolled."""
    from ikeabot.sim.skills.fasten_pose import SIDE_PRE, choose_pose, ring_target
    from ikeabot.sim.skills.recover import base_clear
    from ikeabot.sim.skills.stance import first_config

    with World() as w:
        r = _high_cam_with_tool(w)
        others = []
        for k in range(6):
            pose = choose_pose(w, r, HIGH_CAM, 0.48)
            assert pose.how == "side"
            if not base_clear(w, r, pose.base):
                break
            others.append(add_robot(w, f"idle{k}", pose.base))
        else:
            pytest.fail("every stance tried was clear of the robots placed on the last ones")
        assert others and all(o.holding is None for o in others)
        assert base_clear(w, r, pose.base, skip=()) is False
        from ikeabot.sim.skills.fasten_pose import stance_clear

        assert stance_clear(w, r, pose.base, tuple(others))  # the fixtures and the parts: clear
        targets = [ring_target(w, r, HIGH_CAM, b, pose) for b in (SIDE_PRE, 0.0)]
        q = first_config(r, targets, pose.base)
        assert q is not None
        _, u = HIGH_CAM.world_head(w)
        assert abs(float(r.fk(q)[:3, 0] @ u)) > 0.99


def test_a_ring_above_every_pose_is_refused_naming_its_height() -> None:
    """A cam 0.6 m up, driven level: neither from above nor rolled level does an arm pose
    hold its ring: the skill fails before anything moves, naming the height and what
    refused the rolled stances."""
    from ikeabot.sim.skills.base import SkillFailure
    from ikeabot.sim.skills.fasten_pose import choose_pose

    with World() as w:
        root_on_platform(w, "plank", PLANK, 0.3, 0.52)
        resting_on_holes(w, "panel", "plank", (PANEL, 0.1), PANEL_AT, CAM_PAIR, 0.003)
        r = add_robot(w, "r0", (1.0, 0.15, math.pi))
        with pytest.raises(
            SkillFailure, match=r"0\.60\d m up, driven level\): neither from above"
        ) as e:
            choose_pose(w, r, HIGH_CAM, 0.48)
        # and which check refused how many of the rolled stances tried
        assert "(of 40 rolled stances, " in str(e.value)
        assert ": the arm does not reach the ring" in str(e.value)


@pytest.mark.slow
def test_a_cam_too_high_for_the_tool_from_above_is_drawn_home_with_the_wrist_rolled() -> None:
    """The cam 0.26 m up on the 0.18 m platform (as the cube shelf's): the tool comes in
    with the wrist rolled a quarter turn, pointed down (`SIDE_TILT`), and the cam draws a
    3 mm gap home; the panel is fixed."""
    with World() as w:
        r = _high_cam_with_tool(w)
        (res,) = run_skills(w, [Fasten(r, "panel", (HIGH_CAM,))], 120.0)
        assert res.ok, res.message
        assert any(p.name.startswith("ring_down") for p in res.phases)  # the rolled pose
        state = w.threads["panel"]
        assert isinstance(state, JoinState) and state.fastened
        assert abs(state.measured_depth(w)) < 5e-4
