"""Small rigid-transform helpers shared by the world and the skills."""

from __future__ import annotations

import math

import numpy as np
import pybullet as p


def pq_to_pose(
    pos: tuple[float, ...] | np.ndarray, quat: tuple[float, ...] | np.ndarray
) -> np.ndarray:
    """4x4 from a position and an (x, y, z, w) quaternion."""
    T = np.eye(4)
    T[:3, :3] = np.reshape(p.getMatrixFromQuaternion(list(quat)), (3, 3))
    T[:3, 3] = pos
    return T


def rot_to_quat(R: np.ndarray) -> list[float]:
    """(x, y, z, w) quaternion of a rotation matrix (Shepperd's method)."""
    m = R
    tr = m[0, 0] + m[1, 1] + m[2, 2]
    if tr > 0:
        s = math.sqrt(tr + 1.0) * 2
        w, x, y, z = (
            0.25 * s,
            (m[2, 1] - m[1, 2]) / s,
            (m[0, 2] - m[2, 0]) / s,
            (m[1, 0] - m[0, 1]) / s,
        )
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2]) * 2
        w, x, y, z = (
            (m[2, 1] - m[1, 2]) / s,
            0.25 * s,
            (m[0, 1] + m[1, 0]) / s,
            (m[0, 2] + m[2, 0]) / s,
        )
    elif m[1, 1] > m[2, 2]:
        s = math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2]) * 2
        w, x, y, z = (
            (m[0, 2] - m[2, 0]) / s,
            (m[0, 1] + m[1, 0]) / s,
            0.25 * s,
            (m[1, 2] + m[2, 1]) / s,
        )
    else:
        s = math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1]) * 2
        w, x, y, z = (
            (m[1, 0] - m[0, 1]) / s,
            (m[0, 2] + m[2, 0]) / s,
            (m[1, 2] + m[2, 1]) / s,
            0.25 * s,
        )
    q = np.array([x, y, z, w])
    return list(q / np.linalg.norm(q))


def pose_to_pq(T: np.ndarray) -> tuple[list[float], list[float]]:
    return [float(v) for v in T[:3, 3]], rot_to_quat(T[:3, :3])


def inv(T: np.ndarray) -> np.ndarray:
    Ti = np.eye(4)
    Ti[:3, :3] = T[:3, :3].T
    Ti[:3, 3] = -T[:3, :3].T @ T[:3, 3]
    return Ti


def trans(x: float, y: float, z: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, 3] = (x, y, z)
    return T


def rot_axis(axis: np.ndarray | tuple[float, float, float], angle: float) -> np.ndarray:
    """3x3 rotation about a unit axis (Rodrigues)."""
    a = np.asarray(axis, float)
    a = a / np.linalg.norm(a)
    K = np.array([[0, -a[2], a[1]], [a[2], 0, -a[0]], [-a[1], a[0], 0]])
    return np.eye(3) + math.sin(angle) * K + (1 - math.cos(angle)) * K @ K


def rot4(
    axis: np.ndarray | tuple[float, float, float], angle: float, about: np.ndarray | None = None
) -> np.ndarray:
    """4x4 rotation about an axis through point ``about`` (origin by default)."""
    T = np.eye(4)
    T[:3, :3] = rot_axis(axis, angle)
    if about is not None:
        c = np.asarray(about, float)
        T[:3, 3] = c - T[:3, :3] @ c
    return T


def rot_z(yaw: float) -> np.ndarray:
    return rot_axis((0.0, 0.0, 1.0), yaw)


def angle_between(R1: np.ndarray, R2: np.ndarray) -> float:
    """Geodesic angle (rad) between two rotations."""
    c = (np.trace(R1.T @ R2) - 1.0) / 2.0
    return float(math.acos(max(-1.0, min(1.0, c))))


def wrap(a: float) -> float:
    return (a + math.pi) % (2 * math.pi) - math.pi


def frame_from_axes(x: np.ndarray, z: np.ndarray) -> np.ndarray:
    """Rotation with given z and x (x is orthogonalised against z)."""
    z = np.asarray(z, float) / np.linalg.norm(z)
    x = np.asarray(x, float) - z * float(np.dot(x, z))
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])
