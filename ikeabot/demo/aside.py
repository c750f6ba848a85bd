"""Idle robots out of the way: the waiting-spot rule the executor applies to robots at rest.

The running steps claim space (`Drive`): each base drive's way (the rest of its coarse path
and its straight final approach, `navigate.drive_poses`), and each stance a step will still
drive to and work at (a skill's ``stances_ahead()``: a panel's fasteners, `Fasten`), with its
final approach. A robot with nothing to do waits at a spot off every claim. A robot at rest
whose waiting spot lies in a claim, or which stands in a final approach or on a stance ahead
while its own drive to its spot is held up (by a robot at work: the two would wait for each
other), is sent aside (`aside_spot`: the nearest free spot off every claim and every other
robot's spot, whose final approach no robot stands in and to which the path search finds a
way) and stays there while the robot whose claim sent it works: it neither drives into a
working robot (its path is planned round the robots standing) nor stands for good in a
final approach or on a stance.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.navigate import (
    BASE_HALF,
    astar,
    drive_poses,
    occupancy,
    outlines_clear,
    place_outline,
    robots_in_the_way,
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
#: How often (s, simulated) the claims are looked at again.
ASIDE_CHECK = 0.5
#: A stance's final approach (m): the navigation's stand-off.
STANDOFF = 0.15


@dataclass(frozen=True)
class Drive:
    """Space a running step claims: the step's handle, the robot, the base poses still ahead.
    ``stance``: a stance the robot will drive to and work at later (and its final approach),
    not the drive it is on now: all of it counts, wherever the robot is now."""

    handle: int
    robot: str
    poses: tuple[Spot, ...]
    stance: bool = False


def stance_poses(stance: Spot, step: float = 0.05) -> tuple[Spot, ...]:
    """The base poses of the final approach to `stance` (`STANDOFF` back along its heading)."""
    x, y, yaw = stance
    n = int(math.ceil(STANDOFF / step))
    back = [STANDOFF * (1 - i / n) for i in range(n + 1)]
    return tuple((x - b * math.cos(yaw), y - b * math.sin(yaw), yaw) for b in back)


def _stances(skill: Skill) -> dict[str, list[Spot]]:
    """The stances `skill` (or the one of a chain that runs now) will still work at."""
    ahead = getattr(skill, "stances_ahead", None)
    if callable(ahead):
        return ahead()
    subs, k = getattr(skill, "skills", None), getattr(skill, "_k", None)
    if isinstance(subs, list) and isinstance(k, int) and 0 <= k < len(subs):
        return _stances(subs[k])
    return {}


def drives(active: Mapping[int, Skill]) -> list[Drive]:
    """The space the running steps (handle -> skill) claim: their base drives, where they
    still go, and the stances they will still work at (`Drive.stance`)."""
    out = []
    for h, skill in active.items():
        for name, poses in drive_poses(skill.phase).items():
            if poses:
                out.append(Drive(h, name, tuple(poses)))
        for name, stances in _stances(skill).items():
            out += [Drive(h, name, stance_poses(s), stance=True) for s in stances]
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
    standing at `at`, which the drive's path was planned round. A stance ahead
    (`Drive.stance`) counts whole either way: no path was planned round anything yet."""
    mine = place_outline(BASE, at)
    out = []
    for d in ways:
        if d.robot == robot.name:
            continue
        ahead = list(d.poses)
        if not d.stance:
            here = world.robots[d.robot].base_pose()[:2]  # type: ignore[attr-defined]
            ahead = [q for q in ahead if math.dist(q[:2], here) > LEAVING]
            if final_only:
                ahead = [q for q in ahead if math.dist(q[:2], d.poses[-1][:2]) <= FINAL]
        if any(not outlines_clear(mine, place_outline(BASE, q), margin) for q in ahead):
            out.append(d)
    return out


def in_claim(world: World, robot: SimRobot, spot: Spot, ways: Iterable[Drive]) -> bool:
    """Whether `robot` waiting at `spot` would be in a claim of `ways` (standing there
    already: only final approaches and stances count, `blocking`)."""
    x, y, _ = robot.base_pose()
    there = math.hypot(x - spot[0], y - spot[1]) < 0.15
    return bool(blocking(world, robot, spot, ways, final_only=there))


def held_up(going: Skill | None) -> bool:
    """Whether a robot's drive to its waiting spot (`going`) is held up: its path search
    waits (a robot in the way of its final approach, or no path now)."""
    phase = None if going is None else going.phase
    return bool(getattr(phase, "blocked", ""))


def aside_spot(
    world: World, robot: SimRobot, ways: list[Drive], taken: Iterable[Spot]
) -> Spot | None:
    """The nearest spot (on rings round where the robot stands, at its heading) that is free
    of the world's obstacles and other robots, off every claim in `ways`, `SPOT_GAP` from
    the spots in `taken` (other robots' waiting spots), and reachable: no robot stands in
    its final approach and the path search finds a way there; None if there is none."""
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
            if reachable(world, robot, spot, grid):
                return spot
    return None


def reachable(world: World, robot: SimRobot, spot: Spot, grid=None) -> bool:
    """Whether `robot` can drive to `spot` now: no other robot stands in its final approach
    (the navigation would wait for it) and the path search finds a way to its stand-off."""
    approach = stance_poses(spot)
    if robots_in_the_way(world, robot, approach):
        return False
    grid = occupancy(world, robot) if grid is None else grid
    try:
        astar(grid, np.asarray(robot.base_pose()[:2], float), np.array(approach[0][:2]))
    except SkillFailure:  # no way there
        return False
    return True


@dataclass
class Asides:
    """The aside rule as the executor applies it, with its timer: the claims are looked at
    every `ASIDE_CHECK` s; a robot sent aside keeps its spot aside while a robot whose claim
    sent it has claims left (and no new claim takes that spot)."""

    checked: float = -math.inf
    ways: list[Drive] = field(default_factory=list)
    #: robot -> (its spot aside, the robots whose claims sent it there)
    kept: dict[str, tuple[Spot, frozenset[str]]] = field(default_factory=dict)

    def forget(self, robots: Iterable[str]) -> None:
        """These robots start a step: they are no longer at rest."""
        for r in robots:
            self.kept.pop(r, None)

    def spot(
        self,
        world: World,
        name: str,
        robot: SimRobot,
        spot: Spot,
        active: Mapping[int, Skill],
        parking: Mapping[str, Skill],
    ) -> Spot:
        """The waiting spot of robot `name` (at rest, its usual spot `spot`, driving there
        with `parking[name]` if it is) off the claims of the running steps (`active`): its
        spot when that is in no claim, else one aside (module docstring)."""
        now = world.time
        if now - self.checked >= ASIDE_CHECK:
            self.checked, self.ways = now, drives(active)
        kept = self.kept.get(name)
        if kept is not None:
            if self.checked != now:
                return kept[0]
            if kept[1] & {d.robot for d in self.ways} and not in_claim(
                world, robot, kept[0], self.ways
            ):
                return kept[0]
            del self.kept[name]  # its claims ended, or a new one takes its spot aside
        if self.checked != now or not self.ways:
            return spot
        here = tuple(float(v) for v in robot.base_pose())
        there = math.hypot(here[0] - spot[0], here[1] - spot[1]) < 0.15
        cause = blocking(world, robot, spot, self.ways, final_only=there)
        if not cause and not there and held_up(parking.get(name)):
            # in a final approach or on a stance, and its own drive off it waits: a robot
            # at work may be what it waits for, and that robot waits for it
            cause = blocking(world, robot, here, self.ways, final_only=True)  # type: ignore[arg-type]
        if not cause:
            return spot
        taken = [a[0] for n, a in self.kept.items() if n != name]
        taken += [sk.goal for n, sk in parking.items() if n != name and hasattr(sk, "goal")]
        new = aside_spot(world, robot, self.ways, taken)
        if new is None:
            return spot
        self.kept[name] = (new, frozenset(d.robot for d in cause))
        return new
