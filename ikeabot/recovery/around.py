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

`ScrewAround` and `PlaceAround` are `ScrewIn` and `Place` choosing their approach so;
`GiverTurn` turns a hand-off's giver in place so that the taker spot moves off a broken
robot; `for_good` marks a navigation that gave up on a broken robot as blocked for good.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import Skill, SkillFailure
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
    why = {"base on a fixture or part": 0, "no path": 0, "out of reach": 0}
    clear = 0
    for t in turns:
        for turn in (t, -t) if 0.0 < t < math.pi else (t,):
            a = _turned(a0, turn)
            base = base_for(a)
            if not clear_of(world, robot, broken, base):
                continue
            clear += 1
            if turn != 0.0:  # the layout's own spot is known to fit the fixtures
                if not base_clear(world, robot, base, near=near):
                    why["base on a fixture or part"] += 1
                    continue
                paths = paths or _Paths(world, robot)
                if not paths.ok(base, FINAL):
                    why["no path"] += 1
                    continue
            if all(_reaches(robot, base, tgt) for tgt in targets_for(a)):
                return Around(a, turn)
            why["out of reach"] += 1
    names = ", ".join(b.name for b in broken)
    reasons = ", ".join(f"{n} {k}" for k, n in why.items() if n)
    raise Blocked(
        f"{what}: {names} (broken down) {BLOCKED_FOR_GOOD}: no spot to work from "
        f"({sum(1 if t in (0.0, math.pi) else 2 for t in turns)} approaches tried, "
        f"{clear} clear of {names}{': ' + reasons if reasons else ''})"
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


def _boxes(world: World, skip: Collection[str]) -> list[np.ndarray]:
    """The static boxes and the parts (but `skip`) seen from above, as outlines."""
    import pybullet as pb

    bodies = [world.parts[n].body for n in world.parts if n not in skip]
    bodies += [b for n, b in world.statics.items() if n != "floor"]
    out = []
    for body in bodies:
        lo, hi = pb.getAABB(body, physicsClientId=world.client)
        out.append(np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]))
    return out


class GiverTurn(Skill):
    """Before a hand-off whose taker spot a broken robot blocks: the giver turns in place,
    holding the part, by the least turn (`TURNS`, up to 90 deg either way) that moves the
    taker spot (face to face, `HandOff.taker_base`) clear of the broken robots, of the
    fixtures and the parts, with a path to it; the hand-off is then planned from there.
    Nothing to do when the spot is clear; `Blocked` when no turn is."""

    name = "giver_turn"

    def __init__(self, giver: SimRobot, taker: SimRobot, broken: Sequence[SimRobot]) -> None:
        super().__init__([giver])
        self.giver, self.taker, self.broken = giver, taker, tuple(broken)
        self.turn = 0.0

    def taker_at(self, world: World, turn: float) -> Pose:
        """Where the taker stands if the giver turns by `turn` about its base centre."""
        from ikeabot.sim.skills.manipulation import HandOff

        x, y, yaw = self.giver.base_pose()
        tx, ty, tyaw = HandOff.taker_base(world, self.giver)
        c, s = math.cos(turn), math.sin(turn)
        dx, dy = tx - x, ty - y
        return (x + c * dx - s * dy, y + s * dx + c * dy, tyaw + turn)

    def _sweep_clear(self, world: World, turn: float) -> bool:
        """The giver's outline (the part it holds too) keeps clear while it turns."""
        x, y, yaw = self.giver.base_pose()
        mine = footprint(world, self.giver)
        others = [place_outline(footprint(world, b), b.base_pose()) for b in self.broken]  # type: ignore[arg-type]
        here = place_outline(mine, (x, y, yaw))
        # what it stands clear of now (a staged part within reach of the station may not be)
        boxes = [
            b for b in _boxes(world, {self.giver.holding or ""}) if outlines_clear(here, b, 0.0)
        ]
        for s in np.linspace(0.0, 1.0, 7)[1:]:
            at = place_outline(mine, (x, y, yaw + s * turn))
            if not all(outlines_clear(at, o, MARGIN) for o in others):
                return False
            if not all(outlines_clear(at, b, 0.0) for b in boxes):
                return False
        return True

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        from ikeabot.sim.skills.navigate import BaseMove

        if not self.broken or clear_of(
            world, self.taker, self.broken, self.taker_at(world, 0.0), 0.25
        ):
            return []
        paths: _Paths | None = None
        for t in TURNS[1:]:
            if t > math.pi / 2 + 1e-9:
                break
            for turn in (t, -t):
                at = self.taker_at(world, turn)
                if not clear_of(world, self.taker, self.broken, at, 0.25):
                    continue
                if not base_clear(world, self.taker, at) or not self._sweep_clear(world, turn):
                    continue
                paths = paths or _Paths(world, self.taker)
                if not paths.ok(at, 0.25):
                    continue
                self.turn = turn
                x, y, yaw = self.giver.base_pose()
                goal = (x, y, yaw + turn)
                return [
                    (
                        "giver_turn",
                        lambda w, goal=goal: BaseMove(
                            self.giver, goal, 0.1, 0.3, tol=0.002, name="giver_turn"
                        ),
                    )
                ]
        names = ", ".join(b.name for b in self.broken)
        raise Blocked(
            f"hand_off: {names} (broken down) {BLOCKED_FOR_GOOD}: the taker spot is taken and "
            f"no turn of {self.giver.name} up to 90 deg frees one"
        )

    def turned(self) -> str:
        """How the hand-off spot was changed ('' when it was not)."""
        if self.turn == 0.0:
            return ""
        names = ", ".join(b.name for b in self.broken)
        return (
            f"hand-off with {self.giver.name} turned {math.degrees(self.turn):+.0f} deg, "
            f"the taker spot clear of {names} (broken down)"
        )
