"""A coarse drive watches its next stretch of path: a robot that has moved into it since the
path was planned makes the drive brake and go round it, instead of pushing it (the stool's
assembler_2 shoved the deliverer and the assembler that had come back into its path)."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.navigate import BaseMove, _Coarse
from ikeabot.sim.world import World

GOAL = (3.0, 0.0, 0.0)


def _drive_past(w: World, cross: bool) -> tuple[_Coarse, float, float, bool]:
    """Robot a drives from the origin to GOAL while b, standing off to the side at the
    start, drives into the middle of a's path (when `cross`) or stays put. Returns the
    drive, how far a strayed from the straight line, how far from GOAL it ended, and whether
    the two bases ever touched."""
    w.add_floor()
    a = add_robot(w, "a", (0.0, 0.0, 0.0))
    b = add_robot(w, "b", (1.6, 0.9, math.pi / 2))
    w.step(2)
    drive = _Coarse(a, GOAL, 0.4)
    drive.enter(w)
    assert drive.legs  # planned while b was away: straight on
    enter = BaseMove(b, (1.6, 0.0, math.pi / 2), speed=0.5)
    enter.enter(w)
    t, strayed, touched, done = 0.0, 0.0, False, False
    while t < 60.0 and not done:
        done = drive.update(w, t)
        if cross:
            enter.update(w, t)
        w.step()
        t += w.dt
        strayed = max(strayed, abs(float(a.q()[1])))
        touched |= bool(p.getContactPoints(a.body, b.body, physicsClientId=w.client))
    assert done, "the drive did not finish"
    return drive, strayed, float(np.linalg.norm(a.q()[:2] - GOAL[:2])), touched


def test_a_robot_that_comes_into_the_path_is_driven_round() -> None:
    with World() as w:
        drive, strayed, miss, touched = _drive_past(w, cross=True)
        assert not touched
        assert drive._turned_for == ["b"]
        assert strayed > 0.3  # round b, which stands on the straight line
        assert miss < 0.02


def test_a_clear_path_is_driven_straight() -> None:
    with World() as w:
        drive, strayed, miss, touched = _drive_past(w, cross=False)
        assert not touched and drive._turned_for == []
        assert strayed < 0.01 and miss < 0.02


def test_without_the_look_ahead_the_same_drive_pushes_the_robot(monkeypatch) -> None:
    """The scene above is one the look-ahead matters in."""
    monkeypatch.setattr(_Coarse, "_came_in", lambda self, world, leg: [])
    with World() as w:
        _, strayed, _, touched = _drive_past(w, cross=True)
        assert touched and strayed < 0.3
