"""The calls the skills make into the fault model (one per injection point)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from ikeabot.sim.world import World


def seen_target(world: World, robot: str, part: str, target: np.ndarray) -> np.ndarray:
    """Where `robot` perceives the pose `target` (in the base part's frame) it puts `part`
    at: the pose itself, unless perception noise or an off-hole placement is injected."""
    inj = world.faults
    return target if inj is None else inj.seen(robot, part, target)
