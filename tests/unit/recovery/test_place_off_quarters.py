"""A threaded bar placed from an approach off its grasp's quarters: the bar is turned about
its own axis to suit (the thread takes it at any turn and seats it at its blueprint pose),
its axis and its screw end where they were."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.recovery.around import OFF_QUARTERS, spun_to
from ikeabot.transforms import inv, rot4, trans

#: A vertical bar (its axis the part's x) with its screw end at the origin.
BAR = rot4((0.0, 1.0, 0.0), -math.pi / 2) @ np.eye(4)


def _grasp(tilt: float = 0.0) -> np.ndarray:
    """The bar in the hand: across the tool's approach (z), 0.1 m up the bar; `tilt` (rad)
    leans the tool's approach off the level in the hand."""
    T_tcp = trans(0.1, 0.0, 0.0) @ rot4((1.0, 0.0, 0.0), -math.pi / 2)  # approach: the bar's y
    T_tcp = T_tcp @ rot4((1.0, 0.0, 0.0), tilt)
    return inv(T_tcp)  # T_tcp_part, the bar frame seen from the tool


def test_the_off_quarter_turns_leave_the_quarters_out() -> None:
    assert OFF_QUARTERS and all(abs(math.remainder(t, math.pi / 2)) > 1e-6 for t in OFF_QUARTERS)


@pytest.mark.parametrize("deg", [15.0, 45.0, -60.0, 150.0])
@pytest.mark.parametrize("tilt", [0.0, 0.2])
def test_the_bar_is_turned_about_its_axis_to_the_approach(deg: float, tilt: float) -> None:
    T_leg = trans(0.3, -0.2, 0.23) @ BAR
    T_tp = _grasp(tilt)
    a = np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg)), 0.0])
    centre = T_leg[:3, 3]
    T, th = spun_to(T_leg, T_tp, a, centre)
    ak = (T @ inv(T_tp))[:3, 2]
    ak_h = ak[:2] / np.linalg.norm(ak[:2])
    assert np.allclose(ak_h, a[:2], atol=1e-9)  # the tool comes in along `a`
    assert np.allclose(T[:3, 0], T_leg[:3, 0])  # the bar's axis is unchanged
    assert np.allclose(T[:3, 3], centre)  # and its screw end
    assert abs(th) <= math.pi
    # turning it to the approach it already has is no turn
    assert abs(spun_to(T, T_tp, a, centre)[1]) < 1e-9
