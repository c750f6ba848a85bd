"""The search's values: a subassembly (`_State`), a proposed mating (`_Candidate`) and its
search order, a join; the budget's stop signal and the progress callback's type."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ikeabot.preplan.matching import Ends

EPSILON = 1e-9


@dataclass(frozen=True)
class _Join:
    a_owner: int
    a_hole: int
    a_kind: int
    b_owner: int
    b_hole: int
    b_kind: int
    mask: int
    error: float


@dataclass(frozen=True, eq=False)
class _State:
    instances: tuple[int, ...]  # placed part instances, in placement order
    poses: tuple[np.ndarray, ...]  # their poses
    bounds: np.ndarray  # their world bounding boxes, (n, 2, 3)
    next_index: tuple[int, ...]  # per part type: the first instance not yet placed
    open_ends: Ends  # ends of holes still free, in placement and hole order
    access_ends: Ends  # the far ends of pass-through holes in use: must stay uncovered
    joins: tuple[_Join, ...]
    matings: tuple[tuple[int, tuple[int, ...], float], ...]
    penalty: float
    key: tuple[object, ...] = ()  # the signatures of its matings: identifies the state
    ties: tuple[tuple[np.ndarray, ...], ...] = ()  # per mating, its tied alternatives
    aligned: int = 0  # faces lined up with the part each joined, summed over the matings


@dataclass(frozen=True, eq=False)
class _Candidate:
    instance: int
    type_index: int
    pose: np.ndarray
    bounds: np.ndarray
    joins: tuple[_Join, ...]
    open_ends: Ends
    access_ends: Ends
    penalty: float
    orphans: int  # free holes of the new part in the plane of a hole it joined: a partial fit
    signature: tuple[object, ...]
    contact: float = 0.0  # face area (m^2) lying flush against the placed parts
    spread: float = 0.0  # compactness of the subassembly with this part (`_Search.spread`)
    ties: tuple[np.ndarray, ...] = ()  # poses of other matings of its step that tie with it
    bucket: int = 0  # its tie group: penalties within the tie margin of the group's least
    aligned: int = 0  # faces parallel to a face of the part it joins (squarely built)
    contact_rank: int = 0  # contact in tenths of the best contact among its ties
    against: int = 0  # its joins at the entry end of a pass-through hole (`_Search.against`)
    outward: int = 0  # its free holes facing away from the subassembly (`_outward`)

    def order(self) -> tuple[float, int, int, int, float, int, int, int, float, float]:
        """Search order: lower penalty first (to within the tie margin), then whole hole
        patterns, then more joins, then more free holes to build on (a part that carries
        the build on before one that ends it), then more face contact, then fewer free holes
        facing out of the subassembly (a leg turned so its rail holes face the other legs),
        then faces lined up with the part it joins, then fewer fasteners driven against their
        hole, then a more compact subassembly."""
        return (
            self.bucket,
            self.orphans,
            -len(self.joins),
            -len(self.open_ends),
            -self.contact_rank,
            self.outward,
            -self.aligned,
            self.against,
            round(self.spread, 6),
            round(self.penalty, 9),
        )

    def step(self) -> tuple[object, ...]:
        """Matings of one step that differ only in turn or side share this."""
        holes = tuple(sorted({(j.a_owner, j.a_hole) for j in self.joins}))
        return (self.type_index, holes, self.order()[:3])

    def ties_with(self, other: _Candidate) -> bool:
        """Equal to within the tie margin, 5 % of face contact and 1 % of compactness."""
        contact = max(self.contact, other.contact)
        spread = max(self.spread, other.spread)
        return (
            abs(self.contact - other.contact) <= 0.05 * contact
            and abs(self.spread - other.spread) <= 0.01 * spread
        )


class _Stop(Exception):
    """The evaluation budget or the time ran out."""


Progress = Callable[[int, int, bool], None]  # (matings evaluated, budget, found one yet)
