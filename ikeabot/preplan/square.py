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
from ikeabot.preplan.rigid import transform

_SIGNED_PERMUTATIONS = tuple(
    np.array([[signs[i] * (perm[i] == j) for j in range(3)] for i in range(3)], dtype=float)
    for perm in permutations(range(3))
    for signs in product((1.0, -1.0), repeat=3)
)
_ROTATIONS = tuple(p for p in _SIGNED_PERMUTATIONS if np.linalg.det(p) > 0)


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
    best, best_angle = _ROTATIONS[0], math.inf
    for candidate in _ROTATIONS:
        cosine = (float(np.trace(candidate.T @ relative)) - 1.0) / 2.0
        angle = math.acos(max(-1.0, min(1.0, cosine)))
        if angle < best_angle:
            best, best_angle = candidate, angle
    return best, best_angle


def square_pose(
    pose: np.ndarray,
    anchor_pose: np.ndarray,
    anchor_axes: np.ndarray,
    axes: np.ndarray,
    pivot: np.ndarray,
    max_angle: float,
) -> np.ndarray:
    """`pose` (of the part placed) turned about `pivot` (a point in the part's frame) to lie
    square to the anchor part's box, when it is within `max_angle` (rad) of it; else `pose`.
    `anchor_axes`, `axes`: 3x3, part frame to its tightest box, of the anchor and the part."""
    rotation = pose[:3, :3]
    anchor_box = anchor_pose[:3, :3] @ anchor_axes.T  # columns: the anchor box's axes
    relative = anchor_box.T @ rotation @ axes.T
    square, angle = nearest_square(relative)
    if np.abs(square - relative).max() < 1e-9 or angle > max_angle:  # square already, or not near
        return pose
    new_rotation = anchor_box @ square @ axes
    centre = rotation @ pivot + pose[:3, 3]
    return transform(new_rotation, centre - new_rotation @ pivot)
