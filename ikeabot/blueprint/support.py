"""Whether each part has something to rest on when it is placed, in a given order and way up.

A part set down on the floor (or the platform) or on the top of a part placed before it stays
where it is put while it is fastened; a part that touches the parts before it only at their
sides (a bench's stretcher between its leg panels) hangs in the air until it is screwed, and
a part standing on a narrow edge must stand on its own. Only boxes (`PartType.corners`) and
heights are used, in a frame whose +z is up (`ikeabot.demo.orientation.on_the_floor`).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ikeabot.blueprint.upright import stands
from ikeabot.preplan.model import Assembly

#: A part's underside this close (m) to the floor or to a top below it rests on it.
REST_TOL = 0.002
#: The overlap (m) in x and y a part must have with the top it rests on.
MIN_OVERLAP = 0.005


@dataclass(frozen=True)
class Unsupported:
    """A part with nothing to rest on when placed: `height` is its underside above the floor
    (m); `topples` says it would rest on the floor but not stand on its own."""

    part: str
    height: float
    topples: bool = False

    def describe(self) -> str:
        """For messages."""
        if self.topples:
            return f"`{self.part}` would stand on the floor on an edge it does not stay up on"
        return (
            f"`{self.part}` would be {self.height:.3f} m above the floor with nothing under it "
            "to rest on until it is fastened (it touches the parts before it at their sides)"
        )


def part_boxes(assembly: Assembly, to_frame: np.ndarray) -> dict[str, np.ndarray]:
    """Each part's box corners (8 x 3) taken by `to_frame` (from the base part's frame)."""
    out = {}
    for placed in assembly.parts:
        T = to_frame @ np.asarray(placed.transform, float)
        corners = assembly.kit.part(placed.type).corners()
        out[placed.name] = corners @ T[:3, :3].T + T[:3, 3]
    return out


def first_unsupported(
    assembly: Assembly,
    order: Sequence[str],
    to_frame: np.ndarray,
    floor: float = 0.0,
    supports: Sequence[np.ndarray] = (),
) -> Unsupported | None:
    """The first part in `order` that, placed after the ones before it with the assembly posed
    by `to_frame` (z up, the floor at `floor`), rests neither on the floor nor on the top of
    a part placed before it or of a fixed box in `supports` (corners, 8 x 3: the cell's jigs,
    `ikeabot.blueprint.jig`), or that rests on the floor but would not stand; None when every
    part has a place to rest."""
    boxes = part_boxes(assembly, to_frame)
    placed: list[np.ndarray] = [np.asarray(box, float) for box in supports]
    for part in order:
        pts = boxes[part]
        lo, hi = pts.min(axis=0), pts.max(axis=0)
        if float(lo[2]) <= floor + REST_TOL:
            if not stands(pts, pts.mean(axis=0)):
                return Unsupported(part, float(lo[2]) - floor, topples=True)
        elif not any(_rests_on(lo, hi, other) for other in placed):
            return Unsupported(part, float(lo[2]) - floor)
        placed.append(pts)
    return None


def _rests_on(lo: np.ndarray, hi: np.ndarray, below: np.ndarray) -> bool:
    """Whether a box from `lo` to `hi` sits on the top of the box with corners `below`."""
    b_lo, b_hi = below.min(axis=0), below.max(axis=0)
    if abs(float(lo[2] - b_hi[2])) > REST_TOL:
        return False
    overlap = np.minimum(hi[:2], b_hi[:2]) - np.maximum(lo[:2], b_lo[:2])
    return bool(np.all(overlap >= MIN_OVERLAP))
