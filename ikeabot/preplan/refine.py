"""Refit a found assembly's poses to all of its joins at once (the base part stays put).

The search places one part at a time, each fitted to the holes of the parts placed before:
with real models' holes a millimetre off, a shelf held at one end is a few mm off at the
other, and the side panel fitted to three such shelves inherits their errors. Refitting every
part to all of its joins, a few Gauss-Seidel sweeps of the same rigid Procrustes fit that
hole matching uses, spreads the residuals over the joins instead of piling them up along the
order of placement. A part whose joins leave its spin free (one hole, or holes on one axis)
is only moved, never turned: its turn came from its faces, not from its holes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ikeabot.preplan.matching import LEVER

SWEEPS = 8


@dataclass(frozen=True, eq=False)
class JoinEnds:
    """One join: a hole end of part instance `a` and one of `b`, each in its part's frame
    (position, direction into the part)."""

    a: int
    a_position: np.ndarray
    a_direction: np.ndarray
    b: int
    b_position: np.ndarray
    b_direction: np.ndarray


def _fit(source: np.ndarray, target: np.ndarray) -> np.ndarray | None:
    """The rigid transform (4x4) taking `source` points onto `target`, or None if the points
    leave a rotation free (all on one line)."""
    from trimesh.registration import procrustes  # trimesh is slow to import

    centred = source - source.mean(axis=0)
    if np.linalg.svd(centred, compute_uv=False)[1] < 1e-6:
        return None
    matrix = procrustes(
        source, target, reflection=False, translation=True, scale=False, return_cost=False
    )
    return np.asarray(matrix, dtype=float)


def refine(poses: dict[int, np.ndarray], joins: list[JoinEnds], root: int) -> dict[int, np.ndarray]:
    """Poses (part frame to the common frame) refitted to every join; `root` is not moved."""
    poses = {k: v.copy() for k, v in poses.items()}
    for _ in range(SWEEPS):
        for part in poses:
            if part == root:
                continue
            source, target = [], []
            for join in joins:
                if join.b == part:
                    mine, theirs = (
                        (join.b_position, join.b_direction),
                        (join.a, join.a_position, join.a_direction),
                    )
                elif join.a == part:
                    mine, theirs = (
                        (join.a_position, join.a_direction),
                        (join.b, join.b_position, join.b_direction),
                    )
                else:
                    continue
                other = poses[theirs[0]]
                where = other[:3, :3] @ theirs[1] + other[:3, 3]
                into = other[:3, :3] @ theirs[2]
                # The holes meet face to face: my hole's centre on theirs, my direction
                # against theirs (a point a lever along mine lies a lever back along theirs).
                source += [mine[0], mine[0] + LEVER * mine[1]]
                target += [where, where - LEVER * into]
            if not source:
                continue
            source_a, target_a = np.array(source), np.array(target)
            fitted = _fit(source_a, target_a)
            pose = poses[part]
            if fitted is None:
                moved = source_a @ pose[:3, :3].T + pose[:3, 3]
                pose = pose.copy()
                pose[:3, 3] += (target_a - moved).mean(axis=0)
                poses[part] = pose
            else:
                poses[part] = fitted
    return poses
