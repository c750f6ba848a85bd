"""Clear approaches: where a robot can stand to work on a spot when robots that broke down
stand in the way.

`Cell.approach` gives the direction a step comes in along at a spot, and the step's own
geometry the base pose for it (the tool or the gripper `reach` ahead on the base's heading).
A robot that broke down never moves again; where its outline blocks that stance, the step
works from another one. `clear_stance` tries, in this order:

1. the approach turned about the vertical in growing steps (`TURNS`, either way), the base at
   the usual distance and facing the work (the least change first);
2. then each of `STRETCH`: the same turns with the base further back (the arm stretched) or
   nearer, or its heading turned off the approach by a few tens of degrees (the arm swung to
   the side): a base that would stand on the platform or under the base part at the usual
   distance may stand clear of both further away, its arm reaching over the edge;

and takes the first stance whose base pose and straight final approach keep clear of every
broken robot's outline, whose base keeps clear of the fixtures and the parts (the one worked
on excepted), which the navigation has a path to, and from which the arm reaches every target.
None: `Blocked` (a `SkillFailure`) says so and why, and the run's verdict names the broken
robot. Nothing in it is particular to a kit, a spot or a seed.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import ARM_DOFS, IkOptions, solve_ik
from ikeabot.sim.skills.base import SkillFailure, ik_config
from ikeabot.sim.skills.navigate import footprint, outlines_clear, place_outline
from ikeabot.sim.skills.recover import PathCheck, base_clear

if TYPE_CHECKING:
    from ikeabot.kinematics.ik import IkTarget
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: Turns (rad) of the approach about the vertical tried, in this order (each either way).
TURNS = tuple(math.radians(d) for d in (0, 15, 30, 45, 60, 75, 90, 120, 150, 180))
#: A bar is placed from one of four approaches (it is square: its grasp turns in quarters).
QUARTERS = (0.0, math.pi / 2, math.pi)
#: Stances tried after the usual one, in this order: (metres further back along the approach,
#: heading turned off the approach in rad). The youBot's level hand reaches 0.46-0.64 m ahead
#: of the base centre at a screw's ring height; the usual screw stance is 0.48 m.
#: Each with every turn of `TURNS`.
STRETCH = tuple(
    (back, math.radians(skew))
    for back in (0.0, 0.06, 0.12, 0.16)
    for skew in (0, 20, -20, 40, -40, 60, -60)
    if (back, skew) != (0.0, 0)
)
#: A stretched or swung stance must also reach from this much (m) further back: the base
#: stops within a few cm of its goal, and an arm at full stretch has nothing to spare.
SLACK = 0.04
#: How close (m) the robot's outline may come to a broken robot's (the navigation's margin).
MARGIN = 0.04
#: The final approach checked: from this far (m) back along the heading to the base pose.
FINAL = 0.15
#: Words a step's failure carries when a broken robot blocks every spot it could work from.
BLOCKED_FOR_GOOD = "blocked for good"

Pose = tuple[float, float, float]


class Blocked(SkillFailure):
    """No spot from which the step can work keeps clear of the robots that broke down."""


@dataclass(frozen=True)
class Stance:
    """Where a step works from: the approach it comes in along, the base pose, and how both
    differ from the usual stance (turn of the approach, metres further back, heading off
    the approach; rad, m, rad)."""

    approach: np.ndarray
    base: Pose
    turn: float = 0.0
    back: float = 0.0
    skew: float = 0.0

    @property
    def usual(self) -> bool:
        """The stance the step takes with nobody in the way."""
        return self.turn == 0.0 and self.back == 0.0 and self.skew == 0.0

    def describe(self) -> str:
        """How it differs from the usual stance, in words ('' when it does not)."""
        out = []
        if self.turn:
            out.append(f"an approach turned {math.degrees(self.turn):+.0f} deg")
        if self.back:
            out.append(f"the base {self.back * 1000:+.0f} mm further back")
        if self.skew:
            out.append(f"its heading {math.degrees(self.skew):+.0f} deg off the approach")
        return ", ".join(out)


def turned(a: np.ndarray, turn: float) -> np.ndarray:
    """Horizontal direction `a` turned by `turn` (rad) about the vertical."""
    c, s = math.cos(turn), math.sin(turn)
    return np.array([c * a[0] - s * a[1], s * a[0] + c * a[1], 0.0])


def arm_axis(robot: SimRobot) -> float:
    """How far (m) ahead of the base centre the arm turns about the vertical (its first
    joint): a 5-axis arm comes in level only along a line through that axis."""
    d = robot.model.dims
    return float(d.arm_mount_xyz[0] + d.arm_joints[0].xyz[0])


def moved(base: Pose, a: np.ndarray, back: float, skew: float, axis: float) -> Pose:
    """A base pose `back` metres further back along approach `a`, its heading turned by
    `skew`, the arm's vertical axis (`axis` m ahead of the base centre) kept on the approach
    line through the work (the arm swung the other way to keep its tool on it)."""
    h0 = np.array([math.cos(base[2]), math.sin(base[2])])
    h = np.array([math.cos(base[2] + skew), math.sin(base[2] + skew)])
    x, y = np.array(base[:2]) - a[:2] * back + axis * (h0 - h)
    return (float(x), float(y), base[2] + skew)


def clear_of(
    world: World,
    robot: SimRobot,
    broken: Sequence[SimRobot],
    base: Pose,
    final: float = FINAL,
    margin: float = MARGIN,
) -> bool:
    """The robot's outline (as it is now: what it holds, its arm) at `base` and along the
    straight final approach to it keeps `margin` from every broken robot's outline."""
    mine = footprint(world, robot)
    back = np.array([math.cos(base[2]), math.sin(base[2])])
    poses = [
        (base[0] - back[0] * s, base[1] - back[1] * s, base[2]) for s in np.linspace(final, 0.0, 6)
    ]
    for other in broken:
        theirs = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        if any(not outlines_clear(place_outline(mine, q), theirs, margin) for q in poses):
            return False
    return True


def first_config(
    robot: SimRobot, targets: Sequence[IkTarget], base: Pose | None = None
) -> np.ndarray | None:
    """An arm configuration at the first of `targets` from which the tool can move straight
    on to each next one (as the skill does), from `base` (default: where the robot stands);
    None if there is none. The last (farthest) target is solved first, from any of its IK
    seeds, and the way back to the first from there: a stretched arm reaches its farthest
    target on one branch only, and a first pose on another (the arm bent back over itself)
    cannot move on to it."""
    q = robot.q_cmd.copy()
    if base is not None:
        q[0:3] = base
    try:
        q = ik_config(robot, targets[-1], q)
    except SkillFailure:
        return None
    opts = IkOptions(dofs=ARM_DOFS, max_iter=300, joint_cost={0: 3.0, 1: 3.0, 2: 3.0})
    path = [*reversed(targets[:-1]), *targets[1:]]  # back to the first, then on again
    first = q
    for k, tgt in enumerate(path):
        res = solve_ik(robot.model, q, tgt, opts)
        if res.position_error > 0.003 or res.axis_error > 0.02:
            return None
        q = res.q
        if k == len(targets) - 2:
            first = q
    return first


def reaches_in_turn(robot: SimRobot, base: Pose, targets: Sequence[IkTarget]) -> bool:
    """From `base` the arm reaches every target, moving straight from one to the next."""
    return first_config(robot, targets, base) is not None


def _both_ways(turns: Sequence[float]) -> list[float]:
    return [x for t in turns for x in ((t, -t) if 0.0 < t < math.pi else (t,))]


def clear_stance(
    world: World,
    robot: SimRobot,
    broken: Sequence[SimRobot],
    approach: np.ndarray,
    base_for: Callable[[np.ndarray], Pose],
    targets_for: Callable[[np.ndarray], Sequence[IkTarget]],
    near: str,
    what: str,
    turns: Sequence[float] = TURNS,
    stretch: Sequence[tuple[float, float]] = STRETCH,
) -> Stance:
    """The first stance (module docstring) from which `robot` can do its work with the
    `broken` robots where they stand; `Blocked` when none is left.

    `base_for(a)` is the base pose the step takes for approach `a` (the usual stance),
    `targets_for(a)` the arm targets it must reach, `near` the part worked on (the base may
    come close to it), `what` the work (for the message); `stretch` the other stances tried
    (`STRETCH`; empty for a step that can work only from its usual distance)."""
    a0 = np.array([approach[0], approach[1], 0.0], float)
    if not broken or np.linalg.norm(a0) < 1e-6:  # nothing in the way, or from straight above
        return Stance(np.asarray(approach, float), base_for(np.asarray(approach, float)))
    a0 /= np.linalg.norm(a0)
    paths: PathCheck | None = None
    axis = arm_axis(robot)
    why = {"base on a fixture or part": 0, "no path": 0, "out of reach": 0}
    tried = clear = 0
    for back, skew in ((0.0, 0.0), *stretch):
        for turn in _both_ways(turns):
            tried += 1
            a = turned(a0, turn)
            base = moved(base_for(a), a, back, skew, axis)
            if not clear_of(world, robot, broken, base):
                continue
            clear += 1
            if (turn, back, skew) != (0.0, 0.0, 0.0):  # the layout's own spot fits the fixtures
                if not base_clear(world, robot, base, near=near):
                    why["base on a fixture or part"] += 1
                    continue
                paths = paths or PathCheck(world, robot)
                if not paths.ok(base, FINAL):
                    why["no path"] += 1
                    continue
            bases = (
                [base] if (back, skew) == (0.0, 0.0) else [base, moved(base, a, SLACK, 0.0, 0.0)]
            )
            if all(reaches_in_turn(robot, b, targets_for(a)) for b in bases):
                return Stance(a, base, turn, back, skew)
            why["out of reach"] += 1
    names = ", ".join(b.name for b in broken)
    reasons = ", ".join(f"{n} {k}" for k, n in why.items() if n)
    raise Blocked(
        f"{what}: {names} (broken down) {BLOCKED_FOR_GOOD}: no spot to work from "
        f"({tried} stances tried, {clear} clear of {names}{': ' + reasons if reasons else ''})"
    )
