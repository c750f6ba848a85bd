"""A bar-like part as the skills see it: its length, axis and width (in its bar frame)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BarGeometry:
    """A bar part: length, and where its axis runs in the part frame (y, z); `turns`: the
    quarter turns about that axis that leave it looking the same (`ikeabot.sim.turns`)."""

    length: float = 0.400
    axis_offset: tuple[float, float] = (0.025, 0.025)
    width: float = 0.050
    turns: tuple[int, ...] = (0, 1, 2, 3)

    def turned(self, k: int) -> np.ndarray:
        """The bar frame turned `k` quarter turns about its axis (4x4, in the bar frame)."""
        c, s = round(math.cos(k * math.pi / 2)), round(math.sin(k * math.pi / 2))
        y, z = self.axis_offset
        R = np.array([[1, 0, 0], [0, c, -s], [0, s, c]], float)
        T = np.eye(4)
        T[:3, :3] = R
        T[:3, 3] = np.array([0.0, y, z]) - R @ np.array([0.0, y, z])
        return T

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
