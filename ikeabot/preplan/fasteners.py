"""Fasteners for joins: one per join, fitting both its holes, within the kit's counts."""

from __future__ import annotations

import numpy as np
from scipy.optimize import linear_sum_assignment


def assign_fasteners(masks: list[int], counts: list[int]) -> list[int] | None:
    """A fastener index for every join (bit set `masks[i]`) within `counts`, or None."""
    if not masks:
        return []
    singles = [m for m in masks if m & (m - 1) == 0]
    if len(singles) == len(masks):
        used = [0] * len(counts)
        choice = []
        for m in masks:
            f = m.bit_length() - 1
            used[f] += 1
            if used[f] > counts[f]:
                return None
            choice.append(f)
        return choice
    slots = [f for f, n in enumerate(counts) for _ in range(n)]
    if len(slots) < len(masks):
        return None
    cost = np.array([[0.0 if m >> f & 1 else 1.0 for f in slots] for m in masks])
    rows, cols = linear_sum_assignment(cost)
    if cost[rows, cols].sum() > 0:
        return None
    choice = [0] * len(masks)
    for r, c in zip(rows, cols, strict=True):
        choice[r] = slots[c]
    return choice
