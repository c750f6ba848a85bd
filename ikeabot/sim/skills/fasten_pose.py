"""Where the Torq tool meets a panel's fastener: the tool's pose at the ring and the base's.

The ring's axis is the TCP's x, its centre `ring_in_tcp` ahead of the TCP. Three poses:

- ``level``: a fastener driven down (or up): the hand level, the wrist as the level hand
  holds a bar (TCP x vertical), the base `Fasten.reach` behind the TCP;
- ``above``: a fastener driven level, low down: the hand pointing down, its x along the
  fastener, the base `DOWN_REACH` back from the face the head is in;
- ``side``: a fastener driven level, higher than the hand from above holds: the wrist rolled
  a quarter turn so that the TCP's x (the ring's axis) lies level across the approach, along
  the fastener, the approach pointed `SIDE_TILT` below level (level, the hand and the tool
  saturate arm joint 4, which then limit-cycles: measured). The approach is either way across
  the fastener (in plan); the
  base stands on the approach line (`SIDE_REACH` behind the TCP), further back, or turned off
  it with the arm swung to keep the tool on the line (`SIDE_STANCES`). Each stance is tried
  before anything moves: its base keeps clear of the fixtures (the platform, the fence), the
  parts and the other robots (`base_clear`; a robot at rest, holding nothing, is no
  obstacle when no stance keeps clear of it: the fasten skill claims its stances ahead,
  `Fasten.stances_ahead`, and the executor sends robots at rest off them,
  `ikeabot/demo/aside.py`), the navigation has a path to it (`PathCheck`),
  and the arm's IK from it puts the ring on the fastener, and `PRE` back, (the TCP
  sits a few mm off the wrist's roll axis, so the arm alone keeps the approach level only to
  within the skills' IK tolerance: `first_config`, the farthest target solved first), the
  wrist rolled at each target.

`above` is taken when the arm reaches its ring from its stance (the kinematic model's IK),
else `side`; no stance at all is a `SkillFailure` naming the fastener's height and how
many of the rolled stances each check refused (`REFUSALS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import SkillFailure, ik_config
from ikeabot.sim.skills.grasp import UP
from ikeabot.sim.skills.reach import ROLL_COS
from ikeabot.sim.skills.reach import SIDE_TILT as REACH_SIDE_TILT
from ikeabot.sim.skills.screw import ring_in_tcp
from ikeabot.transforms import frame_from_axes

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.skills.fasten import Fastener
    from ikeabot.sim.world import World

Pose = tuple[float, float, float]

#: The ring stands this far (m) off the face the head is in: it drives the head through a
#: bit extension, so that the wrist (arm_link_4, below the level hand) clears the face.
RING_STAND_OFF = 0.04
#: How far ahead of the base (m) the tool coming from above meets a head (the down-pointing
#: hand reaches 0.30-0.36 m ahead with its TCP up to about 0.22 m high).
DOWN_REACH = 0.33
#: The quarter-turned hand's TCP this far (m) ahead of the base centre (level distance): at
#: a ring 0.26 m up the arm reaches it from 0.36-0.56 m, and `SIDE_PRE` nearer too; a less
#: stretched arm loads joints 2 and 3 less.
SIDE_REACH = 0.48
#: For ``side``: the approach points this far (rad) below level. Level, the hand and the
#: tool load arm joint 4 with ~2.0 N m against gravity (1.76 N m without the tool; its effort
#: is 2.0 N m): it limit-cycles about its command by up to 0.4 rad (measured).
SIDE_TILT = REACH_SIDE_TILT
#: For ``side``: how far back (m) along the approach the ring starts from.
SIDE_PRE = 0.05
#: Stances tried for the ``side`` pose, in this order: (metres further back along the
#: approach, heading turned off it in rad, the arm swung back onto the approach line).
SIDE_STANCES = tuple(
    (back, math.radians(skew))
    for back in (0.0, 0.03, -0.02, 0.06)
    for skew in (0, 30, -30, 60, -60)
)
#: How far back (m) the ring starts from before it comes in onto the head.
PRE = 0.08
#: For ``side``: the arm swings out to `PRE` back and this much (m) higher, then the tool
#: comes down to `PRE` (and back up before the arm tucks): the rolled hand's fingers reach
#: ~6 cm below the TCP, and a joint move from the tucked arm sweeps them low, onto the
#: platform, before they are out at the ring's height.
LIFT = 0.10


@dataclass(frozen=True)
class RingPose:
    """How the tool meets one fastener: ``how`` (module docstring), where the base stands,
    and for ``side`` the world direction the tool comes in along."""

    how: Literal["level", "above", "side"]
    base: Pose
    approach: tuple[float, float, float] | None = None
    #: For ``side``: the arm's joints (5) holding the ring `SIDE_PRE` back, `LIFT` up, from
    #: `base`: the IK seed of the move there (a seed of its own would often find the level
    #: hand unrolled, which holds the same TCP: the roll is no part of the IK's convergence).
    arm_pre: tuple[float, ...] | None = None


def tilted(a: np.ndarray) -> np.ndarray:
    """The ``side`` pose's approach: level direction `a` pointed `SIDE_TILT` down."""
    return math.cos(SIDE_TILT) * a - math.sin(SIDE_TILT) * UP


def level_drive(f: Fastener, world: World) -> bool:
    """Whether `f` is driven up or down (the ring comes in level, its axis vertical)."""
    return abs(float(f.world_head(world)[1][2])) > 0.7


def ring_target(
    world: World, robot: SimRobot, f: Fastener, back: float, pose: RingPose, lift: float = 0.0
) -> IkTarget:
    """The TCP pose putting the ring's centre `RING_STAND_OFF` off the head, its axis (the
    TCP's x) along the fastener's; `back` metres back the way the ring comes in (level: along
    the approach; from above: out from the face), and (``side``) `lift` metres higher."""
    p, u = f.world_head(world)
    c = p - u * RING_STAND_OFF
    ring = ring_in_tcp(robot)
    if pose.how == "side":
        assert pose.approach is not None
        a = tilted(np.asarray(pose.approach, float))
        R = frame_from_axes(u, a)
        at = c - R @ ring - a * back + UP * lift
        return IkTarget(at, a, u, roll_symmetric=True, roll_weight=1.0)
    if pose.how == "above":
        a = -UP
        R = frame_from_axes(u, a)
        return IkTarget(c - R @ ring - u * back, a, u, roll_symmetric=False, roll_weight=1.0)
    x, y, _ = robot.base_pose()
    a = np.array([p[0] - x, p[1] - y, 0.0])
    a /= np.linalg.norm(a)
    roll = u if float(u[2]) > 0.0 else -u  # as ScrewIn: +z
    R = frame_from_axes(roll, a)
    return IkTarget(c - R @ ring - a * back, a, roll, roll_symmetric=False, roll_weight=1.0)


def above_base(world: World, robot: SimRobot, f: Fastener) -> Pose:
    """The base for the tool from above: the TCP `DOWN_REACH` ahead, facing the face the
    head is in."""
    t = ring_target(world, robot, f, 0.0, RingPose("above", (0.0, 0.0, 0.0)))
    _, u = f.world_head(world)
    h = np.array([u[0], u[1]]) / np.linalg.norm(u[:2])
    b = t.position[:2] - h * DOWN_REACH
    return (float(b[0]), float(b[1]), math.atan2(h[1], h[0]))


def _rolled(robot: SimRobot, q: np.ndarray, u: np.ndarray) -> bool:
    x = robot.fk(q)[:3, 0]
    return abs(float(x @ u)) > ROLL_COS


def _arm_reaches(
    robot: SimRobot, base: Pose, targets: list[IkTarget], whole: bool, arm=None
) -> list[np.ndarray]:
    """The configurations at each of `targets` in turn from `base` (the base free to shift
    with `whole`, each next target solved from the last; the arm first as `arm`, if given);
    SkillFailure if one is not reached."""
    q = robot.q_cmd.copy()
    q[0:3] = base
    if arm is not None:
        q[3:8] = arm
    out = []
    for t in targets:
        q = ik_config(robot, t, q, whole_body=whole)
        out.append(q)
    return out


def _made_up(robot: SimRobot, base: Pose, tgt: IkTarget) -> Pose:
    """`base` shifted level by what the arm's best IK from it misses `tgt` by: rolled, the
    TCP sits a few mm off the wrist's roll axis, which the arm alone cannot make up while
    it keeps the approach level (the base can)."""
    from ikeabot.kinematics.ik import ARM_DOFS, IkOptions, solve_ik_multi
    from ikeabot.sim.skills.base import arm_seeds

    q = robot.q_cmd.copy()
    q[0:3] = base
    opts = IkOptions(dofs=ARM_DOFS, max_iter=300, joint_cost={0: 3.0, 1: 3.0, 2: 3.0})
    res = solve_ik_multi(robot.model, arm_seeds(robot, q, tgt.position), tgt, opts)
    d = np.asarray(tgt.position, float) - robot.fk(res.q)[:3, 3]
    if float(np.hypot(d[0], d[1])) > 0.02:  # not the roll's offset: out of reach from here
        return base
    return (float(base[0] + d[0]), float(base[1] + d[1]), base[2])  # to within ~0.4 mm


def _at_rest(world: World, robot: SimRobot) -> tuple[SimRobot, ...]:
    """The other robots holding nothing: the executor moves them off a driving robot's way."""
    return tuple(o for o in world.robots.values() if o is not robot and o.holding is None)


def stance_clear(world: World, robot: SimRobot, base: Pose, movable: tuple[SimRobot, ...]) -> bool:
    """`base_clear` (the fixtures, the parts, the other robots), but the robots in `movable`
    are no obstacles."""
    import pybullet as pb

    from ikeabot.sim.skills.navigate import BASE_HALF, outlines_clear, place_outline
    from ikeabot.sim.skills.recover import CLEARANCE, base_clear, footprint

    if not movable:
        return base_clear(world, robot, base)
    h = BASE_HALF
    rect = place_outline(
        np.array([[-h[0], -h[1]], [h[0], -h[1]], [h[0], h[1]], [-h[0], h[1]]]), base
    )
    bodies = [p.body for n, p in world.parts.items() if n != robot.holding]
    bodies += [b for n, b in world.statics.items() if n != "floor"]
    for body in bodies:
        lo, hi = pb.getAABB(body, physicsClientId=world.client)
        box = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        if not outlines_clear(rect, box, CLEARANCE):
            return False
    for other in world.robots.values():
        if other is robot or other in movable:
            continue
        theirs = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        if not outlines_clear(rect, theirs, CLEARANCE):
            return False
    return True


def side_stance(
    world: World, robot: SimRobot, f: Fastener, why: dict[str, int] | None = None
) -> RingPose | None:
    """The first ``side`` stance (module docstring) from which the robot holds the ring on
    `f` with its wrist rolled, or None: clear of every robot, else of those not at rest.
    `why`, if given, is filled with how many stances each check refused (the last pass)."""
    for movable in ((), _at_rest(world, robot)):
        refused: dict[str, int] = {}
        found = _side_stance(world, robot, f, movable, refused)
        if found is not None:
            return found
        if why is not None:
            why.clear()
            why.update(refused)
    return None


#: The checks a ``side`` stance can fail, as the failure names them (`choose_pose`).
REFUSALS = {
    "base": "the base meets a fixture, a part or a working robot",
    "reach": "the arm does not reach the ring",
    "roll": "the wrist does not stay rolled",
    "path": "no path to the base",
}


def _side_stance(
    world: World,
    robot: SimRobot,
    f: Fastener,
    movable: tuple[SimRobot, ...],
    refused: dict[str, int],
) -> RingPose | None:
    def no(check: str) -> None:
        refused[check] = refused.get(check, 0) + 1

    from ikeabot.sim.skills.recover import PathCheck
    from ikeabot.sim.skills.stance import arm_axis, first_config, moved

    _, u = f.world_head(world)
    across = np.cross(UP, u)
    if float(np.linalg.norm(across)) < 1e-6:
        return None
    across /= np.linalg.norm(across)
    axis = arm_axis(robot)
    paths: PathCheck | None = None
    for a in (across, -across):
        a3 = (float(a[0]), float(a[1]), 0.0)
        probe = RingPose("side", (0.0, 0.0, 0.0), a3)
        tgt = ring_target(world, robot, f, 0.0, probe)
        yaw = math.atan2(a[1], a[0])
        usual = (
            float(tgt.position[0] - a[0] * SIDE_REACH),
            float(tgt.position[1] - a[1] * SIDE_REACH),
            yaw,
        )
        for back, skew in SIDE_STANCES:
            base = _made_up(robot, moved(usual, a, back, skew, axis), tgt)
            if not stance_clear(world, robot, base, movable):
                no("base")
                continue
            targets = [
                ring_target(world, robot, f, SIDE_PRE, probe, LIFT),
                ring_target(world, robot, f, SIDE_PRE, probe),
                tgt,
            ]
            q_pre = first_config(robot, targets, base)
            if q_pre is None:
                no("reach")
                continue
            try:
                *_, q_end = _arm_reaches(robot, base, targets[1:], whole=False, arm=q_pre[3:8])
            except SkillFailure:
                no("reach")
                continue
            if not (_rolled(robot, q_pre, u) and _rolled(robot, q_end, u)):  # the roll: no
                # part of the IK's convergence (position and approach)
                no("roll")
                continue
            paths = paths or PathCheck(world, robot)
            if not paths.ok(base, 0.15):
                no("path")
                continue
            found = base
            return RingPose("side", found, a3, tuple(float(v) for v in q_pre[3:8]))
    return None


def choose_pose(world: World, robot: SimRobot, f: Fastener, reach: float) -> RingPose:
    """How the tool meets `f` (module docstring); SkillFailure naming the ring's height when
    no pose holds it."""
    from ikeabot.sim.skills.manipulation import base_pose_for

    if level_drive(f, world):
        t = ring_target(world, robot, f, 0.0, RingPose("level", robot.base_pose()))
        base = base_pose_for(t.position, t.approach, reach)  # type: ignore[arg-type]
        return RingPose("level", base)
    above = RingPose("above", above_base(world, robot, f))
    try:
        _arm_reaches(
            robot,
            above.base,
            [ring_target(world, robot, f, PRE, above), ring_target(world, robot, f, 0.0, above)],
            whole=False,
        )
        return above
    except SkillFailure:
        pass
    why: dict[str, int] = {}
    side = side_stance(world, robot, f, why)
    if side is not None:
        return side
    p, u = f.world_head(world)
    tried = "; ".join(f"{n}: {REFUSALS[k]}" for k, n in why.items())
    raise SkillFailure(
        f"fasten: no stance holds the Torq ring on the {f.kind} of {f.part} "
        f"({float((p - u * RING_STAND_OFF)[2]):.3f} m up, driven level): neither from above nor "
        "level with the wrist rolled a quarter turn, clear of the fixtures and the parts"
        + (f" (of {sum(why.values())} rolled stances, {tried})" if why else "")
    )


__all__ = [
    "DOWN_REACH",
    "LIFT",
    "PRE",
    "SIDE_PRE",
    "REFUSALS",
    "RING_STAND_OFF",
    "SIDE_REACH",
    "RingPose",
    "choose_pose",
    "level_drive",
    "ring_target",
    "side_stance",
    "stance_clear",
]
