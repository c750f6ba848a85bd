"""Which heavy panels the cell slides along the platform (one robot) instead of carrying.

A panel one arm cannot lift (`ikeabot.blueprint.lift`) that stands on an edge as the assembly
is built, its holes level and along its length, is never lifted: one robot pushes it along the
platform onto them (`ikeabot.sim.skills.slide.SlidePlace`). The blueprint then makes its step
a one-robot action (`ikeabot.blueprint.team_carry.slide_action`). Pure geometry: the base
part's work frame (the way up the cell builds it) and the kit's hole directions.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from ikeabot.blueprint.lift import placed_axis
from ikeabot.preplan.model import Assembly

UP = np.array([0.0, 0.0, 1.0])
#: Within this angle (deg) the holes' axis must be level and along the panel's length.
LEVEL_TOL = 5.0


def slide_axis(R_part: np.ndarray, half, d: np.ndarray) -> tuple[int, str | None]:
    """The panel axis (index in its box) the holes' world direction `d` runs along, for a
    panel turned `R_part`, box `half`, or why it cannot be slid (a phrase)."""
    half = np.asarray(half, float)
    thin = int(np.argmin(half))
    if abs(float(R_part[:, thin] @ UP)) > math.sin(math.radians(LEVEL_TOL)):
        return -1, "it does not stand on an edge (its thin side is not level)"
    if abs(float(d @ UP)) > math.sin(math.radians(LEVEL_TOL)):
        return -1, "its holes are not level"
    k = max((j for j in range(3) if j != thin), key=lambda j: abs(float(R_part[:, j] @ d)))
    if abs(float(R_part[:, k] @ d)) < math.cos(math.radians(LEVEL_TOL)):
        return -1, "its holes do not run along its length"
    return k, None


def slid_types(assembly: Assembly, heavy: Iterable[str], work: np.ndarray) -> frozenset[str]:
    """The part types among `heavy` every moved part of which the cell slides, with the base
    part laid as the work frame `work` says (its z column is the cell's up in the base part's
    frame): standing on an edge, the holes it is placed by level and along its length."""
    heavy = set(heavy)
    R_root = np.asarray(work, float)[:3, :3].T  # base part frame -> cell
    joins = assembly.joins
    verdict: dict[str, bool] = {}
    for mating in assembly.matings[1:]:
        placed = next(p for p in assembly.parts if p.name == mating.part)
        if placed.type not in heavy or placed.name == assembly.frame:
            continue
        ptype = assembly.kit.part(placed.type)
        holes = [joins[k].b.hole for k in mating.joins]
        axis = placed_axis(ptype, holes)
        ok = axis is not None
        if ok:
            R = R_root @ np.asarray(placed.transform, float)[:3, :3]
            lo, hi = ptype.bounds()
            half = (np.asarray(hi, float) - np.asarray(lo, float)) / 2
            _k, why = slide_axis(R, half, R[:, axis])
            ok = why is None
        verdict[placed.type] = verdict.get(placed.type, True) and ok
    return frozenset(t for t, ok in verdict.items() if ok)
