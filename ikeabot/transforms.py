"""Rigid transforms for the robot back end: 4x4 poses, rotations, quaternions.

The one place the back end turns axes, angles and quaternions into matrices (scipy's
`Rotation`), inverts a pose or measures the angle between two rotations. Quaternions are
(x, y, z, w), as pybullet and scipy both write them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from scipy.spatial.transform import Rotation

Vector = Sequence[float] | np.ndarray

_EYE4 = np.eye(4)


def pose(rotation: np.ndarray | None = None, translation: Vector = (0.0, 0.0, 0.0)) -> np.ndarray:
    """4x4 pose from a 3x3 rotation (identity by default) and a translation."""
    T = _EYE4.copy()  # (np.eye builds it anew: a third of this function's time)
    if rotation is not None:
        T[:3, :3] = rotation
    T[:3, 3] = translation
    return T


def trans(x: float, y: float, z: float) -> np.ndarray:
    """A pure translation."""
    return pose(None, (x, y, z))


def inv(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid 4x4 pose."""
    R = T[:3, :3]
    return pose(R.T, -R.T @ T[:3, 3])


def rot_axis(axis: Vector, angle: float) -> np.ndarray:
    """3x3 rotation by `angle` (rad) about `axis` (any length but zero)."""
    x, y, z = (float(v) for v in axis)
    n = math.sqrt(x * x + y * y + z * z)
    if n == 0.0:
        raise ValueError("rotation about a zero axis")
    x, y, z = x / n, y / n, z / n
    c, s = math.cos(angle), math.sin(angle)
    t = 1.0 - c
    return np.array(
        [
            [t * x * x + c, t * x * y - s * z, t * x * z + s * y],
            [t * x * y + s * z, t * y * y + c, t * y * z - s * x],
            [t * x * z - s * y, t * y * z + s * x, t * z * z + c],
        ]
    )


def rot4(axis: Vector, angle: float, about: Vector | None = None) -> np.ndarray:
    """4x4 rotation about an axis through the point `about` (the origin by default)."""
    R = rot_axis(axis, angle)
    c = np.zeros(3) if about is None else np.asarray(about, float)
    return pose(R, c - R @ c)


def rot_z(yaw: float) -> np.ndarray:
    return rot_axis((0.0, 0.0, 1.0), yaw)


def quat_to_rot(quat: Vector) -> np.ndarray:
    """3x3 rotation of an (x, y, z, w) quaternion (normalised first, as scipy does; plain
    arithmetic: this runs for every pose read back from pybullet)."""
    x, y, z, w = (float(v) for v in quat)
    n = math.sqrt(x * x + y * y + z * z + w * w)
    x, y, z, w = x / n, y / n, z / n, w / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def rot_to_quat(R: np.ndarray) -> list[float]:
    """(x, y, z, w) unit quaternion of a rotation matrix: scipy's method (Markley's) in
    plain arithmetic for orthonormal R; scipy (which orthonormalises first) otherwise."""
    m = np.asarray(R, float)
    rows = m.tolist()
    for a in range(3):
        ra = rows[a]
        for b in range(a, 3):
            rb = rows[b]
            g = ra[0] * rb[0] + ra[1] * rb[1] + ra[2] * rb[2]
            if abs(g - (a == b)) > 1e-12:
                return [float(v) for v in Rotation.from_matrix(m).as_quat()]
    (m00, m01, m02), (m10, m11, m12), (m20, m21, m22) = rows
    tr = m00 + m11 + m22
    decision = (m00, m11, m22, tr)
    choice = decision.index(max(decision))
    if choice == 3:
        q = [m21 - m12, m02 - m20, m10 - m01, 1 + tr]
    else:
        i = choice
        j, k = (i + 1) % 3, (i + 2) % 3
        q = [0.0, 0.0, 0.0, 0.0]
        q[i] = 1 - tr + 2 * rows[i][i]
        q[j] = rows[j][i] + rows[i][j]
        q[k] = rows[k][i] + rows[i][k]
        q[3] = rows[k][j] - rows[j][k]
    n = math.sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3])
    return [v / n for v in q]


def pq_to_pose(pos: Vector, quat: Vector) -> np.ndarray:
    """4x4 from a position and an (x, y, z, w) quaternion."""
    return pose(quat_to_rot(quat), pos)


def pose_to_pq(T: np.ndarray) -> tuple[list[float], list[float]]:
    """Position and (x, y, z, w) quaternion of a 4x4 pose."""
    return [float(v) for v in T[:3, 3]], rot_to_quat(T[:3, :3])


def angle_between(R1: np.ndarray, R2: np.ndarray) -> float:
    """Geodesic angle (rad) between two rotations."""
    c = (np.trace(R1.T @ R2) - 1.0) / 2.0
    return float(math.acos(max(-1.0, min(1.0, c))))


def wrap(a: float) -> float:
    """An angle in [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def yaw_of(T: np.ndarray) -> float:
    """Heading of a pose's x axis in the world's xy plane."""
    return math.atan2(T[1, 0], T[0, 0])


def frame_from_axes(x: Vector, z: Vector) -> np.ndarray:
    """Rotation with given z and x (x is orthogonalised against z)."""
    z = np.asarray(z, float) / np.linalg.norm(z)
    x = np.asarray(x, float) - z * float(np.dot(x, z))
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])
