"""Hole matching: propose the transforms that join a part to a subassembly (paper, IV-B).

A join starts from one hole of each side: positions coincident and directions antiparallel
fix five degrees of freedom. The spin about the hole axis comes from a second pair of holes
(the angle of least error) or, with no second pair, from a few axis-aligned orientations to
be tested in turn. Iterated closest point then pairs every other hole within a threshold and
refits the transform to all pairs (trimesh's Procrustes fit, rigid).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ikeabot.kit.model import PartType
from ikeabot.preplan.model import PreplanParams
from ikeabot.preplan.rigid import align, rotation_about, signed_angle, transform

LEVER = 0.01  # meters: how far along a hole's axis its direction is sampled for a fit
SPIN_SPREAD = LEVER / 4  # pairs closer than this (RMS) to one line leave the spin free


@dataclass(frozen=True, eq=False)
class Ends:
    """Hole ends as parallel arrays; a pass-through hole has an entry and an exit end.

    `owners` are part instance ids, `kinds` 0 for an entry and 1 for an exit, `masks` bit sets
    of the fasteners that fit, `directions` point into the part.
    """

    positions: np.ndarray
    directions: np.ndarray
    owners: np.ndarray
    holes: np.ndarray
    kinds: np.ndarray
    masks: np.ndarray
    radii: np.ndarray

    def __len__(self) -> int:
        return len(self.holes)

    def take(self, index: np.ndarray) -> Ends:
        return Ends(
            self.positions[index],
            self.directions[index],
            self.owners[index],
            self.holes[index],
            self.kinds[index],
            self.masks[index],
            self.radii[index],
        )

    def moved(self, pose: np.ndarray) -> Ends:
        rotation = pose[:3, :3]
        return Ends(
            self.positions @ rotation.T + pose[:3, 3],
            self.directions @ rotation.T,
            self.owners,
            self.holes,
            self.kinds,
            self.masks,
            self.radii,
        )

    def owned(self, owner: int) -> Ends:
        return Ends(
            self.positions,
            self.directions,
            np.full(len(self), owner, dtype=np.int64),
            self.holes,
            self.kinds,
            self.masks,
            self.radii,
        )

    @staticmethod
    def concat(parts: list[Ends]) -> Ends:
        if not parts:
            return EMPTY_ENDS
        return Ends(*(np.concatenate([getattr(p, f) for p in parts]) for f in _FIELDS))


_FIELDS = ("positions", "directions", "owners", "holes", "kinds", "masks", "radii")


def _empty(shape: tuple[int, ...], dtype: type) -> np.ndarray:
    array = np.zeros(shape, dtype=dtype)
    array.setflags(write=False)
    return array


EMPTY_ENDS = Ends(
    _empty((0, 3), float),
    _empty((0, 3), float),
    _empty((0,), np.int64),
    _empty((0,), np.int64),
    _empty((0,), np.int64),
    _empty((0,), np.int64),
    _empty((0,), float),
)


def part_ends(part: PartType, fastener_bits: dict[str, int]) -> Ends:
    """Every hole end of a part type in its own frame (owner -1 until placed)."""
    rows: list[tuple[tuple[float, ...], tuple[float, ...], int, int, int, float]] = []
    for hole in part.holes:
        mask = 0
        for name in hole.accepts:
            mask |= fastener_bits[name]
        rows.append((hole.position, hole.direction, hole.index, 0, mask, hole.diameter / 2))
        if hole.pass_through is not None:
            back = tuple(-c for c in hole.direction)
            rows.append((hole.exit_position, back, hole.index, 1, mask, hole.diameter / 2))
    if not rows:
        return EMPTY_ENDS
    return Ends(
        np.array([r[0] for r in rows], dtype=float),
        np.array([r[1] for r in rows], dtype=float),
        np.full(len(rows), -1, dtype=np.int64),
        np.array([r[2] for r in rows], dtype=np.int64),
        np.array([r[3] for r in rows], dtype=np.int64),
        np.array([r[4] for r in rows], dtype=np.int64),
        np.array([r[5] for r in rows], dtype=float),
    )


def base_rotation(anchor_direction: np.ndarray, local_direction: np.ndarray) -> np.ndarray:
    """The smallest rotation making the moving hole's direction antiparallel to the anchor's."""
    return align(local_direction, -anchor_direction)


def pose_for_spin(
    anchor_point: np.ndarray,
    axis: np.ndarray,
    base: np.ndarray,
    local_point: np.ndarray,
    angle: float,
) -> np.ndarray:
    rotation = rotation_about(axis, angle) @ base
    return transform(rotation, anchor_point - rotation @ local_point)


def reference_spin(axis: np.ndarray, base: np.ndarray, local_direction: np.ndarray) -> float:
    """The spin that lines a main axis of the moving part up with one of the assembly frame."""
    local_axis = np.eye(3)[int(np.argmin(np.abs(local_direction)))]
    moved = base @ local_axis
    moved = moved - np.dot(moved, axis) * axis
    target = np.eye(3)[int(np.argmin(np.abs(axis)))]
    target = target - np.dot(target, axis) * axis
    if np.linalg.norm(moved) < 1e-9 or np.linalg.norm(target) < 1e-9:
        return 0.0
    return signed_angle(moved, target, axis)


def second_pair_spins(
    anchor: Ends, a: int, local: Ends, b: int, base: np.ndarray, params: PreplanParams
) -> list[float]:
    """Spins that bring a second hole of the moving part onto a second free hole, best first."""
    axis = -anchor.directions[a]
    other_a = ~((anchor.owners == anchor.owners[a]) & (anchor.holes == anchor.holes[a]))
    other_b = local.holes != local.holes[b]
    if not other_a.any() or not other_b.any():
        return []
    r = anchor.positions[other_a] - anchor.positions[a]
    q = (local.positions[other_b] - local.positions[b]) @ base.T
    r_axial, q_axial = r @ axis, q @ axis
    r_perp = r - np.outer(r_axial, axis)
    q_perp = q - np.outer(q_axial, axis)
    r_len, q_len = np.linalg.norm(r_perp, axis=1), np.linalg.norm(q_perp, axis=1)
    tol = params.pair_distance
    ok = (
        (np.abs(q_axial[:, None] - r_axial[None, :]) < tol)
        & (np.abs(q_len[:, None] - r_len[None, :]) < tol)
        & (q_len[:, None] > tol)
        & (r_len[None, :] > tol)
        & ((local.masks[other_b][:, None] & anchor.masks[other_a][None, :]) != 0)
    )
    js, is_ = np.nonzero(ok)
    if len(js) == 0:
        return []
    q_perp, r_perp = q_perp[js], r_perp[is_]
    angles = np.arctan2(np.cross(q_perp, r_perp) @ axis, np.einsum("ij,ij->i", q_perp, r_perp))
    cosines, sines = np.cos(angles)[:, None], np.sin(angles)[:, None]

    def turn(v: np.ndarray) -> np.ndarray:  # Rodrigues' formula, one angle per row
        return v * cosines + np.cross(axis, v) * sines + np.outer(v @ axis, axis) * (1 - cosines)

    dirs_b = local.directions[other_b][js] @ base.T
    facing = np.einsum("ij,ij->i", turn(dirs_b), anchor.directions[other_a][is_])
    errors = np.linalg.norm(turn(q[js]) - r[is_], axis=1)
    keep = facing < -math.cos(math.radians(params.pair_angle_deg))
    order = np.lexsort((angles[keep], errors[keep]))
    return [float(a) for a in angles[keep][order]]


def candidate_spins(
    anchor: Ends,
    a: int,
    local: Ends,
    b: int,
    base: np.ndarray,
    params: PreplanParams,
    flush: list[float] | None = None,
) -> tuple[list[float], list[float]]:
    """(spins to try, spins to try if none of those validates) for joining end `b` to end `a`.

    As in the paper: the spins that line up a second pair of holes, least error first;
    without such a pair, the `flush` spins (those lining a face up with a neighbour's face;
    those among the four quarter turns from the frame's axes first), or with none of those
    the quarter turns; the other quarter and eighth turns if none validates.
    """
    axis = -anchor.directions[a]
    start = reference_spin(axis, base, local.directions[b])
    quarter = [start + k * math.pi / 2 for k in range(4)]
    eighth = [start + math.pi / 4 + k * math.pi / 2 for k in range(4)]
    aligned = _unique_angles(second_pair_spins(anchor, a, local, b, base, params))
    if aligned:
        first = aligned
    elif flush:
        # A part drawn in an arbitrary frame: its quarter turns mean nothing, so only the
        # spins that lay a face flush with a neighbour's come first (in quarter-turn order
        # where they coincide, as for a part drawn square).
        flush = _unique_angles(flush)
        square = [q for q in _unique_angles(quarter) if _among(q, flush)]
        first = square + [f for f in flush if not _among(f, square)]
    else:
        first = _unique_angles(quarter)
    return first, [x for x in _unique_angles(quarter + eighth) if not _among(x, first)]


def _among(angle: float, angles: list[float]) -> bool:
    return any(abs(math.remainder(angle - s, 2 * math.pi)) <= 1e-7 for s in angles)


def _unique_angles(angles: list[float]) -> list[float]:
    seen: list[float] = []
    for angle in angles:
        wrapped = math.remainder(angle, 2 * math.pi)
        if all(abs(math.remainder(wrapped - s, 2 * math.pi)) > 1e-7 for s in seen):
            seen.append(wrapped)
    return seen


@dataclass(frozen=True, eq=False)
class Pairing:
    """Which ends pair up under `pose`: (anchor end index, moving end index), with errors."""

    pose: np.ndarray
    pairs: tuple[tuple[int, int], ...]
    distances: tuple[float, ...]
    angles: tuple[float, ...]  # radians off antiparallel


def _pairs(
    anchor: Ends, moved: Ends, params: PreplanParams, radius: float
) -> tuple[list[tuple[int, int]], np.ndarray, np.ndarray]:
    if len(anchor) == 0 or len(moved) == 0:
        return [], np.zeros((0, 0)), np.zeros((0, 0))
    gaps = np.linalg.norm(moved.positions[:, None, :] - anchor.positions[None, :, :], axis=2)
    dots = moved.directions @ anchor.directions.T
    cos_limit = math.cos(math.radians(params.pair_angle_deg))
    ok = (
        (gaps < radius)
        & (dots < -cos_limit)
        & ((moved.masks[:, None] & anchor.masks[None, :]) != 0)
    )
    js, is_ = np.nonzero(ok)
    order = np.lexsort((is_, js, gaps[js, is_]))
    used_a: set[tuple[int, int]] = set()
    used_b: set[int] = set()
    pairs: list[tuple[int, int]] = []
    for k in order:
        j, i = int(js[k]), int(is_[k])
        key_a = (int(anchor.owners[i]), int(anchor.holes[i]))
        key_b = int(moved.holes[j])
        if key_a in used_a or key_b in used_b:
            continue
        used_a.add(key_a)
        used_b.add(key_b)
        pairs.append((i, j))
    pairs.sort()
    return pairs, gaps, dots


def _refit(anchor: Ends, local: Ends, pairs: list[tuple[int, int]]) -> np.ndarray | None:
    """The rigid transform best fitting all pairs, or None when the pairs leave a spin free."""
    from trimesh.registration import procrustes  # trimesh is slow to import; only fits need it

    a_idx = [i for i, _ in pairs]
    b_idx = [j for _, j in pairs]
    source = np.concatenate(
        [local.positions[b_idx], local.positions[b_idx] + LEVER * local.directions[b_idx]]
    )
    target = np.concatenate(
        [anchor.positions[a_idx], anchor.positions[a_idx] - LEVER * anchor.directions[a_idx]]
    )
    centred = source - source.mean(axis=0)
    # Holes (and their lever points) within 2.5 mm (RMS) of one line leave the spin
    # about it to the faces: fitted, a millimetre of noise off the axis would turn the part.
    if np.linalg.svd(centred, compute_uv=False)[1] / math.sqrt(len(source)) < SPIN_SPREAD:
        return None
    matrix = procrustes(
        source, target, reflection=False, translation=True, scale=False, return_cost=False
    )
    return np.asarray(matrix, dtype=float)


Settle = Callable[[np.ndarray, np.ndarray], np.ndarray]  # (pose, pivot in part) -> pose


def pair_holes(
    anchor: Ends,
    local: Ends,
    pose: np.ndarray,
    a: int,
    params: PreplanParams,
    b: int = 0,
    settle: Settle | None = None,
) -> Pairing | None:
    """Pair the moving part's ends with the anchor's under `pose`, refitting by ICP: pairs
    within `pair_distance` first, then, fitted to those, within `capture_distance`.
    `settle` (the part squared to its neighbour, `square.py`) adjusts the pose before the
    first pairing, about the part's end `b`, and every refit, about the paired ends' centre.

    Returns None unless the hole of anchor end `a` ends up paired.
    """
    required = (int(anchor.owners[a]), int(anchor.holes[a]))
    if settle is not None:
        pose = settle(pose, local.positions[b])
    pairs, gaps, dots = _pairs(anchor, local.moved(pose), params, params.pair_distance)
    for _ in range(params.icp_iterations):
        if len(pairs) < 2:
            break
        refit = _refit(anchor, local, pairs)
        if refit is None:
            break
        if settle is not None:
            refit = settle(refit, local.positions[[j for _, j in pairs]].mean(axis=0))
        # Once fitted to two or more pairs, a hole a little farther off is still a join: the
        # error of parts placed before adds up along a chain (a shelf held at one end).
        new_pairs, new_gaps, new_dots = _pairs(
            anchor, local.moved(refit), params, params.capture_distance
        )
        pose, gaps, dots = refit, new_gaps, new_dots
        if new_pairs == pairs:
            break
        pairs = new_pairs
    if not any((int(anchor.owners[i]), int(anchor.holes[i])) == required for i, _ in pairs):
        return None
    distances = tuple(float(gaps[j, i]) for i, j in pairs)
    angles = tuple(math.acos(max(-1.0, min(1.0, -float(dots[j, i])))) for i, j in pairs)
    return Pairing(pose, tuple(pairs), distances, angles)
