"""Congruent part types, found by shape, whatever the kit calls them.

Real kits list congruent parts (the same board twice, drawn in two files) as separate part
types; the search would then try every permutation of them. Two types are congruent when a
rigid motion (no mirror) takes one onto the other: every hole onto a hole that takes the same
fasteners, within `congruence_distance` in position and 5 degrees in direction, and the
geometry onto the geometry within the same distance (the symmetric Hausdorff distance of
points sampled on the solids). Congruent types become one class: one part type of the kit the
search runs on (so only its first unplaced part is ever tried), one ABPL group in the
blueprint. The class takes the name, geometry and holes of its first type in kit order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial import cKDTree

from ikeabot.kit.model import Kit, PartType, Shape
from ikeabot.preplan.rigid import align, rotation_about, transform

ANGLE_COSINE = math.cos(math.radians(5.0))  # hole directions this close are the same
SPIN_SAMPLES = 72  # spins tried about a hole axis when the holes leave the spin open
MAX_MESH_POINTS = 400


@dataclass(frozen=True, eq=False)
class MergedType:
    """One kit part type folded into a class.

    `transform` (4x4) takes this type's coordinates to the class's (its first type's);
    `holes[i]` is the class's hole index for this type's hole `i`.
    """

    type: str
    count: int
    transform: np.ndarray
    holes: tuple[int, ...]
    residual: float  # the worst disagreement (meters) of holes or geometry after the motion


@dataclass(frozen=True, eq=False)
class PartClass:
    """Congruent part types searched, and written in the blueprint, as one type `name`."""

    name: str
    members: tuple[MergedType, ...]

    @property
    def count(self) -> int:
        return sum(m.count for m in self.members)

    def origin(self, index: int) -> tuple[MergedType, int]:
        """Which kit part the class's part `index` stands for: (its type, its index there)."""
        for member in self.members:
            if index < member.count:
                return member, index
            index -= member.count
        raise IndexError(index)

    def describe(self) -> str:
        names = ", ".join(m.type for m in self.members)
        worst = max(m.residual for m in self.members)
        return (
            f"merged: part types {names} are congruent (within {worst * 1000:.1f} mm): "
            f"one class '{self.name}' of {self.count} parts"
        )


# ---- geometry as points ----


def _unit_cube_points() -> np.ndarray:
    grid = np.array([[x, y, z] for x in (-1, 0, 1) for y in (-1, 0, 1) for z in (-1, 0, 1)])
    return grid[np.any(grid != 0, axis=1)].astype(float)


_CUBE = _unit_cube_points()


def _shape_points(shape: Shape) -> np.ndarray:
    if shape.kind == "box":
        local = _CUBE * np.asarray(shape.half_extents)
    elif shape.kind == "cylinder":
        angles = np.linspace(0.0, 2 * math.pi, 24, endpoint=False)
        ring = np.stack([np.cos(angles), np.sin(angles)], axis=1) * shape.radius
        half = shape.height / 2
        local = np.vstack(
            [np.hstack([ring, np.full((24, 1), z)]) for z in (-half, half)]
            + [np.array([[0.0, 0.0, -half], [0.0, 0.0, half]])]
        )
    elif shape.kind == "sphere":
        k = np.arange(32) + 0.5
        polar, azimuth = np.arccos(1 - 2 * k / 32), math.pi * (1 + 5**0.5) * k
        local = shape.radius * np.stack(
            [np.cos(azimuth) * np.sin(polar), np.sin(azimuth) * np.sin(polar), np.cos(polar)],
            axis=1,
        )
    else:
        local = np.asarray(shape.vertices)
        if len(local) > MAX_MESH_POINTS:
            local = local[:: math.ceil(len(local) / MAX_MESH_POINTS)]
    matrix = np.asarray(shape.transform)
    return local @ matrix[:3, :3].T + matrix[:3, 3]


def shape_points(part: PartType) -> np.ndarray:
    """Points on the part's solids (corners, edge and face centres; rings; mesh vertices)."""
    return np.vstack([_shape_points(shape) for shape in part.shapes])


def hausdorff(a: np.ndarray, b: np.ndarray, tree_b: cKDTree | None = None) -> float:
    """The symmetric Hausdorff distance of two point sets."""
    tree_b = tree_b or cKDTree(b)
    return max(float(tree_b.query(a)[0].max()), float(cKDTree(a).query(b)[0].max()))


# ---- one pair of types ----


def _hole_key(part: PartType, index: int) -> tuple[object, ...]:
    hole = part.holes[index]
    return (hole.accepts, round(hole.diameter, 4), hole.pass_through is not None)


def _hole_residual(
    a: PartType, b: PartType, motion: np.ndarray, tol: float
) -> tuple[float, tuple[int, ...]] | None:
    """Match every hole of `a` moved by `motion` to a hole of `b`: (worst distance, matching)."""
    rotation, shift = motion[:3, :3], motion[:3, 3]
    pa = np.array([h.position for h in a.holes]) @ rotation.T + shift
    da = np.array([h.direction for h in a.holes]) @ rotation.T
    pb = np.array([h.position for h in b.holes])
    db = np.array([h.direction for h in b.holes])
    gaps = np.linalg.norm(pa[:, None, :] - pb[None, :, :], axis=2)
    keys_b = [_hole_key(b, j) for j in range(len(b.holes))]
    fits = (da @ db.T >= ANGLE_COSINE) & np.array(
        [[_hole_key(a, i) == kb for kb in keys_b] for i in range(len(a.holes))]
    )
    for i, hole in enumerate(a.holes):  # a pass-through hole must go through as deep
        for j, other in enumerate(b.holes):
            if hole.pass_through is not None and other.pass_through is not None:
                fits[i, j] &= abs(hole.pass_through - other.pass_through) <= tol
    cost = np.where(fits & (gaps <= tol), gaps, 1e6)
    rows, cols = linear_sum_assignment(cost)
    if cost[rows, cols].max(initial=0.0) > tol:
        return None
    matching = [0] * len(a.holes)
    for r, c in zip(rows, cols, strict=True):
        matching[r] = int(c)
    return float(gaps[rows, cols].max(initial=0.0)), tuple(matching)


def _spins(a: PartType, b: PartType, j: int, base: np.ndarray, tol: float) -> list[float]:
    """Spins about hole `j` of `b` that line a second hole of `a` up with one of `b`'s."""
    axis = np.asarray(b.holes[j].direction)
    origin_a, origin_b = np.asarray(a.holes[0].position), np.asarray(b.holes[j].position)
    for k in range(1, len(a.holes)):
        offset = base @ (np.asarray(a.holes[k].position) - origin_a)
        perp = offset - np.dot(offset, axis) * axis
        if np.linalg.norm(perp) < 4 * tol:
            continue
        spins = []
        for m, hole in enumerate(b.holes):
            if _hole_key(b, m) != _hole_key(a, k):
                continue
            target = np.asarray(hole.position) - origin_b
            target_perp = target - np.dot(target, axis) * axis
            if abs(np.linalg.norm(target_perp) - np.linalg.norm(perp)) > 2 * tol:
                continue
            cross = float(np.dot(np.cross(perp, target_perp), axis))
            spins.append(math.atan2(cross, float(np.dot(perp, target_perp))))
        return spins
    return [2 * math.pi * s / SPIN_SAMPLES for s in range(SPIN_SAMPLES)]


def congruence(
    a: PartType, b: PartType, tol: float
) -> tuple[np.ndarray, tuple[int, ...], float] | None:
    """(motion taking `a` onto `b`, hole matching, residual), or None when not congruent."""
    if len(a.holes) != len(b.holes) or not a.holes:
        return None
    if sorted(map(str, (_hole_key(a, i) for i in range(len(a.holes))))) != sorted(
        map(str, (_hole_key(b, i) for i in range(len(b.holes))))
    ):
        return None
    points_a, points_b = shape_points(a), shape_points(b)
    spread_a = np.sqrt(np.linalg.eigvalsh(np.cov(points_a.T)))
    spread_b = np.sqrt(np.linalg.eigvalsh(np.cov(points_b.T)))
    if np.max(np.abs(spread_a - spread_b)) > 2 * tol:
        return None
    tree_b = cKDTree(points_b)
    best: tuple[float, np.ndarray, tuple[int, ...], float] | None = None
    origin_a = np.asarray(a.holes[0].position)
    for j in range(len(b.holes)):
        if _hole_key(b, j) != _hole_key(a, 0):
            continue
        axis = np.asarray(b.holes[j].direction)
        base = align(np.asarray(a.holes[0].direction), axis)
        spins = _spins(a, b, j, base, tol)
        scored = []
        for spin in spins:
            rotation = rotation_about(axis, spin) @ base
            motion = transform(rotation, np.asarray(b.holes[j].position) - rotation @ origin_a)
            moved = points_a @ rotation.T + motion[:3, 3]
            scored.append((float(tree_b.query(moved)[0].max()), spin))
        scored.sort()
        for _, spin in scored[:3]:
            for fine in (spin + math.radians(d) for d in np.arange(-2.5, 2.51, 0.25)):
                rotation = rotation_about(axis, fine) @ base
                shift = np.asarray(b.holes[j].position) - rotation @ origin_a
                motion = transform(rotation, shift)
                holes = _hole_residual(a, b, motion, tol)
                if holes is None:
                    continue
                shape = hausdorff(points_a @ rotation.T + shift, points_b, tree_b)
                residual = max(holes[0], shape)
                if residual <= tol and (best is None or residual < best[0]):
                    best = (residual, motion, holes[1], residual)
    if best is None:
        return None
    return best[1], best[2], best[3]


# ---- the whole kit ----


def find_classes(kit: Kit, tol: float) -> tuple[PartClass, ...]:
    """The classes of two or more congruent part types, each led by its first type."""
    classes: list[PartClass] = []
    taken: set[str] = set()
    for k, lead in enumerate(kit.parts):
        if lead.name in taken:
            continue
        identity = tuple(range(len(lead.holes)))
        members = [MergedType(lead.name, lead.count, np.eye(4), identity, 0.0)]
        for other in kit.parts[k + 1 :]:
            if other.name in taken:
                continue
            found = congruence(other, lead, tol)
            if found is not None:
                motion, holes, residual = found
                members.append(MergedType(other.name, other.count, motion, holes, residual))
                taken.add(other.name)
        if len(members) > 1:
            classes.append(PartClass(lead.name, tuple(members)))
    return tuple(classes)


def merged_kit(kit: Kit, classes: tuple[PartClass, ...]) -> Kit:
    """The kit with each class as one part type (its first type's, with the total count)."""
    if not classes:
        return kit
    folded = {m.type for c in classes for m in c.members[1:]}
    counts = {c.name: c.count for c in classes}
    parts = tuple(
        PartType(p.name, counts.get(p.name, p.count), p.file, p.center, p.holes, p.shapes)
        for p in kit.parts
        if p.name not in folded
    )
    return Kit(kit.path, parts, kit.fasteners, kit.hole_diameters)
