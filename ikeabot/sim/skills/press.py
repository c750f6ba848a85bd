"""Press-fit: push a part's dowel end into its hole along the hole's axis until it is seated.

The fit model (`DowelFit`, the press-fit variant `PressSeat` of `ikeabot.sim.seat`): once the
dowel's tip is in the hole's mouth (within the capture tolerance, at most ``reach`` short of
seated), the hole holds the part on its axis with a fixed constraint at
``target @ Trans(h along the part's x)``, h >= 0 the depth still to go. The constraint's force
is capped at the fit's holding force: the hole's friction. A push along the axis harder than
that makes the part slip deeper, and every physics substep the constraint is moved to where
the part now is (never back out, never past h = 0). The robot grasps the part about its axis
and drives its TCP down the axis; the push it needs is read off the grasp constraint, and the
skill stops with a failure when it exceeds ``force_limit`` before the part is seated (a jammed
dowel). Seated, the fit becomes the final rigid attachment. `PressJoins` does the same for a
panel resting on several dowels (`JoinState`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.joins import JoinState
from ikeabot.sim.robot import TUCK
from ikeabot.sim.seat import DEFAULT_HOLD, SEATED_FORCE, PressSeat, pose_in_base
from ikeabot.sim.skills.base import (
    Call,
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Release,
    Skill,
    SkillFailure,
    TcpMove,
    arm_mask,
    arm_target,
    ik_config,
    move_to,
)
from ikeabot.sim.skills.grasp import EdgeGrasp, level_approach
from ikeabot.transforms import inv, rot4, trans

if TYPE_CHECKING:
    from ikeabot.sim.bar import BarGeometry
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World


@dataclass
class DowelFit(PressSeat):
    """A part's dowel end in its hole (the press-fit along the part's own axis, its -x):
    the constraint, the depth to go, seated or not."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    depth: float  # still to go along the part's -x (m)
    hold: float  # the fit's holding force (N)
    cid: int
    seated: bool = False
    #: The part's turn about its own axis as it went in (in its frame; a round dowel goes in
    #: at any angle and keeps it): identity unless engaged with the axis.
    turn: np.ndarray = field(default_factory=lambda: np.eye(4))

    def rel(self, x: float) -> np.ndarray:
        """The part's pose in the base part's frame at depth `x` still to go (0 = seated)."""
        return self.target_in_base @ trans(x, 0.0, 0.0) @ self.turn

    def into(self, world: World) -> np.ndarray:
        """The world direction the part goes in along (its -x)."""
        return -world.part_pose(self.part)[:3, 0]

    def measured(self, world: World) -> np.ndarray:
        """Where the part is, in the seated pose's frame (x: how far it still has to go)."""
        T_rel = pose_in_base(world, self.base_part, self.part)
        return inv(self.target_in_base @ self.turn) @ T_rel

    def measured_depth(self, world: World) -> float:
        return float(self.measured(world)[0, 3])

    @staticmethod
    def engage(
        world: World,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        hold: float = DEFAULT_HOLD,
        capture: float = 0.003,
        reach: float = 0.015,
        axis: tuple[float, float] | None = None,
    ) -> DowelFit:
        """Take a part whose dowel tip is in the hole's mouth (else a SkillFailure). With
        ``axis`` (the part's axis, y and z in its frame, along x) the part may be turned
        about it: the fit keeps the turn."""
        target = np.asarray(target_in_base, float)
        fit = DowelFit(part, base_part, target, 0.0, hold, -1)
        if axis is not None:
            E = fit.measured(world)
            alpha = math.atan2(E[2, 1], E[1, 1])
            fit.turn = rot4((1.0, 0.0, 0.0), alpha, (0.0, *axis))
        E = fit.measured(world)
        lateral = math.hypot(E[1, 3], E[2, 3])
        h = float(E[0, 3])
        if lateral > capture or not -capture <= h <= reach:
            raise SkillFailure(
                f"press: the dowel of {part} is not in its hole's mouth ({lateral * 1000:.1f} mm "
                f"off its axis, {h * 1000:.1f} mm from seated)"
            )
        fit.depth = max(h, 0.0)
        fit._hold(world, "fit", fit.rel(fit.depth), hold)
        world.threads[part] = fit
        return fit


@dataclass
class Push(Phase):
    """Drive the TCP down the part's axis; the fit slips deeper each substep it is pushed.

    Done when the part is seated (within ``seated_tol``); fails as jammed when, for
    ``jam_time`` without the part going deeper, the grasp pushes harder than ``force_limit``
    or the arm stalls (its TCP ``stall_lag`` behind the command: it pushes its hardest; the
    youBot's published efforts give about 26 N down the axis there)."""

    robot: SimRobot
    fit: PressSeat
    speed: float = 0.01
    overshoot: float = 0.004
    force_limit: float = 40.0
    jam_time: float = 0.5
    stall_lag: float = 0.005
    seated_tol: float = 0.0003
    name: str = "push"
    timeout: float = 30.0

    def enter(self, world: World) -> None:
        r, fit = self.robot, self.fit
        self._live = True
        self.peak = 0.0
        self._over_since: float | None = None
        self._depth_then = fit.depth

        def slip(dt: float) -> bool:
            if not self._live or fit.seated:
                return False
            fit.follow(world)
            return True

        world.substep_hooks.append(slip)
        down = fit.into(world)  # into the hole(s)
        T = r.tcp_pose()
        self.move = TcpMove(
            r,
            IkTarget(
                T[:3, 3] + down * (fit.depth + self.overshoot),
                T[:3, 2],
                T[:3, 0],
                roll_symmetric=False,
                roll_weight=1.0,
            ),
            speed=self.speed,
            name="push",
            pos_tol=0.0005,
        )
        self.move.enter(world)
        self.down = down

    def push_force(self, world: World) -> float:
        """The force the grasp passes on to the part (N): the push, and the part's weight."""
        g = self.robot.grasp
        if g is None:
            raise SkillFailure(f"press: {self.robot.name} lost its grasp of {self.fit.part}")
        state = pb.getConstraintState(g.cid, physicsClientId=world.client)
        return float(np.linalg.norm(np.asarray(state[:3])))

    def update(self, world: World, t: float) -> bool:
        fit = self.fit
        f = self.push_force(world)
        self.peak = max(self.peak, f)
        if fit.depth <= self.seated_tol:
            self._live = False
            return True
        r = self.robot
        lag = float(np.linalg.norm(r.fk(r.q_cmd)[:3, 3] - r.tcp_pose()[:3, 3]))
        if f > self.force_limit or lag > self.stall_lag:
            if self._over_since is None or fit.depth < self._depth_then - 1e-4:
                self._over_since, self._depth_then = t, fit.depth
            elif t - self._over_since > self.jam_time:
                self._live = False
                why = (
                    f"push over the {self.force_limit:g} N limit"
                    if f > self.force_limit
                    else f"the arm stalls {lag * 1000:.0f} mm behind its command at {f:.0f} N"
                )
                raise SkillFailure(
                    f"press: {fit.part} jammed {fit.depth * 1000:.1f} mm short of seated ({why})"
                )
        else:
            self._over_since = None
        if self.move.update(world, t):
            self._live = False
            raise SkillFailure(
                f"press: {fit.part} still {fit.depth * 1000:.1f} mm short of seated at the end "
                "of the push"
            )
        return False


class PressFit(Skill):
    """Grasp a part whose dowel end is in its hole, push it home along the axis, let go.

    ``approach`` (world, horizontal) is the direction the gripper comes in along; by default
    the one from where the robot stands."""

    name = "press_fit"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        bar: BarGeometry,
        approach: np.ndarray | None = None,
        grasp_at: float = 0.12,
        hold: float = DEFAULT_HOLD,
        force_limit: float = 40.0,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part, self.base_part, self.bar = robot, part, base_part, bar
        self.target_in_base = np.asarray(target_in_base, float)
        self.approach = None if approach is None else np.asarray(approach, float)
        self.grasp_at, self.hold, self.force_limit = grasp_at, hold, force_limit

    def fit(self, world: World) -> DowelFit:
        fit = world.threads.get(self.part)
        if isinstance(fit, DowelFit) and not fit.seated:
            return fit
        return DowelFit.engage(world, self.part, self.base_part, self.target_in_base, self.hold)

    def grasp_target(self, world: World, back: float) -> IkTarget:
        """Pads across the part about its axis, ``grasp_at`` along it, from the side."""
        r = self.robot
        T = world.part_pose(self.part)
        c = self.bar.point(T, min(self.grasp_at, self.bar.length / 2))
        a, R = level_approach(r, c, self.approach)
        return IkTarget(c - a * back, a, R[:, 0], roll_symmetric=False, roll_weight=1.0)

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        from ikeabot.sim.skills.manipulation import base_pose_for, nav_phases

        r = self.robot
        _gripper_free(r)
        fit = self.fit(world)
        t = self.grasp_target(world, 0.0)
        goal = base_pose_for(t.position, t.approach, 0.48)  # type: ignore[arg-type]
        width = self.bar.width

        def push(w: World) -> Push:
            return Push(r, fit, force_limit=self.force_limit)

        pre_q: list[np.ndarray] = []

        def pre_grasp(w: World) -> JointMove:
            pre_q.append(ik_config(r, self.grasp_target(w, 0.08)))
            return JointMove(r, pre_q[-1], arm_mask(), name="pre_grasp")

        def back_off(w: World) -> JointMove:
            # Back to the pre-grasp configuration (reached on the way in; the part has gone
            # down its hole since, so the gripper comes away clear of it).
            return JointMove(r, pre_q[-1], arm_mask(), name="back_off")

        return [
            *nav_phases(r, goal, ignore=(self.part,)),
            ("pre_grasp", pre_grasp),
            ("open", lambda w: Fingers(r, width + 0.024, name="open")),
            ("reach", lambda w: TcpMove(r, self.grasp_target(w, 0.0), speed=0.05, name="reach")),
            ("grasp", lambda w: Fingers(r, width - 0.012, grasp=self.part, name="grasp")),
            *_home(r, fit, push, back_off),
        ]


class PressJoins(Skill):
    """Press a panel resting on its dowels (`JoinState`) home: take it again by the edge it
    was placed by (`edge`, `inward` in its frame), push it along the holes' axis until every
    pair is seated, let go. The fit gives only to a push harder than its holding force."""

    name = "press_fit"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        edge: tuple[float, float, float],
        inward: tuple[float, float, float],
        thickness: float,
        hold: float = DEFAULT_HOLD,
        force_limit: float = 40.0,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part = robot, part
        self.edge, self.inward = np.asarray(edge, float), np.asarray(inward, float)
        self.thickness, self.hold, self.force_limit = thickness, hold, force_limit

    def joins(self, world: World) -> JoinState:
        state = world.threads.get(self.part)
        if not isinstance(state, JoinState):
            raise SkillFailure(f"press: {self.part} is not resting on its holes")
        return state

    def grasp_target(self, world: World, back: float) -> IkTarget:
        return EdgeGrasp.of(world.part_pose(self.part), self.edge, self.inward).target(back)

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        from ikeabot.sim.skills.manipulation import (
            CARRY_REACH,
            base_pose_for,
            level_back_off,
            nav_phases,
        )

        r = self.robot
        _gripper_free(r)
        state = self.joins(world)
        if state.fastened:
            raise SkillFailure(f"press: {self.part} is already pressed home")
        t = self.grasp_target(world, 0.0)
        goal = base_pose_for(t.position, t.approach, CARRY_REACH)  # type: ignore[arg-type]

        def push(w: World) -> Push:
            state.begin_press(w, self.hold)
            return Push(r, state, force_limit=self.force_limit)

        def reach(w: World) -> TcpMove:
            return TcpMove(r, self.grasp_target(w, 0.0), speed=0.05, whole_body=True, name="reach")

        return [
            *nav_phases(r, goal, ignore=(self.part,)),
            ("open", lambda w: Fingers(r, self.thickness + 0.024, name="open")),
            ("pre_grasp", move_to(r, self.grasp_target(world, 0.08), whole_body=True)),
            ("reach", reach),
            ("grasp", lambda w: Fingers(r, self.thickness - 0.01, grasp=self.part, name="grasp")),
            *_home(r, state, push, lambda w: level_back_off(r)),
        ]


def _gripper_free(r: SimRobot) -> None:
    if r.grasp is not None or r.tool_held:
        raise SkillFailure(f"press: {r.name}'s gripper is not free")


def _home(
    r: SimRobot, fit: PressSeat, push: PhaseFactory, back_off: PhaseFactory
) -> list[tuple[str, PhaseFactory]]:
    """A press's last phases: push the part home, seat it, let go, back off, tuck."""
    return [
        ("push", push),
        ("seat", lambda w: Call(lambda w2: fit.seat(w2), name="seat")),
        ("release", lambda w: Release(r)),
        ("back_off", back_off),
        ("tuck", lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck")),
    ]


__all__ = ["SEATED_FORCE", "DowelFit", "PressFit", "PressJoins", "Push"]
