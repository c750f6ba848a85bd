"""Face contact between placed parts: how much of their faces lie flush against each other.

Every solid of a part stands in as its bounding box in its own frame (exact for boxes), so a
part is a set of rectangular faces. Two faces are in contact when they face each other
(antiparallel within 5 degrees) and lie within `contact_gap` of each other (either way: the
primitives of real models overlap or miss by a few millimetres); their contact is the area
where one, projected on the other's plane, overlaps it (exact: the rectangles are clipped),
whatever the gap within `contact_gap` (a face shrunk 12 mm off the holes is as much in contact
as one grown 3 mm past them: which way the primitives err is noise). Contact breaks ties between matings (a part held by one hole is turned so its faces lie flush), and
the face normals propose the spins that line a part's faces up with its neighbour's.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ikeabot.kit.model import PartType

FACING_COSINE = math.cos(math.radians(5.0))


@dataclass(frozen=True, eq=False)
class Faces:
    """Rectangular faces of a part as parallel arrays, in the part's frame."""

    centers: np.ndarray  # (n, 3)
    normals: np.ndarray  # (n, 3), outward
    u: np.ndarray  # (n, 3) half-size vectors spanning the face
    v: np.ndarray
    areas: np.ndarray  # (n,)

    def moved(self, pose: np.ndarray) -> Faces:
        r = pose[:3, :3]
        return Faces(
            self.centers @ r.T + pose[:3, 3],
            self.normals @ r.T,
            self.u @ r.T,
            self.v @ r.T,
            self.areas,
        )


def part_faces(part: PartType) -> Faces:
    """The six faces of each solid's bounding box (in the solid's own frame)."""
    centers, normals, us, vs = [], [], [], []
    for shape in part.shapes:
        points = shape.local_points()
        low, high = points.min(axis=0), points.max(axis=0)
        mid, half = (low + high) / 2, np.maximum((high - low) / 2, 1e-9)
        matrix = np.asarray(shape.transform)
        rotation = matrix[:3, :3]
        for axis in range(3):
            others = [k for k in range(3) if k != axis]
            for sign in (-1.0, 1.0):
                normal = np.zeros(3)
                normal[axis] = sign
                center = mid + normal * half[axis]
                u = np.zeros(3)
                u[others[0]] = half[others[0]]
                v = np.zeros(3)
                v[others[1]] = half[others[1]]
                centers.append(rotation @ center + matrix[:3, 3])
                normals.append(rotation @ normal)
                us.append(rotation @ u)
                vs.append(rotation @ v)
    u, v = np.array(us), np.array(vs)
    areas = 4 * np.linalg.norm(u, axis=1) * np.linalg.norm(v, axis=1)
    return Faces(np.array(centers), np.array(normals), u, v, areas)


def _clip(polygon: np.ndarray, axis: int, limit: float) -> np.ndarray:
    """The part of a convex polygon (k, 2) where |coordinate `axis`| <= `limit` (one side at
    a time: Sutherland-Hodgman)."""
    for sign in (1.0, -1.0):
        if len(polygon) == 0:
            return polygon
        values = sign * polygon[:, axis] - limit  # <= 0 inside
        out = []
        for k in range(len(polygon)):
            here, there = polygon[k], polygon[(k + 1) % len(polygon)]
            a, b = values[k], values[(k + 1) % len(polygon)]
            if a <= 0:
                out.append(here)
            if (a <= 0) != (b <= 0):
                out.append(here + (there - here) * (a / (a - b)))
        polygon = np.array(out) if out else np.zeros((0, 2))
    return polygon


def overlap_area(a: Faces, i: int, b: Faces, j: int) -> float:
    """Area (m^2) of face `j` of `b`, projected onto the plane of face `i` of `a`, that lies
    on that face: exact, by clipping one rectangle against the other."""
    lu, lv = float(np.linalg.norm(a.u[i])), float(np.linalg.norm(a.v[i]))
    if lu < 1e-12 or lv < 1e-12:
        return 0.0
    eu, ev = a.u[i] / lu, a.v[i] / lv
    corners = b.centers[j] + np.array(
        [b.u[j] + b.v[j], b.u[j] - b.v[j], -b.u[j] - b.v[j], -b.u[j] + b.v[j]]
    )
    polygon = np.stack([(corners - a.centers[i]) @ eu, (corners - a.centers[i]) @ ev], axis=1)
    polygon = _clip(_clip(polygon, 0, lu), 1, lv)
    if len(polygon) < 3:
        return 0.0
    x, y = polygon[:, 0], polygon[:, 1]
    return 0.5 * abs(float(x @ np.roll(y, -1) - y @ np.roll(x, -1)))


def contact_area(a: Faces, b: Faces, gap: float) -> float:
    """Area (m^2) of `a`'s faces lying flush on `b`'s, both in one frame."""
    facing = a.normals @ b.normals.T < -FACING_COSINE
    offsets = b.centers[None, :, :] - a.centers[:, None, :]
    distance = np.abs(np.einsum("ijk,ik->ij", offsets, a.normals))
    close = facing & (distance <= gap)
    total = 0.0
    for i, j in zip(*np.nonzero(close), strict=True):
        total += overlap_area(a, int(i), b, int(j))
    return total


def aligning_spins(
    axis: np.ndarray, moving_normals: np.ndarray, fixed_normals: np.ndarray, tilt_deg: float = 1.0
) -> list[float]:
    """Spins about `axis` that make a face of the moving part parallel to a fixed face, or
    as nearly as a tilt of up to `tilt_deg` off the axis allows (a hole axis a few degrees
    off: the fit is then squared, `square.py`).

    `moving_normals` are already turned by the base rotation; both are in the assembly frame.
    Returns each distinct spin once (to 1e-9 rad), smallest first.
    """
    n_perp = moving_normals - np.outer(moving_normals @ axis, axis)
    targets = np.vstack([fixed_normals, -fixed_normals])
    t_perp = targets - np.outer(targets @ axis, axis)
    ok = (
        (
            np.abs((moving_normals @ axis)[:, None] - (targets @ axis)[None, :])
            <= max(0.02, math.sin(math.radians(tilt_deg)))
        )
        & (np.linalg.norm(n_perp, axis=1) >= 0.1)[:, None]
        & (np.linalg.norm(t_perp, axis=1) >= 0.1)[None, :]
    )
    if not ok.any():
        return []
    sines = np.cross(axis, n_perp) @ t_perp.T
    cosines = n_perp @ t_perp.T
    angles = np.arctan2(sines[ok], cosines[ok])
    return [float(a) for a in np.unique(np.round(angles, 9))]


END, BROAD = 1, 2  # `face_kinds`: a hole in an end face, in a broad face (0: neither)


def face_kinds(
    part: PartType, axes: np.ndarray, points: np.ndarray, fraction: float
) -> tuple[int, ...]:
    """Per hole of `part`, the kind of face of the part's tightest box it lies in (`axes`,
    3x3, part frame to that box's; `points` sampled on its solids): `END`, a face at most
    `fraction` of the largest face's area (the end of a board, rail or leg); `BROAD`, at least
    half of it, in a part that has end faces (a board's or panel's side, a leg's side);
    0 otherwise (any face of a cube-like part)."""
    extents = np.ptp(points @ axes.T, axis=0)
    areas = np.array([extents[1] * extents[2], extents[0] * extents[2], extents[0] * extents[1]])
    largest = float(areas.max())
    if largest <= 0.0:
        return tuple(0 for _ in part.holes)
    ratios = areas / largest
    kinds = np.where(ratios <= fraction, END, np.where(ratios >= 0.5, BROAD, 0))
    if not (ratios <= fraction).any():
        kinds[:] = 0
    return tuple(
        int(kinds[int(np.argmax(np.abs(axes @ np.asarray(hole.direction))))]) for hole in part.holes
    )
