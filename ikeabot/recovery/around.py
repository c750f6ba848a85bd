"""Work spots around robots that broke down: a broken robot is a permanent obstacle.

A robot that broke down never moves again, so waiting for it (the navigation's patience, the
dispatcher's retries, a re-plan that schedules the same step from the same spot) cannot
help: where its outline blocks the spot a step works from, the step works from another one,
found by `ikeabot.demo.approach.clear_stance` (turned approaches, then the base further back or
its heading off the approach). None: `Blocked`, and the run's verdict names the broken robot.

`ScrewAround` and `PlaceAround` are `ScrewIn` and `Place` working from the stance so found
(the search is not theirs: they only say where they stand and what the arm must reach);
`GiverTurn` turns a hand-off's giver in place so that the taker spot moves off a broken
robot; `for_good` marks a navigation that gave up on a broken robot as blocked for good.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.demo.approach import (
    BLOCKED_FOR_GOOD,
    MARGIN,
    QUARTERS,
    TURNS,
    Blocked,
    Stance,
    clear_of,
    clear_stance,
    first_config,
)
from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import JointMove, Phase, Skill, SkillFailure, arm_mask
from ikeabot.sim.skills.manipulation import PLACE_REACH, Place, base_pose_for
from ikeabot.sim.skills.navigate import footprint, outlines_clear, place_outline, robots_blocking
from ikeabot.sim.skills.recover import PathCheck, base_clear
from ikeabot.sim.skills.screw import ScrewIn
from ikeabot.transforms import inv

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.skills.base import PhaseFactory
    from ikeabot.sim.world import World

__all__ = [
    "BLOCKED_FOR_GOOD",
    "Blocked",
    "GiverTurn",
    "PlaceAround",
    "ScrewAround",
    "TURNS",
    "clear_of",
    "for_good",
    "screw_stance",
]

Pose = tuple[float, float, float]


#: Words of a failure to reach a grasp or a target with the arm.
OUT_OF_REACH = ("cannot reach", "out of reach")
#: A robot whose outline comes this close (m) to a broken robot's stands against it: the
#: navigation stopped it there (its margin is `MARGIN`).
AGAINST = MARGIN + 0.03


def for_good(
    message: str,
    broken: Collection[str],
    world: World | None = None,
    robots: Sequence[SimRobot] = (),
) -> str:
    """A failure message that names broken robots as in the way (the navigation gave up on
    them) says they block it for good: they will never move. So does a failure to reach
    (`OUT_OF_REACH`) of a step one of whose `robots` stands against a broken robot (a
    team step's robot the navigation stopped short of its stance: every retry stops there)."""
    if BLOCKED_FOR_GOOD in message:
        return message
    who = list(robots_blocking(message, sorted(broken)))
    if not who and world is not None and any(w in message for w in OUT_OF_REACH):
        stuck = [b for b in sorted(broken) if b in world.robots]
        who = [
            b
            for b in stuck
            if any(
                not clear_of(world, r, [world.robots[b]], r.base_pose(), 0.0, AGAINST)
                for r in robots
                if r.name != b
            )
        ]
        if who:
            return (
                f"{message} (it stands against {', '.join(who)}, broken down: {BLOCKED_FOR_GOOD})"
            )
    if not who:
        return message
    return f"{message} ({', '.join(who)} broke down: {BLOCKED_FOR_GOOD})"


def screw_stance(world: World, skill: ScrewIn, broken: Sequence[SimRobot]) -> Stance:
    """A stance clear of the broken robots from which `skill` can ring and spin its bar."""
    assert skill.approach is not None
    keep = skill.approach

    def base_for(a: np.ndarray) -> Pose:
        skill.approach = a
        try:
            return ScrewIn.base_goal(skill, world)
        finally:
            skill.approach = keep

    def targets_for(a: np.ndarray) -> list[IkTarget]:
        return [ScrewIn.ring_target(skill, world, back, a) for back in (0.08, 0.0)]

    return clear_stance(
        world,
        skill.robot,
        broken,
        keep,
        base_for,
        targets_for,
        near=skill.part,
        what=f"screw: {skill.part}",
    )


class ScrewAround(ScrewIn):
    """`ScrewIn` from a stance clear of the robots that broke down (chosen as it starts, from
    where they stand then); with none broken, exactly `ScrewIn`."""

    def __init__(self, *args, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.broken = tuple(broken)
        self.around: Stance | None = None

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        if self.broken and self.approach is not None:
            self.around = screw_stance(world, self, self.broken)
            self.approach = self.around.approach
        phases = super().plan(world)
        if self.around is None or self.around.usual:
            return phases
        # the arm goes to the ring's pre-pose on the branch it reaches the ring on from there
        return [(n, self._ring_pre if n == "ring_pre" else f) for n, f in phases]

    def _ring_pre(self, world: World) -> Phase:
        r = self.robot
        q = first_config(r, [self.ring_target(world, 0.08), self.ring_target(world, 0.0)])
        if q is None:
            raise SkillFailure(f"screw: {r.name} cannot reach the ring round {self.part}")
        return JointMove(r, q, arm_mask(), speed=1.0, name="ring_pre")

    def base_goal(self, world: World) -> Pose:
        if self.around is None or self.around.usual:
            return super().base_goal(world)
        return self.around.base

    def ring_target(self, world: World, back: float, a: np.ndarray | None = None) -> IkTarget:
        # from a stance whose heading is off the approach, the tool still comes in along it
        if a is None and self.around is not None and not self.around.usual:
            a = self.around.approach
        return super().ring_target(world, back, a)

    def turned(self) -> str:
        """How the spot was changed ('' when it was not)."""
        return _turned_text(self, f"screw of {self.part}")


def _turned_text(skill: ScrewAround | PlaceAround, what: str) -> str:
    if skill.around is None or skill.around.usual:
        return ""
    names = ", ".join(b.name for b in skill.broken)
    return f"{what} from {skill.around.describe()}, clear of {names} (broken down)"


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
        self.around: Stance | None = None

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        if self.broken and r.holding == self.part and r.grasp is not None:
            T_tcp = self.leg_target(world) @ inv(r.grasp.T_tcp_part)
            self.around = clear_stance(
                world,
                r,
                self.broken,
                T_tcp[:3, 2],
                lambda a: _place_pose(world, self, a)[0],
                lambda a: [_place_pose(world, self, a)[1]],
                near=self.base_part,
                what=f"place: {self.part}",
                turns=QUARTERS,
                stretch=(),  # `Place` stands at its own distance, facing the hole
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
        paths: PathCheck | None = None
        for t in TURNS[1:]:
            if t > math.pi / 2 + 1e-9:
                break
            for turn in (t, -t):
                at = self.taker_at(world, turn)
                if not clear_of(world, self.taker, self.broken, at, 0.25):
                    continue
                if not base_clear(world, self.taker, at) or not self._sweep_clear(world, turn):
                    continue
                paths = paths or PathCheck(world, self.taker)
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
