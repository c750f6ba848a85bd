"""Idle robots out of the way: the waiting-spot rule the executor applies to robots at rest.

A robot with nothing to do waits at a spot off every driving robot's way (`Drive`: the rest
of its coarse path and its straight final approach, `navigate.drive_poses`). A robot at rest
whose waiting spot lies in such a way is sent aside (`aside_spot`: the nearest free spot
off every drive and every other robot's spot) and stays there while the robot whose drive
sent it drives: it neither drives into a working robot (its path to a spot off the ways is
planned round the robots standing) nor stands for good in a final approach.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.sim.skills.navigate import (
    BASE_HALF,
    drive_poses,
    occupancy,
    outlines_clear,
    place_outline,
)

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.skills.base import Skill
    from ikeabot.sim.world import World

Spot = tuple[float, float, float]

#: A youBot's base outline in its frame (counter-clockwise).
BASE = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * np.array(BASE_HALF)
#: How close (m) a robot at rest may come to the outline of a robot on its drive.
CLEARANCE = 0.06
#: Drive poses this near (m) the driving robot's base are where it leaves from.
LEAVING = 0.6
#: The last stretch (m) of a drive to its goal: the straight final approach and a margin.
FINAL = 0.4
#: Rings (m from where the robot stands) and directions the aside spot is searched on.
RINGS = (0.6, 0.9, 1.2, 1.6, 2.0, 2.5)
DIRECTIONS = 16
#: How far apart (m) two robots' waiting spots keep their centres.
SPOT_GAP = 0.75


@dataclass(frozen=True)
class Drive:
    """A running step's base drive: the step's handle, the robot, the poses still ahead."""

    handle: int
    robot: str
    poses: tuple[Spot, ...]


def drives(active: Mapping[int, Skill]) -> list[Drive]:
    """The base drives of the running steps (handle -> skill), where they still go."""
    out = []
    for h, skill in active.items():
        for name, poses in drive_poses(skill.phase).items():
            if poses:
                out.append(Drive(h, name, tuple(poses)))
    return out


def blocking(
    world: World,
    robot: SimRobot,
    at: Spot,
    ways: Iterable[Drive],
    margin: float = CLEARANCE,
    final_only: bool = False,
) -> list[Drive]:
    """The drives that `robot` standing at `at` would be in the way of: its base within
    `margin` of the driving robot's base at one of the drive's poses (arms and loads pass
    above bases, as the path search has it: a taker waiting face to face with the station is
    in no giver's way). Poses within `LEAVING` of where the driver stands do not count:
    it is leaving from there, and its path is planned round a robot standing beside it
    (sending that robot off then would drive it into the one leaving). With `final_only`
    only the drive's final approach counts (`FINAL` from its goal): for a robot already
    standing at `at`, which the drive's path was planned round."""
    mine = place_outline(BASE, at)
    out = []
    for d in ways:
        if d.robot == robot.name:
            continue
        here = world.robots[d.robot].base_pose()[:2]  # type: ignore[attr-defined]
        ahead = [q for q in d.poses if math.dist(q[:2], here) > LEAVING]
        if final_only:
            ahead = [q for q in ahead if math.dist(q[:2], d.poses[-1][:2]) <= FINAL]
        if any(not outlines_clear(mine, place_outline(BASE, q), margin) for q in ahead):
            out.append(d)
    return out


def aside_spot(
    world: World, robot: SimRobot, ways: list[Drive], taken: Iterable[Spot]
) -> Spot | None:
    """The nearest spot (on rings round where the robot stands, at its heading) that is free
    of the world's obstacles and other robots, off every drive in `ways`, and `SPOT_GAP`
    from the spots in `taken` (other robots' waiting spots); None if there is none."""
    x, y, yaw = (float(v) for v in robot.base_pose())
    grid = occupancy(world, robot)
    taken = list(taken)
    for r in RINGS:
        for k in range(DIRECTIONS):
            a = 2 * math.pi * k / DIRECTIONS
            spot = (x + r * math.cos(a), y + r * math.sin(a), yaw)
            if grid.occ[grid.cell(np.array(spot[:2]))]:
                continue
            if any(math.dist(spot[:2], t[:2]) < SPOT_GAP for t in taken):
                continue
            if blocking(world, robot, spot, ways, 2 * CLEARANCE):
                continue
            return spot
    return None
