"""The flip's hinges come from the whole assembly's outline: where a part sticks out past the
base part's hinge edge (the stool's lower top, 50 mm past its table top), both hinges move
out to it; an assembly flush with the edge (the Lack) keeps the base part's own edge."""

from __future__ import annotations

import numpy as np
import pytest

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.flip import flip_turns

BAR = BarGeometry(0.20, (0.025, 0.025), 0.05)
SIZE = (0.551, 0.551, 0.05)


def _legs() -> tuple[np.ndarray, np.ndarray]:
    legs = []
    for y in (0.001, 0.5):  # bars standing on the top face, x along the part's z
        T = np.eye(4)
        T[:3, :3] = np.array([[0, 0, 1], [0, 1, 0], [-1, 0, 0]], float).T
        T[:3, 3] = (0.001, y, 0.05)
        legs.append(T)
    return tuple(legs)  # type: ignore[return-value]


def _box(lo, hi) -> np.ndarray:
    return np.array(
        [[x, y, z] for x in (lo[0], hi[0]) for y in (lo[1], hi[1]) for z in (lo[2], hi[2])]
    )


def test_an_assembly_flush_with_the_hinge_edge_keeps_its_hinges() -> None:
    legs = _legs()
    flush = np.vstack([_box((0.001, 0.001, 0.05), (0.051, 0.55, 0.25))])
    inset = np.vstack([_box((0.02, 0.02, 0.05), (0.07, 0.55, 0.25))])  # legs set in
    plain = flip_turns("top", SIZE, 0.2, ("a", "b"), BAR, legs)
    for profile in (flush, inset):
        withp = flip_turns("top", SIZE, 0.2, ("a", "b"), BAR, legs, profile=profile)
        for t, u in zip(plain, withp, strict=True):
            assert np.allclose(t.p0, u.p0) and np.allclose(t.p1, u.p1)


def test_an_overhang_moves_both_hinges_out_to_it() -> None:
    legs = _legs()
    # a lower top 0.651 wide, 50 mm past the table top on every side, 0.25 m up
    lower_top = _box((-0.05, -0.05, 0.25), (0.601, 0.601, 0.30))
    turns = flip_turns("top", SIZE, 0.45, ("a", "b"), BAR, legs, profile=lower_top)
    t1, t2 = turns
    assert t1.p0[0] == pytest.approx(-0.05) and t1.p1[0] == pytest.approx(-0.05)
    assert t1.p0[2] == pytest.approx(0.0)  # still on the platform's plane
    assert t2.p0[0] == pytest.approx(-0.05) and t2.p0[2] == pytest.approx(0.05 + 0.45)
    # the grasps stay where they were (the base part's rims, the near bars)
    plain = flip_turns("top", SIZE, 0.45, ("a", "b"), BAR, legs)
    for t, u in zip(plain, turns, strict=True):
        for g, h in zip(t.grasps, u.grasps, strict=True):
            assert np.allclose(g.T_part_tcp, h.T_part_tcp)
