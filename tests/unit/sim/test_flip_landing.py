"""Where the flip lands the assembly: its points turned through the two hinges `flip_turns`
lays out. The stool's lower top (50 mm past its table top on every side) lands its legs
0.651 m apart along the flip, beyond where a table top's length alone would put them."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.flip import QuarterTurn, flip_turns, hinge_lines, landing
from ikeabot.transforms import trans

BAR = BarGeometry(0.20, (0.025, 0.025), 0.05)
SIZE = (0.551, 0.551, 0.05)
PLATFORM = 0.18


def _box(lo, hi) -> np.ndarray:
    return np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )


def _legs() -> tuple[np.ndarray, np.ndarray]:
    legs = []
    for y in (0.001, 0.5):
        T = np.eye(4)
        T[:3, :3] = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float).T
        T[:3, 3] = (0.001, y, 0.05)
        legs.append(T)
    return tuple(legs)  # type: ignore[return-value]


def test_a_quarter_turn_swings_a_point_about_its_hinge() -> None:
    # hinge along -y through the origin: +z goes to -x (the flip's sense)
    turn = QuarterTurn(np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 0.0]), ())
    p = landing(np.array([[0.0, 0.5, 1.0]]), np.eye(4), (turn,))
    assert p[0] == pytest.approx([-1.0, 0.5, 0.0])
    half = QuarterTurn(turn.p0, turn.p1, (), angle=math.pi / 4)
    q = landing(np.array([[1.0, 0.0, 0.0]]), trans(0.0, 0.0, 2.0), (half, half))
    assert q[0] == pytest.approx([0.0, 0.0, 3.0])  # the hinge rides with the body


def test_the_stool_lands_on_its_lower_legs_a_lower_top_apart() -> None:
    lower_top = _box((-0.05, -0.05, 0.25), (0.601, 0.601, 0.30))
    lower_legs = np.vstack(
        [
            _box((x, y, 0.30), (x + 0.05, y + 0.05, 0.50))
            for x in (-0.05, 0.551)
            for y in (-0.05, 0.551)
        ]
    )
    profile = np.vstack([lower_top, lower_legs])
    turns = flip_turns("top", SIZE, 0.45, ("a", "b"), BAR, _legs(), profile=profile)
    T0 = trans(0.0, -SIZE[1] / 2, PLATFORM)  # the top's low corner on the hinge line x = 0
    pts = landing(np.vstack([_box((0, 0, 0), SIZE), profile]), T0, turns)
    low = pts[pts[:, 2] <= pts[:, 2].min() + 1e-6]
    assert pts[:, 2].min() == pytest.approx(PLATFORM)  # standing on the platform's plane
    assert len(low) == 16  # every lower leg's tip, nothing else
    # hinge 1 on the overhang at -0.05, hinge 2 at the tips 0.5 further out: the legs land
    # from there on across the lower top's 0.651 m
    assert low[:, 0].max() == pytest.approx(-0.55)
    assert low[:, 0].min() == pytest.approx(-0.55 - 0.651)
    assert np.abs(low[:, 1]).max() == pytest.approx(0.3255)
    # upside down: the table top (its corner frame z 0..0.05) is now on top
    top = landing(_box((0, 0, 0), SIZE), T0, turns)
    assert top[:, 2].min() == pytest.approx(PLATFORM + 0.45)


def test_hinge_lines_are_the_flips_own() -> None:
    profile = _box((-0.05, -0.05, 0.25), (0.601, 0.601, 0.30))
    turns = flip_turns("top", SIZE, 0.45, ("a", "b"), BAR, _legs(), profile=profile)
    lines = hinge_lines(SIZE, 0.45, profile)
    for t, (p0, p1) in zip(turns, lines, strict=True):
        assert np.array_equal(t.p0, p0) and np.array_equal(t.p1, p1)
