"""A drive never starts with the hand at a part it does not hold: the arm is drawn back and
folded in first (`ikeabot/sim/skills/retract.py`, checked by the coarse drive)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import ikeabot.sim.skills.navigate as nav
from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.robot import TUCK, add_robot
from ikeabot.sim.skills.base import JointMove, arm_mask, ik_config, run_skills
from ikeabot.sim.skills.navigate import Navigate
from ikeabot.sim.skills.retract import hand_near, retreat
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import trans

#: A 2 x 2 x 40 cm bar standing at x = 0.50 m, between the open fingers of a level hand.
BAR_AT = (0.50, 0.0)
BAR_HALF = (0.01, 0.01, 0.20)


def _until_done(w: World, phase) -> None:
    """Step the world until `phase` (entered here) is done."""
    phase.enter(w)
    t = 0.0
    while not phase.update(w, t):
        w.step()
        t += w.dt


def _level_hand_at(w: World, point: tuple[float, float, float], opening: float | None = None):
    """The floor and a robot at the origin whose level hand (pointing along +x, fingers
    `opening` apart when given) has been brought to `point`."""
    w.add_floor()
    r = add_robot(w, "r", (0.0, 0.0, 0.0))
    if opening is not None:
        r.open_to(opening)
    level = IkTarget(np.array(point), np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))
    _until_done(w, JointMove(r, ik_config(r, level), arm_mask(), speed=0.9))
    return r


def _hand_over_bar(w: World):
    """A robot at the origin whose open level hand is round a standing bar (no grasp)."""
    r = _level_hand_at(w, (*BAR_AT, 0.35), opening=0.05)
    pose = trans(BAR_AT[0] - BAR_HALF[0], BAR_AT[1] - BAR_HALF[1], 0.0)
    w.add_parts({"bar": PartSpec("bar", "box", pose, BAR_HALF, 0.2)})
    w.step(30)
    return r


def _bar_xy(w: World) -> np.ndarray:
    return w.part_pose("bar")[:2, 3].copy()


def _drive_away(w: World, r) -> list:
    # A quarter turn away: the hand would sweep sideways through the bar.
    return run_skills(w, [Navigate(r, (0.0, 1.2, math.pi / 2))], max_time=60.0)


@pytest.mark.slow
def test_a_drive_with_the_hand_at_a_part_draws_the_arm_back_first() -> None:
    with World() as w:
        r = _hand_over_bar(w)
        assert hand_near(w, r) == "bar"
        before = _bar_xy(w)
        [res] = _drive_away(w, r)
        assert res.ok, res.message
        assert np.linalg.norm(_bar_xy(w) - before) < 0.005
        assert w.part_pose("bar")[2, 2] > 0.999  # still standing
        assert np.allclose(r.q()[3:8], TUCK, atol=0.05)
        assert np.linalg.norm(r.q()[:2] - [0.0, 1.2]) < 0.01


@pytest.mark.slow
def test_without_the_guard_the_same_drive_drags_the_part(monkeypatch) -> None:
    """The scene above is one the guard matters in: without it the bar is pushed over."""
    monkeypatch.setattr(nav, "hand_near", lambda world, robot: None)
    with World() as w:
        r = _hand_over_bar(w)
        before = _bar_xy(w)
        _drive_away(w, r)
        moved = np.linalg.norm(_bar_xy(w) - before)
        assert moved > 0.02 or w.part_pose("bar")[2, 2] < 0.9


def test_a_clear_hand_is_not_near_anything() -> None:
    with World() as w:
        w.add_floor()
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        pose = trans(1.5, 0.0, 0.0)
        w.add_parts({"bar": PartSpec("bar", "box", pose, BAR_HALF, 0.2)})
        w.step(2)
        assert hand_near(w, r) is None


def test_a_level_hand_at_the_reach_limit_backs_off_with_the_base() -> None:
    """A level hand 0.42 m ahead, 0.40 m up (a carried_top leg's place): 8 cm straight back
    is out of the arm's reach alone (15 mm off), so the base backs with it."""
    with World() as w:
        r = _level_hand_at(w, (0.42, 0.0, 0.40))
        p0 = r.tcp_pose()[:3, 3].copy()
        back = retreat(r)
        assert back.whole_body
        _until_done(w, back)
        assert r.tcp_pose()[:3, 3] == pytest.approx(p0 - np.array([0.08, 0.0, 0.0]), abs=0.003)
        assert r.q()[0] < -0.005  # the base backed
