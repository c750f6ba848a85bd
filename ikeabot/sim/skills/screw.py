"""Screw with the Torq tool, and the thread model of a double screw in its hole.

Thread model: once Place has put the screw tip into the hole (within the capture tolerance),
the screw holds the bar on a helix about the hole axis: a fixed constraint whose relative
pose is ``target @ S(phi)``, S = advance pitch*phi/2pi along the axis and turn phi about it.
The thread's phase makes phi = 0 the seated (blueprint) pose. Only the Torq tool, engaged
around the bar, turns phi down, at its spin rate; when phi reaches 0 the bar is seated and
the thread is replaced by the final fixed attachment.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.robot import TOOL_RING_CENTER, TUCK
from ikeabot.sim.skills.base import (
    Call,
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Skill,
    SkillFailure,
    TcpMove,
    arm_mask,
    arm_target,
)
from ikeabot.sim.skills.grasp import DOWN, UP, level_approach
from ikeabot.sim.thread import ThreadState

if TYPE_CHECKING:
    from ikeabot.sim.bar import BarGeometry
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: The Torq ring goes round a bar at least this far (m) from its hole end.
MIN_RING = 0.02
#: How much lower (m) a hand that ringed a bar high up withdraws.
WITHDRAW_DROP = 0.03


def ring_in_tcp(robot: SimRobot) -> np.ndarray:
    """Where the Torq ring's centre sits in the TCP frame: as grasped when the robot holds
    its tool, else where the tool's frame puts it."""
    if robot.tool_held and robot.grasp is not None:
        return (robot.grasp.T_tcp_part @ np.append(TOOL_RING_CENTER, 1.0))[:3]
    return TOOL_RING_CENTER.copy()


@dataclass
class Spin(Phase):
    """The Torq tool turns the engaged bar until the thread is seated.

    The thread advances every physics substep: a jump of more than about 0.1 rad at once
    makes the constraint drag the (light) table top round with the bar."""

    robot: SimRobot
    thread: ThreadState
    rate: float = 4.0 * math.pi
    name: str = "spin"
    timeout: float = 120.0

    def enter(self, world: World) -> None:
        self._seen = world.time

        def turn(dt: float) -> bool:
            if self.thread.phi <= 0.0 or world.time - self._seen > 3 * world.dt:
                return False  # seated, or the skill stopped driving the tool
            self.thread.turn(world, self.rate * dt)
            self.thread.quasi_static(world)
            return True

        world.substep_hooks.append(turn)

    def update(self, world: World, t: float) -> bool:
        self._seen = world.time
        return self.thread.phi <= 0.0


def _dock_target(r: SimRobot, dz: float) -> IkTarget:
    T = r.dock_pose_world()
    return IkTarget(T[:3, 3] + UP * dz, DOWN, T[:3, 0])


def _at_dock(
    r: SimRobot,
    step: tuple[str, str, str],
    fails: Callable[[], str | None],
    descend_speed: float,
    then: list[tuple[str, PhaseFactory]],
) -> list[tuple[str, PhaseFactory]]:
    """Check (`fails` gives the SkillFailure message, or None), come 2 cm over the robot's
    dock and down onto it at `descend_speed`, then `then`; `step` names the three phases."""
    check_name, pre_name, descend_name = step

    def check(w: World) -> Phase:
        message = fails()
        if message is not None:
            raise SkillFailure(message)
        return Call(lambda w2: None, name="check")

    return [
        (check_name, check),
        (
            pre_name,
            lambda w: JointMove(
                r, _ik(r, _dock_target(r, 0.02)), arm_mask(), speed=0.8, name=pre_name
            ),
        ),
        (
            descend_name,
            lambda w: TcpMove(r, _dock_target(r, 0.0), speed=descend_speed, name=descend_name),
        ),
        *then,
    ]


def tool_phases(r: SimRobot) -> list[tuple[str, PhaseFactory]]:
    """Take the Torq tool off the robot's own dock and carry it folded over the base."""

    def lift_tool(w: World) -> TcpMove:
        T = r.tcp_pose()
        return TcpMove(
            r, IkTarget(T[:3, 3] + UP * 0.02, T[:3, 2], T[:3, 0]), speed=0.05, name="lift_tool"
        )

    def fails() -> str | None:
        if r.tool_held or r.grasp is not None:
            return f"take_tool: {r.name}'s gripper is not free"
        return None

    return _at_dock(
        r,
        ("tool_check", "tool_pre_grasp", "tool_descend"),
        fails,
        0.05,
        [
            ("tool_grasp", lambda w: Fingers(r, 0.005, tool=True, name="tool_grasp")),
            ("tool_undock", lift_tool),
            (
                "tool_carry",
                lambda w: JointMove(
                    r, arm_target(r, TUCK), arm_mask(), speed=0.8, name="tool_carry"
                ),
            ),
        ],
    )


def dock_phases(r: SimRobot) -> list[tuple[str, PhaseFactory]]:
    """Put the Torq tool back on the robot's dock (its magnets take it) and tuck."""

    def dock(w: World) -> Phase:
        if not r.dock_tool(tol=0.012):
            raise SkillFailure("dock_tool: Torq tool not at its dock")
        return Fingers(r, 0.076, name="open")

    def fails() -> str | None:
        return None if r.tool_held else f"dock_tool: {r.name} does not hold its tool"

    return _at_dock(
        r,
        ("dock_check", "dock_pre", "dock_descend"),
        fails,
        0.04,
        [
            ("dock", dock),
            (
                "dock_lift",
                lambda w: TcpMove(r, _dock_target(r, 0.03), speed=0.05, name="dock_lift"),
            ),
            ("tuck", lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck")),
        ],
    )


class TakeTool(Skill):
    """Take the Torq tool from the dock on the robot's own base."""

    name = "take_tool"

    def __init__(self, robot: SimRobot) -> None:
        super().__init__([robot])
        self.robot = robot

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        return tool_phases(self.robot)


class DockTool(Skill):
    """Return the Torq tool to its dock."""

    name = "dock_tool"

    def __init__(self, robot: SimRobot) -> None:
        super().__init__([robot])
        self.robot = robot

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        return dock_phases(self.robot)


class ScrewIn(Skill):
    """With the Torq tool in hand: drive to the engaged bar, ring it, spin it home.

    ``approach`` (world, horizontal) is the direction the tool comes in along; by default
    the one from where the robot stands. Without ``navigate`` the base only repositions in a
    straight line (the robot is already next to the bar)."""

    name = "screw"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        bar: BarGeometry | None = None,
        ring_height: float = 0.15,
        spin_rate: float = 4.0 * math.pi,
        approach: np.ndarray | None = None,
        navigate: bool = True,
        reach_top: float | None = None,
    ) -> None:
        super().__init__([robot])
        from ikeabot.sim.skills.manipulation import LEG

        self.robot, self.part = robot, part
        self.bar = bar or LEG
        self.ring_height, self.spin_rate = ring_height, spin_rate
        self.approach = None if approach is None else np.asarray(approach, float)
        self.navigate = navigate
        #: The highest the level hand reaches (`level_height`); None: no limit. A bar
        #: standing in a hole high up is ringed lower down, nearer its hole end.
        self.reach_top = reach_top
        self.lowered = False  # the ring went lower down the bar (`fit_ring`)

    def fit_ring(self, world: World) -> None:
        """Ring the bar low enough for the level hand to reach (never nearer its hole end
        than `MIN_RING`); SkillFailure if even that is out of reach."""
        if self.reach_top is None:
            return
        over = float(self.ring_target(world, 0.0, self.approach).position[2]) - self.reach_top
        if over <= 0.0:
            return
        self.lowered = True
        if self.ring_height - over < MIN_RING:
            raise SkillFailure(
                f"screw: the Torq ring round {self.part} would be "
                f"{(MIN_RING - self.ring_height + over) * 1000:.0f} mm higher than "
                f"{self.robot.name}'s level hand reaches ({self.reach_top:.3f} m)"
            )
        self.ring_height -= over

    def _axis_point(self, world: World) -> np.ndarray:
        return self.bar.point(world.part_pose(self.part), self.ring_height)

    def ring_target(self, world: World, back: float, a: np.ndarray | None = None) -> IkTarget:
        r = self.robot
        c = self._axis_point(world)
        a, R = level_approach(r, c, a)
        ring = ring_in_tcp(r)
        return IkTarget(c - R @ ring - a * back, a, UP, roll_symmetric=False, roll_weight=1.0)

    def base_goal(self, world: World) -> tuple[float, float, float]:
        from ikeabot.sim.skills.manipulation import base_pose_for

        t = self.ring_target(world, 0.0, self.approach)
        return base_pose_for(t.position, t.approach, 0.48)  # type: ignore[arg-type]

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        th = world.threads.get(self.part)
        if not isinstance(th, ThreadState) or th.seated:
            raise SkillFailure(f"screw: {self.part} is not engaged in a hole")
        self.fit_ring(world)

        def tool_check(w: World) -> Phase:
            if not r.tool_held:
                raise SkillFailure(f"screw: {r.name} does not hold its Torq tool")
            return Call(lambda w2: None, name="tool_check")

        def engage_check(w: World) -> Spin:
            T_leg = w.part_pose(self.part)
            c0, c1 = self.bar.point(T_leg, 0.0), self.bar.point(T_leg, self.bar.length)
            u = (c1 - c0) / np.linalg.norm(c1 - c0)
            d = r.ring_center() - c0
            off = np.linalg.norm(d - u * float(np.dot(d, u)))
            if off > 0.006:
                raise SkillFailure(f"screw: Torq ring {off * 1000:.1f} mm off the bar axis")
            return Spin(r, th, self.spin_rate)

        def withdraw(w: World) -> TcpMove:
            T = r.tcp_pose()
            # a hand at the top of its level reach comes back a little lower (further out
            # the level hand reaches less high)
            drop = UP * (WITHDRAW_DROP if self.lowered else 0.0)
            return TcpMove(
                r,
                IkTarget(T[:3, 3] - T[:3, 2] * 0.1 - drop, T[:3, 2], UP),
                speed=0.15,
                name="withdraw",
            )

        def ring_in(w: World) -> TcpMove:
            body = w.part_body(self.part)
            r.hand_collides(body, False)
            self.at_end(lambda w2: r.hand_collides(body, True))
            return TcpMove(r, self.ring_target(w, 0.0), speed=0.12, name="ring_in")

        from ikeabot.sim.skills.manipulation import nav_phases
        from ikeabot.sim.skills.navigate import BaseMove

        goal = self.base_goal(world)
        if self.navigate:
            move = nav_phases(r, goal, ignore=(self.part,))
        else:
            move = [
                ("reposition", lambda w: BaseMove(r, goal, 0.12, 0.4, tol=0.002, name="reposition"))
            ]
        return [
            ("tool_check", tool_check),
            *move,
            (
                "ring_pre",
                lambda w: JointMove(
                    r, _ik(r, self.ring_target(w, 0.08)), arm_mask(), speed=1.0, name="ring_pre"
                ),
            ),
            ("ring_in", ring_in),
            (
                "ring_fine",
                lambda w: TcpMove(
                    r,
                    _ring_fine(r, self.ring_target(w, 0.0), self, w),
                    speed=0.02,
                    name="ring_fine",
                    pos_tol=0.001,
                ),
            ),
            ("spin", engage_check),
            ("seat", lambda w: Call(lambda w2: th.seat(w2), name="seat")),
            ("withdraw", withdraw),
            (
                "hand_back",
                lambda w: Call(
                    lambda w2: r.hand_collides(w2.part_body(self.part), True), name="hand_back"
                ),
            ),
            (
                "tool_carry",
                lambda w: JointMove(
                    r, arm_target(r, TUCK), arm_mask(), speed=1.0, name="tool_carry"
                ),
            ),
        ]


class Screw(Skill):
    """Take the Torq tool, ring the engaged bar, spin it home, dock the tool (all in one)."""

    name = "screw"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        bar: BarGeometry | None = None,
        ring_height: float = 0.15,
        spin_rate: float = 4.0 * math.pi,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part = robot, part
        self.inner = ScrewIn(robot, part, bar, ring_height, spin_rate, navigate=False)

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        th = world.threads.get(self.part)
        if not isinstance(th, ThreadState) or th.seated:
            raise SkillFailure(f"screw: {self.part} is not engaged in a hole")
        from ikeabot.sim.skills.navigate import BaseMove

        goal = self.inner.base_goal(world)
        reposition = (
            "reposition",
            lambda w: BaseMove(r, goal, 0.12, 0.4, tol=0.002, name="reposition"),
        )
        screw = [ph for ph in self.inner.plan(world) if ph[0] != "reposition"]
        return [reposition, *tool_phases(r)[1:], *screw, *dock_phases(r)[1:]]


def _ring_fine(r: SimRobot, tgt: IkTarget, sk: ScrewIn, w: World) -> IkTarget:
    """Closed loop: move by the measured offset of the ring centre from the bar axis."""
    T_leg = w.part_pose(sk.part)
    c = sk.bar.point(T_leg, sk.ring_height)
    err = c - r.ring_center()
    return IkTarget(
        r.fk(r.q_cmd)[:3, 3] + err, tgt.approach, tgt.roll, roll_symmetric=False, roll_weight=1.0
    )


def _ik(robot: SimRobot, target: IkTarget) -> np.ndarray:
    from ikeabot.sim.skills.base import ik_config

    return ik_config(robot, target)
