"""How high a youBot's hand reaches level, and the carried parts that go on higher.

Two robots carry a panel lying flat with their grippers level (`CarryPlace`); a flat panel
whose blueprint pose puts it above the highest point a level hand reaches cannot be set down
on its holes, whatever the cell. `level_reach_height()` is that height, from the youBot model
(`ikeabot.sim.skills.reach.highest_level`: the skills' level-hand IK at its best reach);
`check_carried_heights` stops such a kit before simulation (exit 3), naming the part, its
height and the reach.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import box_of, cannot_build
from ikeabot.sim.skills.reach import highest_level_of


def level_reach_height() -> float:
    """The highest the youBot's TCP gets above the floor with the gripper's approach axis
    level (m), the base standing where it likes (`highest_level`; computed once)."""
    return highest_level_of()


def carried_height(bp: Blueprint, part: str, root_pose: np.ndarray) -> float:
    """The world height (m) of a part's box centre at its blueprint pose, the base part lying
    at `root_pose`: where the hands hold a flat panel carried onto its holes."""
    _, centre = box_of(bp, part)
    return float((root_pose @ bp.parts[part][1] @ np.array([*centre, 1.0]))[2])


def lies_flat(bp: Blueprint, part: str, root_pose: np.ndarray) -> bool:
    """Whether the part's thinnest side is vertical at its blueprint pose (a panel carried
    flat, held level at two opposite edges; a standing panel is held by its upright edges,
    at a height the carry chooses)."""
    half, _ = box_of(bp, part)
    R = (root_pose @ bp.parts[part][1])[:3, :3]
    return bool(abs(R[2, int(np.argmin(half))]) > 0.99)


def check_carried_heights(
    bp: Blueprint, parts: Iterable[str], root_pose: np.ndarray, platform_height: float
) -> None:
    """A BackendError (exit 3) for the first of `parts` (team-carried) that lies flat and goes
    on higher than a level hand reaches."""
    parts = sorted(p for p in parts if lies_flat(bp, p, root_pose))
    if not parts:
        return
    reach = level_reach_height()
    for part in parts:
        z = carried_height(bp, part, root_pose)
        if z > reach:
            raise cannot_build(
                f"two robots carry it flat with their hands level and set it down {z:.2f} m "
                f"above the floor (the base part lying on the cell's {platform_height:.2f} m "
                f"platform); the youBot's hand reaches {reach:.2f} m up level",
                f"part `{part}`",
            )
