"""Which turns of a part about an axis leave it looking the same.

The turns come from the section's symmetry: a square bar turned a quarter turn about its
axis is the same bar, a rectangular one only after a half turn, a hexagonal one after every
sixth of a turn; a round or octagonal one is placed at the quarters, as a square one. A bar pushed home on
a dowel may be placed at any of its turns (`BarGeometry.turns`; a screwed one at any quarter:
its thread turns it to its pose), and the pose check counts none of them as an error.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree
from scipy.spatial.transform import Rotation

from ikeabot.kit.model import PartType, Shape

RING_POINTS = 24  # points round each end circle of a cylinder
TOLERANCE = 5e-4  # metres: a shape this close after the turn is the same shape
DIRECTION_COSINE = math.cos(math.radians(0.5))
#: The most turns told apart: a round bar (any turn the same) is placed at one of these.
MAX_ORDER = 24


def _cloud(shape: Shape) -> np.ndarray:
    """Points (part frame) that pin the shape down: a box's corners, a cylinder's two end
    circles, a sphere's centre and poles, a mesh's vertices."""
    T = np.asarray(shape.transform, float)
    if shape.kind == "cylinder":
        phi = np.linspace(0.0, 2.0 * math.pi, RING_POINTS, endpoint=False)
        ring = np.stack([shape.radius * np.cos(phi), shape.radius * np.sin(phi)], axis=1)
        local = np.concatenate(
            [np.column_stack([ring, np.full(RING_POINTS, z)]) for z in (-0.5, 0.5)]
        )
        local[:, 2] *= shape.height
    elif shape.kind == "sphere":
        local = np.vstack([np.zeros(3), np.eye(3) * shape.radius, -np.eye(3) * shape.radius])
    else:
        local = shape.local_points()
    return np.asarray(local, float) @ T[:3, :3].T + T[:3, 3]


def symmetric_turns(
    part_type: PartType,
    point: np.ndarray,
    direction: np.ndarray,
    tol: float = TOLERANCE,
) -> tuple[float, ...]:
    """The turns (rad, 0 first, in [0, 2 pi)) about the axis through `point` along
    `direction` (part frame) that take the part's shapes and holes onto themselves: every
    multiple of 2 pi / n, n the section's order of symmetry (a rectangle 2, a hexagon 6, a
    pentagon 5), found as the largest n up to `MAX_ORDER` all of whose turns leave it the same. A
    section the quarter turns leave the same (a square, an octagon, a round bar) is placed at
    the quarters only, as before: the place and press-fit grasps are square to the bar frame
    (a round leg placed 22.5 deg round was missed by the press-fit's grasp)."""
    p = np.asarray(point, float)
    a = np.asarray(direction, float)
    a = a / np.linalg.norm(a)
    cloud = np.concatenate([_cloud(s) for s in part_type.shapes]) if part_type.shapes else None
    tree = None if cloud is None else cKDTree(cloud)
    hole_at = np.array([h.position for h in part_type.holes], float).reshape(-1, 3)
    hole_dir = np.array([h.direction for h in part_type.holes], float).reshape(-1, 3)
    hole_dir /= np.maximum(np.linalg.norm(hole_dir, axis=1, keepdims=True), 1e-12)

    def same_after(angle: float) -> bool:
        R = Rotation.from_rotvec(a * angle).as_matrix()
        if tree is not None:
            moved = (cloud - p) @ R.T + p
            if float(tree.query(moved)[0].max()) > tol:
                return False
        if len(hole_at):
            at = (hole_at - p) @ R.T + p
            along = hole_dir @ R.T
            near = np.linalg.norm(at[:, None, :] - hole_at[None, :, :], axis=2) <= tol
            same = (along @ hole_dir.T) >= DIRECTION_COSINE
            if not (near & same).any(axis=1).all():
                return False
        return True

    def order(n: int) -> bool:  # every multiple: a near-round polygon fits one turn closely
        return all(same_after(k * 2.0 * math.pi / n) for k in range(1, n))

    n = next(n for n in range(MAX_ORDER, 0, -1) if n == 1 or order(n))
    if n % 4 == 0:  # the quarter turns are among them: the skills' grasps are square to them
        n = 4
    return tuple(k * 2.0 * math.pi / n for k in range(n))
