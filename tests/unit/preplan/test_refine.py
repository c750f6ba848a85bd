"""The final least-squares refit of a found assembly to all its joins (preplan/refine.py)."""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from ikeabot.preplan.matching import Ends
from ikeabot.preplan.refine import refine_poses


def _ends(positions: list[list[float]], directions: list[list[float]]) -> Ends:
    n = len(positions)
    return Ends(
        np.array(positions, dtype=float),
        np.array(directions, dtype=float),
        np.full(n, -1, dtype=np.int64),
        np.arange(n, dtype=np.int64),
        np.zeros(n, dtype=np.int64),
        np.ones(n, dtype=np.int64),
        np.full(n, 0.004),
    )


# Part 0: a panel with two holes on its +x face pointing in (-x); part 1: a shelf whose two
# holes on its -x end point in (+x). Joined, the shelf's frame coincides with the panel's.
PANEL = _ends([[0.0, 0.06, 0.3], [0.0, 0.22, 0.3]], [[-1.0, 0.0, 0.0]] * 2)
SHELF = _ends([[0.0, 0.06, 0.3], [0.0, 0.22, 0.3]], [[1.0, 0.0, 0.0]] * 2)
POINTS = [np.random.default_rng(0).uniform(0, 0.3, size=(50, 3))] * 2
JOINS = [(0, 0, 0, 1, 0, 0), (0, 1, 0, 1, 1, 0)]


def _pose(rotvec: list[float], shift: list[float]) -> np.ndarray:
    pose = np.eye(4)
    pose[:3, :3] = Rotation.from_rotvec(rotvec).as_matrix()
    pose[:3, 3] = shift
    return pose


def test_exact_joins_leave_the_poses_alone() -> None:
    poses = (np.eye(4), np.eye(4))
    assert refine_poses((0, 1), poses, [0, 1], [PANEL, SHELF], POINTS, JOINS) is None


def test_a_part_off_its_holes_is_pulled_onto_them() -> None:
    off = _pose([0.0, 0.01, 0.004], [0.002, -0.001, 0.003])
    poses = refine_poses((0, 1), (np.eye(4), off), [0, 1], [PANEL, SHELF], POINTS, JOINS)
    assert poses is not None
    assert np.array_equal(poses[0], np.eye(4))  # the base part stays put
    shelf = SHELF.moved(poses[1])
    assert np.abs(shelf.positions - PANEL.positions).max() < 1e-4
    assert np.abs(shelf.directions + PANEL.directions).max() < 1e-4


def test_a_spin_the_holes_leave_free_stays_where_it_was() -> None:
    # Held by one hole, the shelf may turn about that hole's axis: the refit keeps its turn.
    turned = _pose([0.3, 0.0, 0.0], [0.0, 0.0, 0.0])
    shifted = turned.copy()
    shifted[:3, 3] += [0.0, 0.002, 0.0]
    panel, shelf = PANEL.take(np.array([0])), SHELF.take(np.array([0]))
    # The turn is about the hole's own axis through the hole: the hole itself stays joined.
    centre = panel.positions[0]
    turned[:3, 3] = centre - turned[:3, :3] @ centre
    shifted[:3, 3] = turned[:3, 3] + [0.0, 0.002, 0.0]
    poses = refine_poses((0, 1), (np.eye(4), shifted), [0, 1], [panel, shelf], POINTS, JOINS[:1])
    assert poses is not None
    angle = Rotation.from_matrix(poses[1][:3, :3]).as_rotvec()
    assert abs(angle[0] - 0.3) < 0.01  # a few mrad: the pull back trades turn for shift
    assert np.abs(shelf.moved(poses[1]).positions - panel.positions).max() < 1e-4
