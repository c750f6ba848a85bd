"""A final least-squares refit of a found assembly to all its joins (docs/preplanner.md).

The search places one part at a time, each fitted to the parts placed before it, so the
hole errors of real models add up along the build: the last shelf of a bookshelf carries
the residuals of every part before it. Once the assembly is chosen, every part but the base
is moved together, a little, to the pose that best fits every joined hole pair (both ends of
each hole axis, the axis weighted far more than in the search's own fit: `AXIS_LEVER`). A weak pull back to the found pose keeps the
directions the holes leave free (a part held by one hole turned about its axis) where the
search's face contact put them. The joins stay the same; only the poses and residuals change.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares
from scipy.spatial.transform import Rotation

from ikeabot.preplan.matching import Ends

PRIOR_WEIGHT = 0.2  # pull back to the found pose (m, and rad x half the part size), against a
# hole residual of weight 1: strong enough that a spin the holes leave all but free (a leg
# held at both ends of its axis by holes a millimetre off that axis) is not turned to fit them
# metres: how far along each joined hole axis the fit matches points. Hole axes of CAD models
# are drilled square to a face and come out far more accurate than hole positions (placed
# on the visual mesh, a millimetre or more off), so an axis 1 mrad off weighs like 1 mm.
AXIS_LEVER = 1.0
# ... unless the kit's hole axes are drilled a few degrees off (`axes_off_square`), and fitting them would tilt the squared parts (a leg 3
# degrees off is 38 mm off at its foot); its axes then weigh only as in the search's own fit,
# and the parts are only shifted, not turned (the search squared them to their neighbours: a
# leg's holes, all within 9 cm of its top, each 1 mm off, would tilt it 10 mm at the foot).
NOISY_AXIS_LEVER = 0.01


def axes_off_square(
    directions: list[np.ndarray], box_axes: list[np.ndarray], square: float
) -> bool:
    """Whether some hole axis is a little off its part's box axes: more than 1 degree, at most
    `square` (rad; farther off, it is angled by design, like a splayed leg's). `directions`
    per part type (n x 3), `box_axes` its tightest box's (3x3, part frame to box)."""
    low = np.cos(np.radians(1.0))
    for dirs, axes in zip(directions, box_axes, strict=True):
        if len(dirs) == 0:
            continue
        cosine = np.abs(dirs @ axes.T).max(axis=1)
        if np.any((cosine < low) & (cosine >= np.cos(square))):
            return True
    return False


MIN_RESIDUAL = 1e-6  # metres: joins all closer than this leave the poses as found


def _end(ends: Ends, hole: int, kind: int) -> int:
    return int(np.flatnonzero((ends.holes == hole) & (ends.kinds == kind))[0])


def refine_poses(
    instances: tuple[int, ...],
    poses: tuple[np.ndarray, ...],
    type_of: list[int],
    local: list[Ends],
    points: list[np.ndarray],
    joins: list[tuple[int, int, int, int, int, int]],
    trust_axes: bool = True,
) -> tuple[np.ndarray, ...] | None:
    """Poses (in `instances` order, the first fixed) refitted to every join, or None when
    the joins already fit (within `MIN_RESIDUAL`) or the fit does not lower the residual.

    `joins` are (owner a, hole a, end kind a, owner b, hole b, end kind b); `local` and
    `points` are per part type, in the part's own frame. Without `trust_axes` the axes weigh
    little and the parts are only shifted (`NOISY_AXIS_LEVER`).
    """
    slot = {instance: k for k, instance in enumerate(instances)}
    lever = AXIS_LEVER if trust_axes else NOISY_AXIS_LEVER
    rows = []  # per join: (slot a, local point a, local lever a, slot b, point b, lever b)
    for a_owner, a_hole, a_kind, b_owner, b_hole, b_kind in joins:
        ends_a, ends_b = local[type_of[a_owner]], local[type_of[b_owner]]
        i, j = _end(ends_a, a_hole, a_kind), _end(ends_b, b_hole, b_kind)
        pa, da = ends_a.positions[i], ends_a.directions[i]
        pb, db = ends_b.positions[j], ends_b.directions[j]
        rows.append((slot[a_owner], pa, pa - lever * da, slot[b_owner], pb, pb + lever * db))
    if not rows or len(instances) < 2:
        return None
    moving = len(instances) - 1
    centres = [
        poses[k][:3, :3] @ points[type_of[inst]].mean(axis=0) + poses[k][:3, 3]
        for k, inst in enumerate(instances)
    ]
    sizes = [float(np.ptp(points[type_of[inst]], axis=0).max()) for inst in instances]
    local_a = np.array([np.concatenate([r[1], r[2]]) for r in rows]).reshape(-1, 2, 3)
    local_b = np.array([np.concatenate([r[4], r[5]]) for r in rows]).reshape(-1, 2, 3)
    slot_a = np.array([r[0] for r in rows])
    slot_b = np.array([r[3] for r in rows])
    base = np.array([p for p in poses])
    centre = np.array(centres)
    size = np.array(sizes)

    free = np.array([1.0] * 6 if lever == AXIS_LEVER else [0.0] * 3 + [1.0] * 3)

    def moved(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        deltas = x.reshape(moving, 6) * free
        turn = np.concatenate([np.eye(3)[None], Rotation.from_rotvec(deltas[:, :3]).as_matrix()])
        shift = np.concatenate([np.zeros((1, 3)), deltas[:, 3:]])
        rotation = turn @ base[:, :3, :3]
        translation = np.einsum("kij,kj->ki", turn, base[:, :3, 3] - centre) + centre + shift
        return rotation, translation

    def world(rotation: np.ndarray, translation: np.ndarray, s: np.ndarray, pts: np.ndarray):
        return np.einsum("nij,npj->npi", rotation[s], pts) + translation[s][:, None, :]

    def residuals(x: np.ndarray) -> np.ndarray:
        rotation, translation = moved(x)
        gap = world(rotation, translation, slot_a, local_a) - world(
            rotation, translation, slot_b, local_b
        )
        deltas = x.reshape(moving, 6)
        prior = PRIOR_WEIGHT * np.hstack([deltas[:, :3] * size[1:, None] / 2, deltas[:, 3:]])
        return np.concatenate([gap.ravel(), prior.ravel()])

    start = np.zeros(6 * moving)
    before = residuals(start)[: 6 * len(rows)]
    if np.abs(before).max() < MIN_RESIDUAL:
        return None
    fit = least_squares(residuals, start, method="lm", xtol=1e-12, ftol=1e-12)
    after = residuals(fit.x)[: 6 * len(rows)]
    if not fit.success or float(after @ after) >= float(before @ before):
        return None
    rotation, translation = moved(fit.x)
    out = []
    for r, t in zip(rotation, translation, strict=True):
        pose = np.eye(4)
        pose[:3, :3] = r
        pose[:3, 3] = t
        out.append(pose)
    return tuple(out)
