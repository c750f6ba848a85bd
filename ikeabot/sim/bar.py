"""A bar-like part as the skills see it: its length, axis and width (in its bar frame)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class BarGeometry:
    """A bar part: length, and where its axis runs in the part frame (y, z)."""

    length: float = 0.400
    axis_offset: tuple[float, float] = (0.025, 0.025)
    width: float = 0.050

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
