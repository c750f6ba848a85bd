"""Flip: two robots turn a body 90 degrees at a time about a virtual hinge (paper, VIII).

The hinge is two point-to-point constraints pinning the body's edge to the world. Each robot
grasps the body, then its gripper tracks the arc about the hinge in Cartesian space: the
desired twist of the TCP is turned into joint (and base) velocities with the Pinocchio frame
Jacobian (damped least squares, whole body). The common hinge angle advances only as fast as
the worse-tracking robot allows (pace keeping). After each 90 degrees the robots let go, the
hinge moves to the next edge, and they regrasp for the next quarter turn.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ikeabot.kinematics.ik import IkTarget, twist_to_qdot
from ikeabot.kinematics.model import BASE_SLICE, TCP_FRAME, frame_jacobian
from ikeabot.robot.youbot import FINGER_SIZE
from ikeabot.sim.robot import TUCK
from ikeabot.sim.skills.base import (
    Call,
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Release,
    SeqPhase,
    Skill,
    SkillFailure,
    TcpMove,
    Together,
    arm_mask,
    arm_target,
    base_mask,
    ik_config,
)
from ikeabot.sim.skills.manipulation import base_pose_for
from ikeabot.sim.skills.navigate import BaseMove
from ikeabot.transforms import inv, rot4, rot_axis, trans

if TYPE_CHECKING:
    from ikeabot.sim.bar import BarGeometry
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World


#: How far the finger pads reach past the TCP (their centre) along the approach.
PAD_REACH = FINGER_SIZE[2] / 2
#: The pads' inner ends stop this much short of the platform's edge.
PAD_CLEARANCE = 0.004
#: How far the TCP may end from its grasp, in the grasp frame (x along the pads' width, y
#: across them, z along the approach), for the pads still to close on the part as planned:
#: a third of the pads' width, the fingers' opening margin (they open 24 mm wider than the
#: part) less a few millimetres, and a quarter of the pads' length.
GRASP_TOL = (FINGER_SIZE[0] / 3, 0.010, FINGER_SIZE[2] / 4)
#: How far ahead of its base centre a flipping robot's TCP is when it grasps.
FLIP_REACH = 0.6
#: The straight last stretch of a flipping robot's drive to its grasp.
FLIP_STAND_OFF = 0.2
#: An assembly sticking out past the base part's hinge edge by less than this (m) is flush.
OVERHANG_TOL = 0.001
#: How many times an approach is re-planned from where the robot stopped.
REAPPROACHES = 2


@dataclass(frozen=True)
class FlipGrasp:
    """Where one robot grasps for one quarter turn: a part, the TCP pose in that part's frame."""

    part: str
    T_part_tcp: np.ndarray
    width: float = 0.05
    #: The same TCP pose in the flipped body's frame, for a part fastened to it at a known
    #: pose: the grasp is placed from the body (a round leg's turn about its own axis, which
    #: no join fixes, must not turn the grasp round the leg with it).
    T_body_tcp: np.ndarray | None = None


@dataclass(frozen=True)
class QuarterTurn:
    """One 90-degree turn: hinge line (two points, in ``body``'s part frame), the axis sign
    (right-handed turn about p0 -> p1), and a grasp per robot."""

    p0: np.ndarray
    p1: np.ndarray
    grasps: tuple[FlipGrasp, ...]
    angle: float = math.pi / 2


class _Hinge:
    def __init__(self, world: World, body: str, turn: QuarterTurn) -> None:
        self.world, self.body, self.turn = world, body, turn
        T = world.part_pose(body)
        self.c0 = (T @ np.append(turn.p0, 1))[:3]
        self.c1 = (T @ np.append(turn.p1, 1))[:3]
        self.axis = (self.c1 - self.c0) / np.linalg.norm(self.c1 - self.c0)
        self.R_start = T[:3, :3].copy()
        pt = world.parts[body]
        com = pt.center_in_part
        self.cids = [
            world.create_point("hinge", pt.body, np.asarray(turn.p0) - com, self.c0, 2000.0, body),
            world.create_point("hinge", pt.body, np.asarray(turn.p1) - com, self.c1, 2000.0, body),
        ]

    def angle(self) -> float:
        """Rotation of the body about the hinge axis since the hinge was made."""
        R = self.world.part_pose(self.body)[:3, :3] @ self.R_start.T
        w = pin.log3(R)
        return float(np.dot(w, self.axis))

    def remove(self) -> None:
        for c in self.cids:
            self.world.remove(c)


@dataclass
class ArcTrack(Phase):
    """Both grippers follow the arc about the hinge; joint velocities from the Jacobian."""

    robots: tuple[SimRobot, ...]
    hinge: _Hinge
    rate: float = 0.12
    err_limit: float = 0.02
    gain: float = 2.0
    name: str = "arc"
    timeout: float = 60.0

    def enter(self, world: World) -> None:
        self.T0 = [r.fk(r.q_cmd) for r in self.robots]
        self.theta = 0.0
        self.q_nom = [r.q_cmd.copy() for r in self.robots]
        self.done_at: float | None = None

    def _desired(self, i: int, theta: float) -> np.ndarray:
        return rot4(self.hinge.axis, theta, self.hinge.c0) @ self.T0[i]

    def update(self, world: World, t: float) -> bool:
        h = self.hinge
        # Pace keeping: the slower robot (larger tracking error) sets the common speed.
        errs = [
            float(np.linalg.norm(r.tcp_pose()[:3, 3] - self._desired(i, self.theta)[:3, 3]))
            for i, r in enumerate(self.robots)
        ]
        pace = float(np.clip(1.0 - max(errs) / self.err_limit, 0.0, 1.0))
        target = h.turn.angle
        dtheta = min(self.rate * pace * world.dt, target - self.theta)
        omega = dtheta / world.dt
        self.theta += dtheta
        for i, r in enumerate(self.robots):
            T_des = self._desired(i, self.theta)
            T_cmd = r.fk(r.q_cmd)
            v = np.cross(h.axis * omega, T_des[:3, 3] - h.c0)
            e_p = T_des[:3, 3] - T_cmd[:3, 3]
            e_r = T_cmd[:3, :3] @ pin.log3(T_cmd[:3, :3].T @ T_des[:3, :3])
            twist = np.concatenate([v + self.gain * e_p, h.axis * omega + self.gain * e_r])
            dofs = list(range(8))
            J = frame_jacobian(r.model, r.data, r.q_cmd, TCP_FRAME)[:, dofs]
            qdot = np.zeros(10)
            qdot[dofs] = twist_to_qdot(
                J,
                twist,
                damping=1e-3,
                posture=(self.q_nom[i] - r.q_cmd)[dofs] * 0.5,
                posture_weight=1e-3,
            )
            q = r.q_cmd + qdot * world.dt
            q[8:] = r.q_cmd[8:]
            qdot[8:] = 0.0
            lo, hi = r.model.lower, r.model.upper
            if np.any(q[3:8] <= lo[3:8] + 1e-4) or np.any(q[3:8] >= hi[3:8] - 1e-4):
                raise SkillFailure(
                    f"flip: {r.name} reached a joint limit at {math.degrees(self.theta):.0f} deg"
                )
            r.command(q, qdot)
        if self.theta >= target - 1e-9:
            if self.done_at is None:
                self.done_at = t
            return h.angle() >= target - math.radians(2.0) or t - self.done_at > 2.0
        return False


class Flip(Skill):
    """Two robots flip ``body`` through a sequence of quarter turns about moving hinges."""

    name = "flip"

    def __init__(
        self,
        robots: tuple[SimRobot, SimRobot],
        body: str,
        turns: tuple[QuarterTurn, ...],
        rate: float = 0.15,
        start: np.ndarray | None = None,
    ) -> None:
        super().__init__(robots)
        self.body, self.turns, self.rate = body, turns, rate
        #: The body's world rotation before the first turn (None: as it lies when the flip
        #: starts). A retry plans from the turn the body's attitude shows (`resume_at`).
        self.start_rotation = start
        self._hinge: _Hinge | None = None
        self._roll = [1.0, 1.0]
        self._R_goal = np.eye(3)  # the body's world rotation once every turn is made

    def _drop_hinge(self, world: World) -> None:
        if self._hinge is not None:
            self._hinge.remove()
            self._hinge = None

    def _remaining(self, world: World, turn: QuarterTurn) -> float:
        R = world.part_pose(self.body)[:3, :3]
        theta = angle_to_goal(R, turn.p1 - turn.p0, self._R_goal)
        return float(np.clip(theta, 0.0, turn.angle + math.radians(30.0)))

    def _grasp_world(self, world: World, g: FlipGrasp) -> np.ndarray:
        if g.T_body_tcp is not None:
            return world.part_pose(self.body) @ g.T_body_tcp
        return world.part_pose(g.part) @ g.T_part_tcp

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        R_now = world.part_pose(self.body)[:3, :3]
        R0 = R_now if self.start_rotation is None else self.start_rotation
        attitudes = turned(R0, self.turns)
        self._R_goal = attitudes[-1]
        first = resume_at(R_now, R0, self.turns)
        steps: list[tuple[str, PhaseFactory]] = []
        for k, turn in enumerate(self.turns):
            if k >= first:
                steps += self._turn_steps(k, turn)
        steps.append(
            (
                "tuck",
                lambda w: _both(
                    [
                        JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck")
                        for r in self.robots
                    ]
                ),
            )
        )
        return steps

    def _turn_steps(self, k: int, turn: QuarterTurn) -> list[tuple[str, PhaseFactory]]:
        rs = self.robots

        def approach(i: int) -> PhaseFactory:
            r, g = rs[i], turn.grasps[i]

            def make(w: World) -> Phase:
                T = self._grasp_world(w, g)
                a = T[:3, 2]
                goal = base_pose_for(T[:3, 3], a, FLIP_REACH)
                # The arc rolls the gripper about its approach axis, which only joint 5 can do:
                # pick the (symmetric) roll that leaves joint 5 room for the whole turn.
                Tb = w.part_pose(self.body)
                axis = Tb[:3, :3] @ (turn.p1 - turn.p0)
                axis /= np.linalg.norm(axis)
                d5 = -turn.angle * float(np.dot(axis, a))
                x_roll = T[:3, 0]

                def pre_q(w2: World) -> Phase:
                    q_base = r.q_cmd.copy()
                    best = None
                    why = ""
                    for sgn in (1.0, -1.0):
                        tgt = IkTarget(
                            T[:3, 3] - a * 0.07,
                            a,
                            sgn * x_roll,
                            roll_symmetric=False,
                            roll_weight=1.0,
                        )
                        try:
                            q = ik_config(r, tgt, q_base, whole_body=True)
                        except SkillFailure as err:
                            why = str(err)
                            continue
                        room = min(q[7] + d5 - 0.05, 5.8 - (q[7] + d5))
                        if best is None or room > best[0]:
                            best = (room, q, sgn)
                    if best is None:
                        x, y, z = (float(v) for v in T[:3, 3])
                        raise SkillFailure(
                            f"flip: {r.name}'s pre-grasp on {g.part} (TCP at {x:.2f}, {y:.2f}, "
                            f"{z:.2f}) is out of reach: {why}"
                        )
                    self._roll[i] = best[2]
                    m = arm_mask() | base_mask()
                    return JointMove(r, best[1], m, name="pre_grasp")

                def at(w2: World) -> Phase:
                    def move(G: np.ndarray) -> Phase:
                        tgt = IkTarget(
                            G[:3, 3],
                            G[:3, 2],
                            self._roll[i] * G[:3, 0],
                            roll_symmetric=False,
                            roll_weight=1.0,
                        )
                        return TcpMove(r, tgt, speed=0.06, whole_body=True, name="approach")

                    # The grasp where the body is now (it may have settled on since).
                    return Reach(r, lambda w3: self._grasp_world(w3, g), move, g.part)

                def tuck(w2: World) -> Phase:
                    # Plan from where the robot is: during an arc the base may lag its
                    # command (whole-body tracking), and the drive starts from the command.
                    r.hold_current()
                    return JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck")

                return SeqPhase(
                    [
                        tuck,
                        lambda w2: _nav(r, goal),
                        lambda w2: Fingers(r, g.width + 0.024),
                        pre_q,
                        at,
                        # Close as far past the part as they opened (12 mm a side): the
                        # pads still both meet it with the TCP up to `GRASP_TOL` off.
                        lambda w2: Fingers(
                            r, g.width - 0.024, grasp=g.part, name=f"{r.name}'s fingers"
                        ),
                    ],
                    name="approach",
                    timeout=90.0,
                )

            return make

        last = k == len(self.turns) - 1

        def hinge(w: World) -> Phase:
            self._drop_hinge(w)  # the last turn's hinge held the body while it was regrasped
            t = turn
            if last and k > 0:  # what is left to turn, however the body settled before
                t = replace(turn, angle=self._remaining(w, turn))
            self._hinge = _Hinge(w, self.body, t)
            self.at_end(self._drop_hinge)  # an aborted flip leaves no hinge behind
            return Call(lambda w2: None)

        def arc(w: World) -> Phase:
            assert self._hinge is not None
            return ArcTrack(rs, self._hinge, rate=self.rate)

        def release(w: World) -> Phase:
            # Between turns the hinge stays: a body that does not rest on its new support
            # (a round seat on its rim, legs clear of the platform) cannot roll away while
            # the robots regrasp; it only turns on about the hinge onto that support.
            if last:
                self._drop_hinge(w)
            return _both([_Open(r) for r in rs])

        def back(w: World) -> Phase:
            moves = []
            for r in rs:
                T = r.tcp_pose()
                moves.append(
                    TcpMove(
                        r,
                        IkTarget(T[:3, 3] - T[:3, 2] * 0.08, T[:3, 2], T[:3, 0]),
                        speed=0.12,
                        whole_body=True,
                        name="back_off",
                    )
                )
            return _both(moves)

        return [
            (f"turn{k}_approach", lambda w: _both([approach(0)(w), approach(1)(w)])),
            (f"turn{k}_hinge", hinge),
            (f"turn{k}_arc", arc),
            (f"turn{k}_release", release),
            (f"turn{k}_back_off", back),
        ]


def turned(R0: np.ndarray, turns: Sequence[QuarterTurn]) -> list[np.ndarray]:
    """The body's world rotation before each turn and after the last (a turn about a body
    axis b: R -> R rot(b, angle))."""
    out = [np.asarray(R0, float)]
    for t in turns:
        out.append(out[-1] @ rot_axis(t.p1 - t.p0, t.angle))
    return out


def resume_at(R_now: np.ndarray, R0: np.ndarray, turns: Sequence[QuarterTurn]) -> int:
    """The turn a flip goes on from with the body at world rotation `R_now`, having begun
    at `R0`: the turn whose starting attitude is nearest the body's (len(turns) when it
    lies nearest its final attitude: nothing left to turn). A retry after a failed turn 2
    thus makes turn 2 again, not turn 1 with the body already turned."""

    def gap(R: np.ndarray) -> float:
        c = (float(np.trace(R.T @ R_now)) - 1.0) / 2.0
        return math.acos(max(-1.0, min(1.0, c)))

    att = turned(R0, turns)
    return min(range(len(att)), key=lambda k: (gap(att[k]), k))


def assign_sides(
    world: World, robots: Sequence[SimRobot], body: str, turn: QuarterTurn
) -> tuple[SimRobot, SimRobot]:
    """The two robots in the order of ``turn``'s grasps (grasps on ``body``): the pairing
    with the shorter total drive from where they stand to their stances, so that their
    paths do not cross (a shortest pairing never has crossing straight paths)."""
    T = world.part_pose(body)
    stance = []
    for g in turn.grasps:
        G = T @ g.T_part_tcp
        stance.append(np.array(base_pose_for(G[:3, 3], G[:3, 2], FLIP_REACH)[:2]))
    at = [np.array(r.base_pose()[:2]) for r in robots]

    def cost(order: tuple[int, int]) -> float:
        return sum(float(np.linalg.norm(at[i] - stance[k])) for k, i in enumerate(order))

    i, j = min(((0, 1), (1, 0)), key=cost)
    return robots[i], robots[j]


def angle_to_goal(R: np.ndarray, axis_in_body: np.ndarray, R_goal: np.ndarray) -> float:
    """The turn about a body axis (world axis R @ axis_in_body) that brings a body at world
    rotation R nearest R_goal: theta maximising trace(R_goal^T rot(a, theta) R), which is
    A cos(theta) + B sin(theta) + const, so theta = atan2(B, A)."""
    a = R @ np.asarray(axis_in_body, float)
    a = a / np.linalg.norm(a)
    M = R @ R_goal.T
    ax = np.array([[0.0, -a[2], a[1]], [a[2], 0.0, -a[0]], [-a[1], a[0], 0.0]])
    return math.atan2(float(np.trace(ax @ M)), float(np.trace(M) - a @ M @ a))


def grasp_miss(T_goal: np.ndarray, T_tcp: np.ndarray) -> np.ndarray:
    """Where the TCP is from its goal, in the goal's frame (x, y, z as in `GRASP_TOL`)."""
    return T_goal[:3, :3].T @ (T_tcp[:3, 3] - T_goal[:3, 3])


@dataclass
class Reach(Phase):
    """Move to a grasp and check the TCP got there, within what the pads need (`GRASP_TOL`).

    A move ends after its settle time even short of its goal (a base that slipped or was
    pushed, an arm at its limit): the approach is then planned again from where the robot
    stopped (its commanded base set to the measured one, so the arm makes up what the base
    did not), at most `REAPPROACHES` times, before the flip says why it cannot grasp."""

    robot: SimRobot
    goal: Callable[[World], np.ndarray]  # the grasp's world pose, as the body lies now
    move: Callable[[np.ndarray], Phase]  # a move to a grasp pose
    part: str
    tol: tuple[float, float, float] = GRASP_TOL
    tries: int = 1 + REAPPROACHES
    name: str = "reach"
    timeout: float = 90.0

    def enter(self, world: World) -> None:
        self.k = 1
        self.cur = self.move(self.goal(world))
        self.cur.enter(world)
        self.t0 = 0.0

    def _within(self, world: World) -> tuple[bool, np.ndarray]:
        miss = grasp_miss(self.goal(world), self.robot.tcp_pose())
        return bool(np.all(np.abs(miss) <= np.asarray(self.tol))), miss

    def update(self, world: World, t: float) -> bool:
        if t - self.t0 > self.cur.timeout:
            raise SkillFailure(f"{self.cur.name}: timed out")
        if not self.cur.update(world, t - self.t0):
            return False
        ok, miss = self._within(world)
        if ok:
            return True
        r = self.robot
        if self.k >= self.tries:
            x, y, _ = r.base_pose()
            raise SkillFailure(
                f"flip: {r.name} cannot reach its grasp on {self.part}: after {self.k} "
                f"approaches the TCP is {np.linalg.norm(miss) * 1000:.0f} mm off "
                f"(x {miss[0] * 1000:+.0f}, y {miss[1] * 1000:+.0f}, z {miss[2] * 1000:+.0f} mm "
                f"in the grasp frame; base at {x:.2f}, {y:.2f})"
            )
        q = r.q_cmd.copy()
        q[BASE_SLICE] = r.q()[BASE_SLICE]
        r.command(q)
        self.k += 1
        self.cur = self.move(self.goal(world))
        self.cur.enter(world)
        self.t0 = t
        return False


def _nav(r: SimRobot, goal: tuple[float, float, float]) -> Phase:
    from ikeabot.sim.skills.navigate import _Coarse, precise

    x, y = float(r.q_cmd[0]), float(r.q_cmd[1])
    if math.hypot(goal[0] - x, goal[1] - y) < 0.6:
        return BaseMove(r, goal, 0.12, 0.4, tol=0.002, name="precise")
    return SeqPhase(
        [
            lambda w: _Coarse(
                r,
                (
                    goal[0] - FLIP_STAND_OFF * math.cos(goal[2]),
                    goal[1] - FLIP_STAND_OFF * math.sin(goal[2]),
                    goal[2],
                ),
                0.4,
                final=(goal[0], goal[1]),
            ),
            lambda w: precise(r, goal, 0.12, 0.4),
        ],
        name="navigate",
    )


@dataclass
class _Open(Phase):
    """Let go: drop the grasp and open the fingers, done once open or after `settle` (a pad
    that rests against the body it let go of need not open all the way: the back-off
    takes it off)."""

    robot: SimRobot
    settle: float = 1.5
    name: str = "release"
    timeout: float = 10.0

    def enter(self, world: World) -> None:
        self.inner = Release(self.robot)
        self.inner.enter(world)

    def update(self, world: World, t: float) -> bool:
        return self.inner.update(world, t) or t > self.settle


def _both(phases: list[Phase]) -> Together:
    """The two robots' phases side by side, bounded by the whole phase's timeout alone."""
    return Together(phases, "both", inner_timeouts=False)


def flip_turns(
    top: str,
    size: tuple[float, float, float],
    stand_off: float,
    near: tuple[str, str],
    bar: BarGeometry,
    near_in_top: tuple[np.ndarray, np.ndarray] | None = None,
    rim_at: float = 0.15,
    inset: float = -0.004,
    clear_y: tuple[float, float] | None = None,
    corner: Sequence[float] | None = None,
    outline: Callable[[float, float], tuple[float, float] | None] | None = None,
    profile: np.ndarray | None = None,
) -> tuple[QuarterTurn, ...]:
    """The two quarter turns that right an upside-down base part lying with part x along
    world x, its box spanning [0, size] in its frame, its parts standing `stand_off` off it.

    Turn 1: hinge on the base part's bottom edge x = 0; the robots pinch the side rims (which
    overhang the platform) at ``rim_at`` from the hinge (at most half the part's length).
    Turn 2: hinge on the tips of the two `near` parts (bars, hole end in the base part, at
    `near_in_top`: their bar frames in the base part's frame); the robots pinch those halfway
    along, across the side that faces the base part's y sides. Robot 0 works from the part's
    y = 0 side, robot 1 from the y = size side. ``inset`` is how deep the TCP (the pads'
    centre) goes past the rim or bar face: the 50 mm pads then stay clear of the platform
    edge, even with the part a few millimetres off its place. ``clear_y`` is the span (in
    the base part's y) of the platform under it: a grasp whose pads would reach into it is
    made shallower, so a lower pad never lands on the platform (a part whose outer face is
    nearer the platform's edge than a pad's half length).

    ``corner`` is the box's lowest corner in the base part's frame when that frame is not
    at it (a round seat's frame at its centre); ``outline(x, z)`` gives the base part's y
    span at (x, z) of its frame (a round seat's edge, `ikeabot.sim.bodies.outline_y`): the
    rim grasps go to the real edge there, not to the bounding box's side.

    ``profile`` holds points of the whole assembly (its parts' box corners, n x 3, in the
    base part's frame). Where the assembly sticks out past the base part's hinge edge (the
    stool's lower top, 50 mm beyond its table top) both hinges move out to that outline:
    turning about the base part's own edge would swing the overhang into the platform, and
    after turn 1 the assembly lies on its outermost parts, not on the near bars' tips.
    """
    from ikeabot.transforms import frame_from_axes

    def tcp(pos: np.ndarray, approach: np.ndarray, x: tuple[float, float, float]) -> np.ndarray:
        T = np.eye(4)
        T[:3, :3] = frame_from_axes(np.array(x, float), np.asarray(approach, float))
        T[:3, 3] = pos
        return T

    sx, sy, sz = size
    rim = min(rim_at, sx / 2)
    z_mid = sz / 2
    # Work in the box's corner frame (the box spans [0, size]); shift back at the end.
    c = np.zeros(3) if corner is None else np.asarray(corner, float)
    if near_in_top is not None:
        near_in_top = tuple(trans(*(-c)) @ T for T in near_in_top)  # type: ignore[assignment]
    lo_y, hi_y = clear_y if clear_y is not None else (-math.inf, math.inf)
    lo_y, hi_y = lo_y - c[1], hi_y - c[1]
    span = outline(rim + c[0], z_mid + c[2]) if outline is not None else None
    y_lo, y_hi = (0.0, sy) if span is None else (span[0] - c[1], span[1] - c[1])

    def depth(face_y: float, inward: float, want: float) -> float:
        """How far past a face at base-part y ``face_y`` (pads going towards ``inward``) the
        TCP goes: ``want``, or less where the pads' inner ends would reach the platform."""
        room = (lo_y - face_y) if inward > 0 else (face_y - hi_y)
        if room < 0:  # the face is over the platform: nothing to keep clear of beside it
            return want
        return min(want, room - PAD_REACH - PAD_CLEARANCE)

    d0, d1 = depth(y_lo, 1.0, inset), depth(y_hi, -1.0, inset)
    rim0 = tcp(np.array([rim, y_lo + d0, z_mid]) + c, np.array([0, 1, 0]), (1, 0, 0))
    g0 = FlipGrasp(top, rim0, sz)
    rim1 = tcp(np.array([rim, y_hi - d1, z_mid]) + c, np.array([0, -1, 0]), (1, 0, 0))
    g1 = FlipGrasp(top, rim1, sz)
    extent = np.array([bar.length, 2 * bar.axis_offset[0], 2 * bar.axis_offset[1]])

    def bar_grasp(part: str, T_bar: np.ndarray | None, side: float) -> FlipGrasp:
        # Halfway along the bar, pads across the bar side facing the base part's y sides;
        # only the bars' outer halves overhang the platform, so the pads go there.
        d = np.array([0.0, 0.0, 1.0]) if T_bar is None else T_bar[:3, :3].T @ np.array([0, 1, 0])
        a = 1 if abs(d[1]) > abs(d[2]) else 2
        b = 3 - a
        approach = np.zeros(3)
        approach[a] = side * math.copysign(1.0, d[a])
        pos = np.zeros(3)
        pos[0], pos[b] = bar.length / 2, extent[b] / 2
        li = inset + 0.001
        if T_bar is not None:
            # The face the pads come in over, in the base part's y (the approach runs along it).
            face = np.zeros(3)
            face[a] = 0.0 if approach[a] > 0 else extent[a]
            face_y = float((T_bar @ np.append(face, 1.0))[1])
            # After turn 1 the platform is the plane x = 0 of this frame: only a bar lying
            # low enough for its opened lower pad to reach it needs the shallower grasp (a
            # round seat's legs stand well in from its edge and lie clear above it).
            centre = np.array([bar.length / 2, extent[1] / 2, extent[2] / 2, 1.0])
            low = float((T_bar @ centre)[0]) - extent[b] / 2 - 0.012 - FINGER_SIZE[1]
            if low <= PAD_CLEARANCE:
                li = depth(face_y, side, li)
        pos[a] = li if approach[a] > 0 else extent[a] - li
        # the pads close across the other side (the TCP's y)
        T_tcp = tcp(pos, approach, (1, 0, 0))
        in_body = None if T_bar is None else trans(*c) @ T_bar @ T_tcp
        return FlipGrasp(part, T_tcp, float(extent[b]), in_body)

    ins = near_in_top or (None, None)
    h0, h1 = bar_grasp(near[0], ins[0], 1.0), bar_grasp(near[1], ins[1], -1.0)
    # The second hinge runs along the near bars' outer faces at their tips (the edge they
    # stand on after turn 1).
    edge = None
    if near_in_top is not None:
        box = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]) * extent
        edge = min(float((box @ T[:3, :3].T + T[:3, 3])[:, 0].min()) for T in near_in_top)
    (a0, a1), (b0, b1) = hinge_lines(size, stand_off, profile, edge, corner)
    return (QuarterTurn(a0, a1, (g0, g1)), QuarterTurn(b0, b1, (h0, h1)))


Line = tuple[np.ndarray, np.ndarray]


def hinge_lines(
    size: tuple[float, float, float],
    stand_off: float,
    profile: np.ndarray | None = None,
    edge: float | None = None,
    corner: Sequence[float] | None = None,
) -> tuple[Line, Line]:
    """The two hinge lines of `flip_turns` (p0, p1 in the base part's frame; arguments as
    there): turn 1 on the base part's edge x = 0, or out on the assembly's outline where it
    overhangs that edge (`profile`); turn 2 at the parts' tips (height ``size[2] +
    stand_off``) along x = ``edge`` (the near bars' outer faces, in the box's corner frame;
    None: 1 mm in), or along the overhang's outline."""
    _, sy, sz = size
    c = np.zeros(3) if corner is None else np.asarray(corner, float)
    # How far the assembly sticks out past the hinge edge x = 0 (under 1 mm: flush).
    out = 0.0 if profile is None else float(np.min(np.asarray(profile)[:, 0])) - c[0]
    x_hinge = out if out < -OVERHANG_TOL else 0.0
    e = 0.001 if edge is None else edge
    if x_hinge < 0.0:  # the assembly lies on its overhang after turn 1
        e = min(e, x_hinge)
    tip = sz + stand_off
    return (
        (np.array([x_hinge, sy, 0.0]) + c, np.array([x_hinge, 0.0, 0.0]) + c),
        (np.array([e, sy, tip]) + c, np.array([e, 0.0, tip]) + c),
    )


def landing(points: np.ndarray, T_body: np.ndarray, turns: Sequence[QuarterTurn]) -> np.ndarray:
    """Where points of the body (n x 3, its frame) end up in the world after the turns, the
    body starting at world pose `T_body`: each turn a rotation by its angle about its hinge
    line, placed where the body lies when that turn begins (the body rigid, resting on
    nothing but the hinges)."""
    T = np.asarray(T_body, float)
    for t in turns:
        c0 = (T @ np.append(t.p0, 1.0))[:3]
        c1 = (T @ np.append(t.p1, 1.0))[:3]
        axis = (c1 - c0) / np.linalg.norm(c1 - c0)
        T = rot4(axis, t.angle, c0) @ T
    return np.asarray(points, float) @ T[:3, :3].T + T[:3, 3]


def reframe(turns: tuple[QuarterTurn, ...], body: str, F: np.ndarray) -> tuple[QuarterTurn, ...]:
    """Turns laid out in a frame `F` of ``body`` (F: that frame in the body's part frame),
    in the body's part frame: the hinge points and the body's own grasps move, grasps on
    other parts (in their frames) stay."""

    def point(p: np.ndarray) -> np.ndarray:
        return (F @ np.append(p, 1.0))[:3]

    return tuple(
        QuarterTurn(
            point(t.p0),
            point(t.p1),
            tuple(
                FlipGrasp(g.part, F @ g.T_part_tcp, g.width)
                if g.part == body
                else replace(g, T_body_tcp=None if g.T_body_tcp is None else F @ g.T_body_tcp)
                for g in t.grasps
            ),
            t.angle,
        )
        for t in turns
    )


__all__ = [
    "FLIP_REACH",
    "FLIP_STAND_OFF",
    "Flip",
    "FlipGrasp",
    "QuarterTurn",
    "Reach",
    "angle_to_goal",
    "assign_sides",
    "resume_at",
    "turned",
    "flip_turns",
    "grasp_miss",
    "hinge_lines",
    "inv",
    "landing",
    "reframe",
]
