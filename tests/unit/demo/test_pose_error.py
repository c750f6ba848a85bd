"""The demo's pose error: a turn about a round part's spin axis is no error."""

from __future__ import annotations

import math

import numpy as np

from ikeabot.demo.run import _pose_error
from ikeabot.transforms import rot4, trans

AXIS = (np.zeros(3), np.array([0.0, 0.0, 1.0]))


def test_spin_about_the_axis_is_no_error_for_a_round_part():
    goal = trans(0.1, 0.2, 0.3) @ rot4((1, 0, 0), math.pi)
    spun = goal @ rot4((0, 0, 1), math.radians(120))
    round_err = _pose_error(spun, goal, AXIS)
    assert round_err["rotation_deg"] < 1e-6 and round_err["position_m"] < 1e-9
    plain = _pose_error(spun, goal, None)
    assert abs(plain["rotation_deg"] - 120.0) < 1e-6


def test_tilt_and_offset_still_count():
    goal = trans(0.1, 0.2, 0.3)
    tilted = goal @ trans(0.0, 0.004, 0.0) @ rot4((1, 0, 0), math.radians(5)) @ rot4((0, 0, 1), 1.0)
    err = _pose_error(tilted, goal, AXIS)
    assert abs(err["rotation_deg"] - 5.0) < 1e-6
    assert abs(err["position_m"] - 0.004) < 1e-9
