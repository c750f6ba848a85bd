"""Stand: two robots carry a panel to a fixed pose over the floor and stand it there (the
floor build's `stand_<part>`: a bench's leg panel stood on its lower edge).

`CarryPlace` with the world as its frame and no holes: the panel is carried as it ends up
(standing, by its upright side edges), driven to its goal a stand-off above the floor,
corrected closed loop to it and lowered straight down until it is `release_gap` above its
goal. It is let go only when it is there (within `POS_TOL` / `TILT_TOL` of its goal) and
then rests on the floor by its own weight; nothing holds it but its footprint.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.carry import CarryPlace
from ikeabot.transforms import angle_between

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: How far (m) and how much (rad) the held panel may be off its goal when it is let go.
POS_TOL = 0.005
TILT_TOL = math.radians(3.0)
#: The panel is let go this far above the floor (m): it drops onto it, not pushed into it.
RELEASE_GAP = 0.002


class StandPlace(CarryPlace):
    """Two robots stand `part` at the world pose `goal_pose` (its lowest face on the floor)."""

    name = "stand_place"
    needs_pairs = False
    release_gap = RELEASE_GAP

    def __init__(
        self, robots: tuple[SimRobot, SimRobot], part: str, goal_pose: np.ndarray, **kw
    ) -> None:
        super().__init__(robots, part, "", goal_pose, (), **kw)

    def frame(self, world: World) -> np.ndarray:
        return np.eye(4)  # the goal is a world pose

    def direction(self) -> np.ndarray:
        return np.array([0.0, 0.0, -1.0])  # straight down onto the floor

    def set_down(self, world: World) -> None:
        T, goal = world.part_pose(self.part), self.goal(world)
        T_at = goal.copy()
        T_at[2, 3] += self.release_gap
        off = float(np.linalg.norm(T[:3, 3] - T_at[:3, 3]))
        tilt = angle_between(T[:3, :3], goal[:3, :3])
        if off > POS_TOL or tilt > TILT_TOL:
            raise SkillFailure(
                f"stand: {self.part} is {off * 1000:.1f} mm and {math.degrees(tilt):.1f} deg "
                f"off its pose on the floor (at most {POS_TOL * 1000:g} mm and "
                f"{math.degrees(TILT_TOL):g} deg)"
            )
