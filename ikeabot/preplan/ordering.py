"""Ordering helpers of the candidates of one step: tie groups and tied alternatives, the
identity of free hole ends, partial fits and holes facing out of the subassembly."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import replace

import numpy as np

from ikeabot.preplan.matching import Ends
from ikeabot.preplan.model import PreplanParams
from ikeabot.preplan.state import _Candidate


def _with_ties(candidates: list[_Candidate]) -> list[_Candidate]:
    """Note on each candidate the other matings of its step that tie with it in every way."""
    steps: dict[tuple[object, ...], list[_Candidate]] = {}
    for candidate in candidates:
        steps.setdefault(candidate.step(), []).append(candidate)
    if all(len(group) == 1 for group in steps.values()):
        return candidates
    out = []
    for candidate in candidates:
        group = steps[candidate.step()]
        ties = tuple(
            other.pose for other in group if other is not candidate and candidate.ties_with(other)
        )
        out.append(replace(candidate, ties=ties) if ties else candidate)
    return out


def _tie_groups(candidates: list[_Candidate], margin: Callable[[float], float]) -> list[_Candidate]:
    """Number the candidates' tie groups: in penalty order, a group takes every candidate
    within `margin(penalty)` of its cheapest."""
    out: list[_Candidate] = []
    group, start = -1, -math.inf
    for candidate in sorted(candidates, key=lambda c: round(c.penalty, 9)):
        if candidate.penalty > start + margin(candidate.penalty):
            group, start = group + 1, candidate.penalty
        out.append(replace(candidate, bucket=group))
    return out


def _same_ends(a: Ends, b: Ends, tol: float) -> bool:
    """Whether two sets of free hole ends lie within `tol` of each other, pointing alike."""
    if len(a) == 0:
        return True
    gaps = np.linalg.norm(a.positions[:, None, :] - b.positions[None, :, :], axis=2)
    alike = (a.directions @ b.directions.T > 0.99) & (gaps <= tol)
    return bool(alike.any(axis=1).all() and alike.any(axis=0).all())


def _keys(ends: Ends) -> np.ndarray:
    """One integer per (owner, hole): the identity of a hole, whichever end."""
    return ends.owners * 100_000 + ends.holes


def _outward(free: Ends, bounds: np.ndarray) -> int:
    """How many of the free ends face away from the centre of the subassembly's bounding
    box (`bounds`, (n, 2, 3)): a part attached there would grow the build outward."""
    if len(free) == 0:
        return 0
    centre = (bounds[:, 0].min(axis=0) + bounds[:, 1].max(axis=0)) / 2
    facing = np.einsum("ij,ij->i", -free.directions, centre - free.positions)
    return int(np.count_nonzero(facing < 0.0))


def _orphans(free: Ends, paired: Ends, params: PreplanParams) -> int:
    """Free ends facing the same way as, and in the plane of, an end just joined."""
    if len(free) == 0:
        return 0
    cos_limit = math.cos(math.radians(params.pair_angle_deg))
    same_way = free.directions @ paired.directions.T > cos_limit
    offsets = free.positions[:, None, :] - paired.positions[None, :, :]
    in_plane = np.abs(np.einsum("ijk,jk->ij", offsets, paired.directions)) < params.pair_distance
    return int(np.count_nonzero((same_way & in_plane).any(axis=1)))
