"""Jigs: fixed support blocks the cell would lay out under parts that would otherwise hang.

A part placed between others that touches them only at their sides (a bench's stretcher
between its leg panels, `ikeabot.blueprint.support`) has nothing to rest on until it is
fastened. A real cell sets a jig under it first: a block from the floor to the part's
underside, its footprint the part's box footprint drawn in by `CLEARANCE` so it does not rub
the neighbours it sits between. `layout_jigs` sizes one for each part that hangs, in placing
order and in a frame whose +z is up (the floor at `floor`), and refuses a jig where it would
cut into any part of the assembly (it stays in place while the rest are placed) or where the
part's underside is not level. The jig is a static box like the flip platform
(`ikeabot.sim.jigs.add_jigs`). Not used by any kit's build yet: the cell lays the base
part first (see docs/demo.md, "Jigs").
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ikeabot.blueprint.support import REST_TOL, Unsupported, first_unsupported, part_boxes
from ikeabot.preplan.model import Assembly

#: How far (m) a jig's footprint is drawn in from its part's on every side.
CLEARANCE = 0.003
#: The least height (m) worth a jig; a part lower than this rests on the floor.
MIN_HEIGHT = 0.01
#: How deep (m) two boxes may meet before they count as cutting into each other.
CUT_TOL = 1e-4


@dataclass(frozen=True)
class Jig:
    """A support block under `part`: its centre and half extents (m), axis-aligned in the
    frame it was laid out in (z up)."""

    part: str
    centre: tuple[float, float, float]
    half: tuple[float, float, float]

    @property
    def top(self) -> float:
        """The height of its top face."""
        return self.centre[2] + self.half[2]

    def corners(self) -> np.ndarray:
        """Its eight corners (8 x 3)."""
        signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
        return np.asarray(self.centre) + signs * np.asarray(self.half)

    def describe(self) -> str:
        """For messages."""
        w, d, h = (2 * v for v in self.half)
        return f"a jig {w:.3f} x {d:.3f} m, {h:.3f} m tall, under `{self.part}`"


@dataclass(frozen=True)
class JigLayout:
    """The jigs for a placing order and what still has nothing to rest on with them: `left`
    is the first part that topples, has an underside that is not level, or has no room for a
    jig under it (`why` says which), None when every part rests."""

    jigs: tuple[Jig, ...]
    left: Unsupported | None = None
    why: str = ""


def jig_under(
    part: str, box: np.ndarray, others: Sequence[np.ndarray], floor: float = 0.0
) -> Jig | str:
    """The jig under the part with box corners `box` (z up), clear of the boxes `others`; or
    why there is none (its underside not level, or a box in the way)."""
    lo, hi = box.min(axis=0), box.max(axis=0)
    bottom = box[:, 2] <= lo[2] + REST_TOL
    if int(bottom.sum()) < 4 or np.ptp(box[bottom][:, :2], axis=0).min() <= 2 * CLEARANCE:
        return f"the underside of `{part}` is not a level face a jig could hold"
    height = float(lo[2]) - floor
    if height < MIN_HEIGHT:
        return f"`{part}` is {height:.3f} m up, too low for a jig"
    j_lo = np.array([lo[0] + CLEARANCE, lo[1] + CLEARANCE, floor])
    j_hi = np.array([hi[0] - CLEARANCE, hi[1] - CLEARANCE, float(lo[2])])
    for other in others:
        o_lo, o_hi = other.min(axis=0), other.max(axis=0)
        if np.all(np.minimum(j_hi, o_hi) - np.maximum(j_lo, o_lo) > CUT_TOL):
            return f"a jig under `{part}` would cut into another part"
    centre = (j_lo + j_hi) / 2
    half = (j_hi - j_lo) / 2
    return Jig(part, tuple(float(v) for v in centre), tuple(float(v) for v in half))


def layout_jigs(
    assembly: Assembly, order: Sequence[str], to_frame: np.ndarray, floor: float = 0.0
) -> JigLayout:
    """The jigs that let every part in `order` rest when placed (the assembly posed by
    `to_frame`, z up): walking the order, a jig under each part that hangs (`first_unsupported`
    with the jigs so far), clear of every part of the assembly; stops at the first part that
    topples or that no jig can hold."""
    boxes = part_boxes(assembly, to_frame)
    jigs: list[Jig] = []
    while True:
        hangs = first_unsupported(assembly, order, to_frame, floor, supports=_corners(jigs))
        if hangs is None:
            return JigLayout(tuple(jigs))
        if hangs.topples:
            return JigLayout(tuple(jigs), hangs, hangs.describe())
        others = [b for name, b in boxes.items() if name != hangs.part]
        jig = jig_under(hangs.part, boxes[hangs.part], others, floor)
        if isinstance(jig, str):
            return JigLayout(tuple(jigs), hangs, jig)
        jigs.append(jig)


def _corners(jigs: Sequence[Jig]) -> tuple[np.ndarray, ...]:
    return tuple(j.corners() for j in jigs)
