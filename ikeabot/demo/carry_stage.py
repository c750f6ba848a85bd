"""Where a part two robots carry waits: on a stand beyond the base part's free end.

A carried part (`Blueprint.carried`, a panel one arm cannot lift) is staged as it will lie
on the base part, turned as it ends up, moved (along the cell's x and +y axes) beyond the
robots that work at the base part's free end and out of their lanes, and lifted a little
above its final height: the two robots take it at the edges across the way it travels, lift
it off, drive straight to the base part and lower it onto its holes
(`ikeabot.sim.skills.carry`). The stand is narrower
than the panel, so its edges overhang for the grippers. All from the blueprint poses and the
youBot's footprint and reach, no per-kit numbers.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import PartModel
from ikeabot.transforms import trans

#: The panel rests this high above its final height on its stand (m).
STAND_CLEARANCE = 0.01
#: How far the panel overhangs its stand at each side across the travel (m): room for the
#: fingers; along the travel the stand is `STAND_DEPTH` deep (the robots stand beside it).
OVERHANG = 0.1
STAND_DEPTH = 0.2
#: Gaps (m) between the robots working at the base part's free end and the stand, and
#: between two stands.
STAND_GAP = 0.1
#: The navigation keeps this much more than its hand's reach clear around a robot holding a
#: part (`ikeabot.sim.skills.navigate.occupancy`: the hand's distance + 3 cm + 5 cm margin).
HAND_CLEARANCE = 0.08

Box = tuple[str, tuple[float, float, float], tuple[float, float, float]]


@dataclass(frozen=True)
class Staged:
    """The carried parts' start poses (world poses of their kit frames) and their stands."""

    poses: dict[str, np.ndarray]
    stands: tuple[Box, ...]


def _world_box(T: np.ndarray, model: PartModel) -> tuple[np.ndarray, np.ndarray]:
    """The world axis-aligned bounds (low, high) of the part's box at pose `T`."""
    corners = np.array(
        [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float
    ) * np.asarray(model.half_extents) + np.asarray(model.centre)
    pts = corners @ T[:3, :3].T + T[:3, 3]
    return pts.min(axis=0), pts.max(axis=0)


def stage_carried(
    bp: Blueprint,
    models: Mapping[str, PartModel],
    carried: Iterable[str],
    root_pose: np.ndarray,
    x_edge: float,
    side_y: float,
    robot_width: float,
    reach: float,
) -> Staged:
    """Stands for the `carried` parts, the first beyond the room a robot needs to work at
    the base part's free end (its platform edge at `x_edge`; the robot stands `reach` beyond
    the holes there and, holding a part, the navigation keeps as much again clear around
    it), each part as it lies at its blueprint pose; moved towards +y until it is clear of
    the lanes of the robots working at the free end (the base part's sides at y = +-`side_y`
    and a robot's width), away from the delivery lane at -y."""
    poses: dict[str, np.ndarray] = {}
    stands: list[Box] = []
    x = x_edge + 2 * reach + HAND_CLEARANCE + STAND_GAP
    for part in sorted(carried):
        final = root_pose @ bp.parts[part][1]
        lo, hi = _world_box(final, models[part])
        half = (hi - lo) / 2
        stand_half = np.array([min(STAND_DEPTH / 2, half[0]), max(half[1] - OVERHANG, 0.05)])
        cx = x + half[0]
        cy = max(float(lo[1] + half[1]), side_y + robot_width + STAND_GAP + half[1])
        top = float(lo[2]) + STAND_CLEARANCE
        shift = trans(cx - float(lo[0] + half[0]), cy - float(lo[1] + half[1]), STAND_CLEARANCE)
        poses[part] = shift @ final
        stands.append(
            (
                f"stand_{part}",
                (cx, cy, top / 2),
                (float(stand_half[0]), float(stand_half[1]), top / 2),
            )
        )
        x = cx + half[0] + STAND_GAP
    return Staged(poses, tuple(stands))
