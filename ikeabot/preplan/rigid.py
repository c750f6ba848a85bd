"""Rigid transforms as 4x4 numpy matrices: the few constructions hole matching needs."""

from __future__ import annotations

import math

import numpy as np


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """The 3x3 rotation by `angle` (radians, right hand) about the unit vector `axis`."""
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def perpendicular(v: np.ndarray) -> np.ndarray:
    """A unit vector perpendicular to the unit vector `v`, chosen deterministically."""
    basis = np.eye(3)[int(np.argmin(np.abs(v)))]
    w = np.cross(v, basis)
    return w / np.linalg.norm(w)


def align(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The smallest 3x3 rotation taking unit vector `a` onto unit vector `b`."""
    cross = np.cross(a, b)
    sine = float(np.linalg.norm(cross))
    cosine = float(np.dot(a, b))
    if sine < 1e-12:
        if cosine > 0:
            return np.eye(3)
        return rotation_about(perpendicular(a), math.pi)
    return rotation_about(cross / sine, math.atan2(sine, cosine))


def transform(rotation: np.ndarray, translation: np.ndarray) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = rotation
    matrix[:3, 3] = translation
    return matrix


def invert(matrix: np.ndarray) -> np.ndarray:
    rotation = matrix[:3, :3]
    return transform(rotation.T, -rotation.T @ matrix[:3, 3])


def points(matrix: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Apply a 4x4 transform to an (n, 3) array of points."""
    return pts @ matrix[:3, :3].T + matrix[:3, 3]


def directions(matrix: np.ndarray, dirs: np.ndarray) -> np.ndarray:
    """Apply the rotation of a 4x4 transform to an (n, 3) array of directions."""
    return dirs @ matrix[:3, :3].T


def signed_angle(u: np.ndarray, v: np.ndarray, axis: np.ndarray) -> float:
    """The angle turning `u` towards `v` about `axis` (all three need not be unit)."""
    return math.atan2(float(np.dot(np.cross(u, v), axis)), float(np.dot(u, v)))


def clean(matrix: np.ndarray, digits: int = 9) -> np.ndarray:
    """Round away float noise (and negative zeros) so equal poses print equally."""
    rounded = np.round(matrix, digits)
    rounded[rounded == 0.0] = 0.0
    return rounded
