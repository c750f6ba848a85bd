"""How much overlap between two placed parts is tolerated (docs/preplanner.md, "Tolerances").

Real collision primitives are approximate: at a true joint a shelf's box may sit a few
millimetres into the side panel's. An overlap is therefore judged against the thinner of the
two parts, and forgiven more near a join between them (within `join_reach` of a joined hole,
or along a joined hole's axis), where approximate primitives meet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ikeabot.preplan.collision import Overlap
from ikeabot.preplan.model import PreplanParams

AXIS_COSINE = math.cos(
    math.radians(30.0)
)  # an overlap normal this close to a hole axis is along it


@dataclass(frozen=True, eq=False)
class JoinPoint:
    """A hole of part instance `owner` that the part being placed is joined to."""

    owner: int
    position: np.ndarray
    axis: np.ndarray


@dataclass(frozen=True)
class Allowance:
    """How deep an overlap may go (`limit`), and whether it lies along a joined hole's axis
    (`along`): the mating faces of a join pressed into each other, which costs nothing."""

    limit: float
    along: bool = False


def allowance(
    params: PreplanParams, thinner: float, overlap: Overlap, joins: tuple[JoinPoint, ...]
) -> Allowance:
    """The overlap depth tolerated (as a penalty) between two parts; `joins` are theirs."""
    p = params
    base = max(p.max_penetration, min(p.penetration_fraction * thinner, p.penetration_cap))
    for join in joins:
        near = float(np.linalg.norm(overlap.point - join.position)) <= p.join_reach
        along = abs(float(np.dot(overlap.normal, join.axis))) >= AXIS_COSINE
        if near or along:
            forgiven = min(p.join_penetration_fraction * thinner, p.join_penetration_cap)
            return Allowance(max(base, forgiven), along)
    return Allowance(base)


def overlap_penalty(params: PreplanParams, depth: float, allowed: Allowance) -> float:
    """The penalty of an overlap within its allowance: depth over the limit, weighted; an
    overlap at a join along its axis (approximate primitives of mating faces) is CAD noise
    and weighs `weight_join_penetration`."""
    weight = params.weight_join_penetration if allowed.along else params.weight_penetration
    return weight * depth / allowed.limit
