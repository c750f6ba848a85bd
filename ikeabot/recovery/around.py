"""Work spots around robots that broke down: a broken robot is a permanent obstacle.

A robot that broke down never moves again, so waiting for it (the navigation's patience, the
dispatcher's retries, a re-plan that schedules the same step from the same spot) cannot
help: where its outline blocks the spot a step works from, the step works from another one.
`approach_around` turns the step's approach direction about the vertical in growing steps
(`TURNS`, either way) and takes the first whose base pose and straight final approach keep
clear of every broken robot's outline, whose base keeps clear of the fixtures and the parts
(the one worked on excepted), which the navigation has a path to, and from which the arm
reaches its target. None of them: `Blocked` (a `SkillFailure`) says so, and the run's
verdict names the broken robot. Nothing in it is particular to a kit or a spot.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.manipulation import PLACE_REACH, Place, base_pose_for
from ikeabot.sim.skills.navigate import (
    footprint,
    outlines_clear,
    place_outline,
    robots_blocking,
)
from ikeabot.sim.skills.recover import _Paths, _reaches, base_clear
from ikeabot.sim.skills.screw import ScrewIn
from ikeabot.transforms import inv

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.skills.base import PhaseFactory
    from ikeabot.sim.world import World

#: Turns (rad) of the approach about the vertical tried, in this order (each either way).
TURNS = tuple(math.radians(d) for d in (0, 15, 30, 45, 60, 75, 90, 120, 150, 180))
#: A bar is placed from one of four approaches (it is square: its grasp turns in quarters).
QUARTERS = (0.0, math.pi / 2, math.pi)
#: How close (m) the robot's outline may come to a broken robot's (the navigation's margin).
MARGIN = 0.04
#: The final approach checked: from this far (m) back along the heading to the base pose.
FINAL = 0.15
#: Words a step's failure carries when a broken robot blocks every spot it could work from.
BLOCKED_FOR_GOOD = "blocked for good"

Pose = tuple[float, float, float]


def for_good(message: str, broken: Collection[str]) -> str:
    """A failure message that names broken robots as in the way (the navigation gave up on
    them) says they block it for good: they will never move."""
    who = [r for r in robots_blocking(message, sorted(broken))]
    if not who or BLOCKED_FOR_GOOD in message:
        return message
    return f"{message} ({', '.join(who)} broke down: {BLOCKED_FOR_GOOD})"


class Blocked(SkillFailure):
    """No spot from which the step can work keeps clear of the robots that broke down."""


@dataclass(frozen=True)
class Around:
    """The approach chosen around broken robots, and by how much it was turned (rad)."""

    approach: np.ndarray
    turn: float


def _turned(a: np.ndarray, turn: float) -> np.ndarray:
    c, s = math.cos(turn), math.sin(turn)
    return np.array([c * a[0] - s * a[1], s * a[0] + c * a[1], 0.0])


def clear_of(
    world: World, robot: SimRobot, broken: Sequence[SimRobot], base: Pose, final: float = FINAL
) -> bool:
    """The robot's outline (as it is now: what it holds, its arm) at `base` and along the
    straight final approach to it keeps MARGIN from every broken robot's outline."""
    mine = footprint(world, robot)
    back = np.array([math.cos(base[2]), math.sin(base[2])])
    poses = [
        (base[0] - back[0] * s, base[1] - back[1] * s, base[2]) for s in np.linspace(final, 0.0, 6)
    ]
    for other in broken:
        theirs = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        if any(not outlines_clear(place_outline(mine, q), theirs, MARGIN) for q in poses):
            return False
    return True


def approach_around(
    world: World,
    robot: SimRobot,
    broken: Sequence[SimRobot],
    approach: np.ndarray,
    base_for: Callable[[np.ndarray], Pose],
    targets_for: Callable[[np.ndarray], Sequence[IkTarget]],
    near: str,
    what: str,
    turns: Sequence[float] = TURNS,
) -> Around:
    """The first turn of `approach` (TURNS) from which `robot` can do its work with the
    `broken` robots where they stand; `Blocked` when none is left.

    `base_for(a)` is the base pose the step takes for approach `a`, `targets_for(a)` the arm
    targets it must reach from there, `near` the part worked on (the base may come close to
    it), `what` the work (for the message)."""
    a0 = np.array([approach[0], approach[1], 0.0], float)
    if not broken or np.linalg.norm(a0) < 1e-6:  # nothing in the way, or from straight above
        return Around(np.asarray(approach, float), 0.0)
    a0 /= np.linalg.norm(a0)
    paths: _Paths | None = None
    tried = 0
    for t in turns:
        for turn in (t, -t) if 0.0 < t < math.pi else (t,):
            a = _turned(a0, turn)
            base = base_for(a)
            if not clear_of(world, robot, broken, base):
                continue
            tried += 1
            if turn != 0.0:  # the layout's own spot is known to fit the fixtures
                if not base_clear(world, robot, base, near=near):
                    continue
                paths = paths or _Paths(world, robot)
                if not paths.ok(base, FINAL):
                    continue
            if all(_reaches(robot, base, tgt) for tgt in targets_for(a)):
                return Around(a, turn)
    names = ", ".join(b.name for b in broken)
    raise Blocked(
        f"{what}: {names} (broken down) {BLOCKED_FOR_GOOD}: no spot to work from "
        f"({sum(1 if t in (0.0, math.pi) else 2 for t in turns)} approaches tried, "
        f"{tried} clear of {names}, none reachable)"
    )


def screw_around(world: World, skill: ScrewIn, broken: Sequence[SimRobot]) -> Around:
    """Set the screw skill's approach to one clear of the broken robots (before it starts)."""
    assert skill.approach is not None
    keep = skill.approach

    def base_for(a: np.ndarray) -> Pose:
        skill.approach = a
        try:
            return skill.base_goal(world)
        finally:
            skill.approach = keep

    def targets_for(a: np.ndarray) -> list[IkTarget]:
        return [skill.ring_target(world, back, a) for back in (0.08, 0.0)]

    found = approach_around(
        world,
        skill.robot,
        broken,
        keep,
        base_for,
        targets_for,
        near=skill.part,
        what=f"screw: {skill.part}",
    )
    skill.approach = found.approach
    return found


class ScrewAround(ScrewIn):
    """`ScrewIn` from a spot clear of the robots that broke down (chosen as it starts, from
    where they stand then); with none broken, exactly `ScrewIn`."""

    def __init__(self, *args, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.broken = tuple(broken)
        self.around: Around | None = None

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        if self.broken and self.approach is not None:
            self.around = screw_around(world, self, self.broken)
        return super().plan(world)

    def turned(self) -> str:
        """How the spot was changed ('' when it was not)."""
        return _turned_text(self, f"screw of {self.part}")


def _turned_text(skill: ScrewAround | PlaceAround, what: str) -> str:
    if skill.around is None or skill.around.turn == 0.0:
        return ""
    names = ", ".join(b.name for b in skill.broken)
    return (
        f"{what} from an approach turned {math.degrees(skill.around.turn):+.0f} deg, "
        f"clear of {names} (broken down)"
    )


def _place_pose(world: World, skill: Place, a: np.ndarray) -> tuple[Pose, IkTarget]:
    """The base pose and the insert target of `skill` placing from (about) approach `a`."""
    keep = skill.hint
    skill.hint = a
    try:
        T_tcp = skill.leg_target(world) @ inv(skill.robot.grasp.T_tcp_part)  # type: ignore[union-attr]
    finally:
        skill.hint = keep
    ax = T_tcp[:3, 2]
    tgt = IkTarget(T_tcp[:3, 3], ax, T_tcp[:3, 0], roll_symmetric=False, roll_weight=1.0)
    return base_pose_for(T_tcp[:3, 3], ax, PLACE_REACH), tgt


class PlaceAround(Place):
    """`Place` from the first of its four approaches whose spot keeps clear of the robots that
    broke down (chosen as it starts); with none broken, exactly `Place`."""

    def __init__(self, *args, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.broken = tuple(broken)
        self.around: Around | None = None

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        if self.broken and r.holding == self.part and r.grasp is not None:
            T_tcp = self.leg_target(world) @ inv(r.grasp.T_tcp_part)
            self.around = approach_around(
                world,
                r,
                self.broken,
                T_tcp[:3, 2],
                lambda a: _place_pose(world, self, a)[0],
                lambda a: [_place_pose(world, self, a)[1]],
                near=self.base_part,
                what=f"place: {self.part}",
                turns=QUARTERS,
            )
            self.hint = self.around.approach
        return super().plan(world)

    def turned(self) -> str:
        """How the spot was changed ('' when it was not)."""
        return _turned_text(self, f"place of {self.part}")
