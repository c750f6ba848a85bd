"""How a bar-like part lies, read from its observed pose: lying, standing or leaning.

The pick-up of a part that fell is chosen from this (ikeabot/sim/skills/recover.py): a bar
lying on the floor is taken top-down, one standing on an end (or leaning steeply) from the
side. General for any bar: its long axis is the part's x axis (ikeabot/sim/bar.py).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ikeabot.sim.world import World

#: A bar whose axis rises less than this (deg) lies; more than STANDING_DEG, it stands.
LYING_DEG = 30.0
STANDING_DEG = 60.0


@dataclass(frozen=True)
class Stance:
    """`kind`: lying | leaning | standing; `elevation_deg`: of the long axis above the floor
    plane; `end_up`: the part's x = 0 end (a leg's hole end) is the higher one."""

    kind: str
    elevation_deg: float
    end_up: bool

    def text(self) -> str:
        return f"{self.kind} (axis {self.elevation_deg:.0f} deg above the floor)"


def stance_of(world: World, part: str) -> Stance:
    """The stance of bar `part` as the world shows it now."""
    u = world.part_pose(part)[:3, 0]
    elev = math.degrees(math.asin(float(np.clip(abs(u[2]), 0.0, 1.0))))
    kind = "lying" if elev < LYING_DEG else "standing" if elev > STANDING_DEG else "leaning"
    return Stance(kind, elev, bool(u[2] < 0.0))
