"""Reasons no search can succeed, found before searching: bad input named by part and hole.

Each is a failure of the preplanner (exit status 3 of `ikeabot blueprint`): the kit reads fine
but its parts cannot make one plausible assembly.
"""

from __future__ import annotations

import numpy as np
from scipy.sparse.csgraph import connected_components

from ikeabot.kit.model import Kit, PartType


def _mask(part: PartType, index: int, bits: dict[str, int]) -> int:
    mask = 0
    for name in part.holes[index].accepts:
        mask |= bits[name]
    return mask


def _fits(kit: Kit, a: PartType, mask: int, bits: dict[str, int]) -> list[str]:
    """Part types (a itself only when it has two or more parts) with a hole fitting `mask`."""
    return [
        b.name
        for b in kit.parts
        if (b is not a or b.count > 1)
        and any(_mask(b, j, bits) & mask for j in range(len(b.holes)))
    ]


def static_failure(kit: Kit) -> str | None:
    """Why `kit` cannot be assembled, or None when the search may try."""
    total = sum(part.count for part in kit.parts)
    holes = sum(part.count * len(part.holes) for part in kit.parts)
    if total <= 1:
        return None
    for part in kit.parts:
        if not part.holes:
            return (
                f"no plausible assembly exists: part type '{part.name}' has no holes, "
                "so it cannot be attached to anything (give it the holes its fasteners go in)"
            )
    bits = {f.name: 1 << k for k, f in enumerate(kit.fasteners)}
    index = {p.name: k for k, p in enumerate(kit.parts)}
    links = np.eye(len(kit.parts), dtype=bool)
    for part in kit.parts:
        for hole in part.holes:
            partners = _fits(kit, part, _mask(part, hole.index, bits), bits)
            if not partners:
                takes = ", ".join(hole.accepts)
                return (
                    f"no plausible assembly exists: {part.name}.holes[{hole.index}] takes "
                    f"{takes}, but no hole of another part does"
                )
            for other in partners:
                links[index[part.name], index[other]] = True
    count, labels = connected_components(links, directed=False)
    if count > 1:
        first = ", ".join(p.name for k, p in enumerate(kit.parts) if labels[k] == labels[0])
        rest = ", ".join(p.name for k, p in enumerate(kit.parts) if labels[k] != labels[0])
        return (
            "no plausible assembly exists: the parts cannot all be joined: no hole of "
            f"{rest} takes a fastener that a hole of {first} takes"
        )
    if holes % 2:
        return f"no plausible assembly exists: the kit has {holes} holes, an odd number cannot be filled in pairs"
    return None
