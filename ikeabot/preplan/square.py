"""Squaring a fitted part to the part it joins: furniture is built square, hole axes are not.

The holes of real models are drilled a few degrees off (placed on the visual mesh), so a part
fitted to them, above all one held by a single hole, comes out tilted: a leg 3 degrees off is
38 mm off at its foot. When the part's tightest box is within `square_angle_deg` of lying
square to the box of the part it joins (its axes a signed permutation of the other's), the
fit is turned that little way, about the centre of the joined holes, provided every join
still pairs within the tolerances; the joins' residuals are those of the squared pose.
"""

from __future__ import annotations

import math
from itertools import permutations, product

import numpy as np

from ikeabot.kit.model import PartType
from ikeabot.preplan.rigid import align, transform

_SIGNED_PERMUTATIONS = tuple(
    np.array([[signs[i] * (perm[i] == j) for j in range(3)] for i in range(3)], dtype=float)
    for perm in permutations(range(3))
    for signs in product((1.0, -1.0), repeat=3)
)
_ROTATIONS = tuple(p for p in _SIGNED_PERMUTATIONS if np.linalg.det(p) > 0)
_STACK = np.stack(_ROTATIONS)


def square_axes(part: PartType, natural: np.ndarray) -> np.ndarray:
    """The axes a part is built square to (3x3, part frame to them): those of its largest
    box, exact whatever the other primitives (the tightest box around a shelf drawn as two
    boxes of slightly different sizes leans a degree to hug the step); `natural` (its
    tightest box's) for a part with no box."""
    boxes = [shape for shape in part.shapes if shape.kind == "box"]
    if not boxes:
        return natural
    largest = max(boxes, key=lambda shape: float(np.prod(shape.half_extents)))
    return np.asarray(largest.transform, dtype=float)[:3, :3].T


def nearest_square(relative: np.ndarray) -> tuple[np.ndarray, float]:
    """The proper signed permutation nearest the rotation `relative`, and the angle (rad)
    between them."""
    traces = np.einsum("kij,ij->k", _STACK, relative)  # trace(P^T R) for every P
    best = int(np.argmax(traces))
    cosine = (float(traces[best]) - 1.0) / 2.0
    return _ROTATIONS[best], math.acos(max(-1.0, min(1.0, cosine)))


def square_pose(
    pose: np.ndarray,
    anchor_pose: np.ndarray,
    anchor_axes: np.ndarray,
    axes: np.ndarray,
    pivot: np.ndarray,
    max_angle: float,
    hole_axes: tuple[np.ndarray, np.ndarray] | None = None,
) -> np.ndarray:
    """`pose` (of the part placed) turned about `pivot` (a point in the part's frame) to lie
    square to the anchor part's box, when it is within `max_angle` (rad) of it; else `pose`.
    `anchor_axes`, `axes`: 3x3, part frame to its tightest box, of the anchor and the part.

    With `hole_axes` (the anchor's joined hole's direction in the assembly frame, the part's
    in its own), the part is first tilted so that its box axis nearest its hole's lines up
    with the anchor's box axis nearest the anchor's hole, when within `max_angle`: a round
    leg in a round seat, whose other axes mean nothing, still stands square to it."""
    rotation = pose[:3, :3]
    anchor_box = anchor_pose[:3, :3] @ anchor_axes.T  # columns: the anchor box's axes
    if hole_axes is not None:
        anchor_dir, local_dir = hole_axes
        target = anchor_box[:, int(np.argmax(np.abs(anchor_box.T @ anchor_dir)))]
        mine = rotation @ axes[int(np.argmax(np.abs(axes @ local_dir)))]
        if float(mine @ target) < 0:
            target = -target
        tilt = math.acos(max(-1.0, min(1.0, float(mine @ target))))
        if 1e-9 < tilt <= max_angle:
            rotation = align(mine, target) @ rotation
    relative = anchor_box.T @ rotation @ axes.T
    square, angle = nearest_square(relative)
    if np.abs(square - relative).max() >= 1e-9 and angle <= max_angle:
        rotation = anchor_box @ square @ axes
    if rotation is pose[:3, :3]:
        return pose
    centre = pose[:3, :3] @ pivot + pose[:3, 3]
    return transform(rotation, centre - rotation @ pivot)


def natural_axes(points: np.ndarray) -> np.ndarray:
    """The rotation (3x3) taking a part's frame to the axes of its tightest box (trimesh's
    oriented bounds): the axes the furniture is built square to, whatever frame it was drawn in."""
    from trimesh.bounds import oriented_bounds  # trimesh is slow to import

    try:
        to_origin, _extents = oriented_bounds(points)
    except Exception:  # noqa: BLE001 - too few or degenerate points: keep the part's frame
        return np.eye(3)
    return np.asarray(to_origin, dtype=float)[:3, :3]
