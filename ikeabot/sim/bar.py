"""A bar-like part as the skills see it: its length, axis and width (in its bar frame)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ikeabot.transforms import rot4

#: The four quarter turns about a bar's axis (rad): a square bar's, and any screwed bar's.
QUARTER_TURNS = tuple(k * math.pi / 2 for k in range(4))


@dataclass(frozen=True)
class BarGeometry:
    """A bar part: length, and where its axis runs in the part frame (y, z); `turns`: the
    turns (rad) about that axis that leave it looking the same (`ikeabot.sim.turns`)."""

    length: float = 0.400
    axis_offset: tuple[float, float] = (0.025, 0.025)
    width: float = 0.050
    turns: tuple[float, ...] = QUARTER_TURNS

    def turned(self, angle: float) -> np.ndarray:
        """The bar frame turned by `angle` (rad) about its axis (4x4, in the bar frame)."""
        y, z = self.axis_offset
        return rot4((1.0, 0.0, 0.0), angle, (0.0, y, z))

    def point(self, T_part: np.ndarray, s: float) -> np.ndarray:
        return (T_part @ np.array([s, self.axis_offset[0], self.axis_offset[1], 1.0]))[:3]

    def axis_point(
        self, T_part: np.ndarray, near: np.ndarray, end_margin: float = 0.03
    ) -> np.ndarray:
        """The point of the bar's axis closest to `near` (kept off its very ends)."""
        c0 = self.point(T_part, 0.0)
        u = T_part[:3, 0]
        s = float(np.clip(np.dot(np.asarray(near) - c0, u), end_margin, self.length - end_margin))
        return c0 + u * s
