"""Skill state machines and the motion phases they are made of.

A skill is a sequence of named states (phases). The caller drives it one control period at a
time: ``start(world)`` once, then ``tick(world)`` before every ``world.step()``; ``tick``
only sets motor commands, so several skills (one per robot) can run concurrently. The
duration reported is simulated time from start to finish, so it comes out of the motions.
"""

from __future__ import annotations

import enum
import math
from abc import ABC, abstractmethod
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from ikeabot.kinematics.ik import ARM_DOFS, WHOLE_BODY_DOFS, IkOptions, IkTarget, solve_ik
from ikeabot.kinematics.model import ARM_SLICE, BASE_SLICE
from ikeabot.robot.youbot import finger_for_opening
from ikeabot.transforms import frame_from_axes, rot_axis

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World


class SkillStatus(enum.Enum):
    RUNNING = "running"
    SUCCEEDED = "succeeded"
    FAILED = "failed"


@dataclass(frozen=True)
class PhaseRecord:
    name: str
    start: float
    duration: float


@dataclass(frozen=True)
class SkillResult:
    """What a finished skill reports: simulated duration, its states' durations, outcome."""

    skill: str
    robots: tuple[str, ...]
    ok: bool
    start: float
    duration: float
    phases: tuple[PhaseRecord, ...]
    message: str = ""


class SkillFailure(RuntimeError):
    """Raised by a phase that cannot go on (unreachable target, nothing to grasp...)."""


def min_jerk(tau: float) -> tuple[float, float]:
    """Position and velocity (per unit duration) of a minimum-jerk profile at tau in [0, 1]."""
    t = min(max(tau, 0.0), 1.0)
    return 10 * t**3 - 15 * t**4 + 6 * t**5, 30 * t**2 - 60 * t**3 + 30 * t**4


class Phase(ABC):
    """One state of a skill. ``update`` returns True when done; it may raise SkillFailure."""

    name: str = "phase"
    timeout: float = 60.0
    #: The robots of the skill running this phase (set when it starts): partners, not traffic.
    team: tuple[str, ...] = ()

    def enter(self, world: World) -> None:  # noqa: B027 - optional hook
        pass

    @abstractmethod
    def update(self, world: World, t: float) -> bool:
        """Advance one control period; True when the phase is done."""


@dataclass
class Together(Phase):
    """One phase per robot side by side; done when all are. With `inner_timeouts` each
    phase also fails on its own timeout, otherwise only the whole phase's bounds them."""

    phases: list[Phase]
    name: str = "together"
    timeout: float = 120.0
    inner_timeouts: bool = True

    def enter(self, world: World) -> None:
        for ph in self.phases:
            ph.team = self.team
            ph.enter(world)
        self.done = [False] * len(self.phases)

    def update(self, world: World, t: float) -> bool:
        for i, ph in enumerate(self.phases):
            if not self.done[i]:
                if self.inner_timeouts and t > ph.timeout:
                    raise SkillFailure(f"{ph.name}: timed out")
                self.done[i] = ph.update(world, t)
        return all(self.done)


PhaseFactory = Callable[["World"], Phase]


class Skill(ABC):
    """Runs a list of (state name, phase factory) in order; factories see the world then."""

    name = "skill"

    def __init__(self, robots: Sequence[SimRobot]) -> None:
        self.robots = tuple(robots)
        self._plan: list[tuple[str, PhaseFactory]] = []
        self._i = -1
        self._phase: Phase | None = None
        self._t0 = 0.0
        self._phase_t0 = 0.0
        self._records: list[PhaseRecord] = []
        self.status = SkillStatus.RUNNING
        self.result: SkillResult | None = None
        self._at_end: list[Callable[[World], None]] = []

    def at_end(self, fn: Callable[[World], None]) -> None:
        """Run `fn` when the skill ends, however it ends (undo a temporary change)."""
        self._at_end.append(fn)

    @abstractmethod
    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        """The (state name, phase factory) list this skill runs, made when it starts."""

    @property
    def state(self) -> str:
        return (
            self._plan[self._i][0]
            if 0 <= self._i < len(self._plan)
            else ("done" if self.result else "idle")
        )

    @property
    def phase(self) -> Phase | None:
        """The phase running now (None before the start and after the end)."""
        return self._phase

    def start(self, world: World) -> None:
        self._t0 = world.time
        try:
            self._plan = self.plan(world)
            self._i = -1
            self._next(world)
        except SkillFailure as e:
            self._finish(world, False, str(e))

    def _next(self, world: World) -> None:
        if self._phase is not None:
            self._records.append(
                PhaseRecord(self._plan[self._i][0], self._phase_t0, world.time - self._phase_t0)
            )
        self._i += 1
        self._phase = None
        if self._i >= len(self._plan):
            self._finish(world, True, "")
            return
        self._phase = self._plan[self._i][1](world)
        self._phase.team = tuple(r.name for r in self.robots)
        self._phase_t0 = world.time
        self._phase.enter(world)

    def _finish(self, world: World, ok: bool, msg: str) -> None:
        for fn in self._at_end:
            fn(world)
        self._at_end.clear()
        self.status = SkillStatus.SUCCEEDED if ok else SkillStatus.FAILED
        self.result = SkillResult(
            self.name,
            tuple(r.name for r in self.robots),
            ok,
            self._t0,
            world.time - self._t0,
            tuple(self._records),
            msg,
        )
        self._phase = None

    def abort(self, world: World, message: str) -> None:
        """Stop now as failed (the monitor saw the world go wrong); cleanups still run."""
        if self.status is SkillStatus.RUNNING:
            self._finish(world, False, message)

    def tick(self, world: World) -> SkillStatus:
        """Advance by one control period (sets commands; the caller steps the world)."""
        if self.status is not SkillStatus.RUNNING:
            return self.status
        try:
            # Instant phases chain within one tick.
            for _ in range(len(self._plan) + 1):
                ph = self._phase
                if ph is None:
                    break
                t = world.time - self._phase_t0
                if t > ph.timeout:
                    raise SkillFailure(f"{self.state}: timed out after {ph.timeout:.0f} s")
                if not ph.update(world, t):
                    break
                self._next(world)
        except SkillFailure as e:
            if self._phase is not None:
                self._records.append(
                    PhaseRecord(self.state, self._phase_t0, world.time - self._phase_t0)
                )
            self._finish(world, False, str(e))
        return self.status


class Chain(Skill):
    """Skills one after the other as one skill (each plans when it starts); stops at a failure."""

    def __init__(self, name: str, skills: Sequence[Skill]) -> None:
        robots: list[SimRobot] = []
        for sk in skills:
            robots += [r for r in sk.robots if r not in robots]
        super().__init__(robots)
        self.name = name
        self.skills = list(skills)
        self._k = 0

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        return []  # no phases of its own: each chained skill plans when it starts

    @property
    def state(self) -> str:
        if self.result is not None or self._k >= len(self.skills):
            return "done" if self.result else "idle"
        return f"{self.skills[self._k].name}.{self.skills[self._k].state}"

    @property
    def phase(self) -> Phase | None:
        if self.result is not None or self._k >= len(self.skills):
            return None
        return self.skills[self._k].phase

    def start(self, world: World) -> None:
        self._t0 = world.time
        self._k = 0
        self.skills[0].start(world)
        self._advance(world)

    def _advance(self, world: World) -> None:
        while self._k < len(self.skills):
            sk = self.skills[self._k]
            if sk.status is SkillStatus.RUNNING:
                return
            assert sk.result is not None
            self._records += [
                PhaseRecord(f"{sk.name}.{p.name}", p.start, p.duration) for p in sk.result.phases
            ]
            if not sk.result.ok:
                self._finish(world, False, sk.result.message)
                return
            self._k += 1
            if self._k < len(self.skills):
                self.skills[self._k].start(world)
        self._finish(world, True, "")

    def abort(self, world: World, message: str) -> None:
        if self.status is SkillStatus.RUNNING and self._k < len(self.skills):
            self.skills[self._k].abort(world, message)
        super().abort(world, message)

    def tick(self, world: World) -> SkillStatus:
        if self.status is not SkillStatus.RUNNING:
            return self.status
        self.skills[self._k].tick(world)
        self._advance(world)
        return self.status


def run_skills(world: World, skills: Sequence[Skill], max_time: float = 600.0) -> list[SkillResult]:
    """Start the skills together and step the world until every one has finished."""
    for s in skills:
        s.start(world)
    t_end = world.time + max_time
    while any(s.status is SkillStatus.RUNNING for s in skills) and world.time < t_end:
        for s in skills:
            s.tick(world)
        world.step()
    out = []
    for s in skills:
        if s.result is None:
            s._finish(world, False, "did not finish in time")
        out.append(s.result)  # type: ignore[arg-type]
    return out


# -- elementary phases --------------------------------------------------------------------


@dataclass
class Call(Phase):
    """An instantaneous action (create or remove a constraint, record something)."""

    fn: Callable[[World], None]
    name: str = "call"

    def update(self, world: World, t: float) -> bool:
        self.fn(world)
        return True


@dataclass
class Wait(Phase):
    seconds: float
    name: str = "wait"

    def update(self, world: World, t: float) -> bool:
        return t >= self.seconds


@dataclass
class JointMove(Phase):
    """Move joints (any subset of q) along a minimum-jerk profile within the velocity limits."""

    robot: SimRobot
    target: np.ndarray
    mask: np.ndarray | None = None
    speed: float = 0.6
    tol: float = 0.01
    settle: float = 1.5
    name: str = "joint_move"
    timeout: float = 60.0

    def enter(self, world: World) -> None:
        r = self.robot
        self.q0 = r.q_cmd.copy()
        m = np.ones(len(self.q0), bool) if self.mask is None else np.asarray(self.mask, bool)
        m[8:] = False
        self.m = m
        self.q1 = self.q0.copy()
        self.q1[m] = (
            np.asarray(self.target, float)[m] if len(self.target) == len(self.q0) else self.target
        )
        self.q1 = r.model.clip(self.q1)
        dq = np.abs(self.q1 - self.q0)
        self.T = max(1.875 * float(np.max(dq / (r.vmax * self.speed))), 0.05)

    def update(self, world: World, t: float) -> bool:
        s, sd = min_jerk(t / self.T)
        q = self.q0 + s * (self.q1 - self.q0)
        qd = (sd / self.T) * (self.q1 - self.q0) if t < self.T else np.zeros_like(q)
        q[8:] = self.robot.q_cmd[8:]
        qd[8:] = 0.0
        self.robot.command(q, qd)
        if t < self.T:
            return False
        err = np.abs(self.robot.q() - self.q1)[self.m]
        return bool(np.all(err < self.tol)) or t > self.T + self.settle


def _rotation_for(R0: np.ndarray, target: IkTarget) -> np.ndarray:
    """The full rotation to aim for: given, from approach + roll, or minimal from R0."""
    if target.rotation is not None:
        return np.asarray(target.rotation, float)
    a1 = np.asarray(target.approach if target.approach is not None else R0[:, 2], float)
    a1 = a1 / np.linalg.norm(a1)
    if target.roll is not None:
        x1 = np.asarray(target.roll, float)
        x1 = x1 - a1 * float(np.dot(x1, a1))
        if target.roll_symmetric and float(np.dot(x1, R0[:, 0])) < 0:
            x1 = -x1
        return frame_from_axes(x1, a1)
    a0 = R0[:, 2]
    c = np.cross(a0, a1)
    s = np.linalg.norm(c)
    ang = math.atan2(s, float(np.dot(a0, a1)))
    if s < 1e-9:
        return R0.copy() if ang < 1e-6 else rot_axis(R0[:, 0], ang) @ R0
    return rot_axis(c / s, ang) @ R0


@dataclass
class TcpMove(Phase):
    """Move the TCP along a straight line (slerped orientation), IK at every period.

    ``target`` is an IkTarget or a function of the world giving one (for closed-loop moves).
    With ``whole_body`` the base joints take part; otherwise only the arm moves.
    """

    robot: SimRobot
    target: IkTarget | Callable[[World], IkTarget]
    speed: float = 0.10
    ang_speed: float = 0.8
    whole_body: bool = False
    pos_tol: float = 0.002
    settle: float = 1.5
    name: str = "tcp_move"
    timeout: float = 60.0

    def enter(self, world: World) -> None:
        r = self.robot
        self.tgt = self.target(world) if callable(self.target) else self.target
        T0 = r.fk(r.q_cmd)
        self.p0, self.R0 = T0[:3, 3].copy(), T0[:3, :3].copy()
        self.p1 = np.asarray(self.tgt.position, float)
        self.R1 = _rotation_for(self.R0, self.tgt)
        self.w = pin.log3(self.R0.T @ self.R1)
        dist = float(np.linalg.norm(self.p1 - self.p0))
        ang = float(np.linalg.norm(self.w))
        self.T = max(1.875 * max(dist / self.speed, ang / self.ang_speed), 0.1)
        dofs = WHOLE_BODY_DOFS if self.whole_body else ARM_DOFS
        self.opts = IkOptions(dofs=dofs, max_iter=25, joint_cost={0: 3.0, 1: 3.0, 2: 3.0})
        # Solve the end point first so that an unreachable goal fails before moving.
        self.q_end = self._solve(
            r.q_cmd, 1.0, IkOptions(dofs=dofs, max_iter=300, joint_cost={0: 3.0, 1: 3.0, 2: 3.0})
        )
        self.q_prev = r.q_cmd.copy()
        # Where the end configuration puts the TCP and how far that misses the goal (a 6-D
        # goal for the 5-joint arm is a least-squares compromise): no waiting brings the TCP
        # closer to the goal than that, so past `pos_tol` the move waits for that point.
        self.p_end = r.fk(self.q_end)[:3, 3]
        self.reach_err = float(np.linalg.norm(self.p_end - self.p1))

    def _target_at(self, s: float) -> IkTarget:
        R = self.R0 @ pin.exp3(self.w * s)
        pos = self.p0 + s * (self.p1 - self.p0)
        if self.tgt.rotation is not None:
            return IkTarget(pos, rotation=R)
        roll = R[:, 0] if self.tgt.roll is not None else None
        return IkTarget(pos, R[:, 2], roll, roll_weight=self.tgt.roll_weight)

    def _solve(self, q: np.ndarray, s: float, opts: IkOptions) -> np.ndarray:
        res = solve_ik(self.robot.model, q, self._target_at(s), opts)
        if s >= 1.0 and (res.position_error > 0.01 or res.axis_error > 0.05):
            raise SkillFailure(
                f"{self.name}: target out of reach (err {res.position_error * 1000:.0f} mm)"
            )
        return res.q

    def update(self, world: World, t: float) -> bool:
        r = self.robot
        s, sd = min_jerk(t / self.T)
        q = self._solve(self.q_prev, s, self.opts) if t < self.T else self.q_end
        q[8:] = r.q_cmd[8:]
        qd = (q - self.q_prev) / world.dt if t < self.T else np.zeros_like(q)
        qd[8:] = 0.0
        self.q_prev = q.copy()
        r.command(q, qd)
        if t < self.T:
            return False
        tcp = r.tcp_pose()[:3, 3]
        goal = self.p1 if self.reach_err < self.pos_tol else self.p_end
        return bool(np.linalg.norm(tcp - goal) < self.pos_tol) or t > self.T + self.settle


@dataclass
class Fingers(Phase):
    """Open to a width, or close on a part until both pads touch it, then make the grasp."""

    robot: SimRobot
    width: float
    grasp: str | None = None
    tool: bool = False
    speed: float = 0.04
    squeeze: float = 0.002
    name: str = "fingers"
    timeout: float = 8.0

    def enter(self, world: World) -> None:
        self.q0 = float(self.robot.q_cmd[8])
        self.q1 = finger_for_opening(self.width)
        self.T = max(abs(self.q1 - self.q0) / self.speed, 0.05)
        self.held_since: float | None = None

    def update(self, world: World, t: float) -> bool:
        r = self.robot
        s = min(t / self.T, 1.0)
        if self.held_since is None:
            r.command_fingers(self.q0 + s * (self.q1 - self.q0))
        if self.grasp is None and not self.tool:
            return s >= 1.0 and abs(r.finger_q() - self.q1) < 0.002
        if self.held_since is None:
            ok = r.try_grasp_tool() if self.tool else r.try_grasp(self.grasp)  # type: ignore[arg-type]
            if ok:
                self.held_since = t
                r.command_fingers(max(r.finger_q() - self.squeeze, 0.0))
            elif s >= 1.0 and t > self.T + 0.5:
                raise SkillFailure(
                    f"{self.name}: fingers closed without holding {self.grasp or 'the tool'}"
                )
            return False
        return t - self.held_since > 0.3


@dataclass
class Release(Phase):
    """Open the fingers and drop the grasp constraint."""

    robot: SimRobot
    width: float = 0.076
    name: str = "release"
    timeout: float = 5.0

    def enter(self, world: World) -> None:
        self.robot.release()
        self.inner = Fingers(self.robot, self.width)
        self.inner.enter(world)

    def update(self, world: World, t: float) -> bool:
        return self.inner.update(world, t)


def arm_target(robot: SimRobot, arm: Sequence[float]) -> np.ndarray:
    q = robot.q_cmd.copy()
    q[ARM_SLICE] = arm
    return q


def arm_mask() -> np.ndarray:
    m = np.zeros(10, bool)
    m[ARM_SLICE] = True
    return m


def base_mask() -> np.ndarray:
    m = np.zeros(10, bool)
    m[BASE_SLICE] = True
    return m


@dataclass
class SeqPhase(Phase):
    """Several phases run back to back as one state (built lazily)."""

    parts: list[PhaseFactory] = field(default_factory=list)
    name: str = "sequence"
    timeout: float = 120.0

    def enter(self, world: World) -> None:
        self.i = 0
        self.cur: Phase | None = None
        self.t0 = 0.0

    def update(self, world: World, t: float) -> bool:
        while self.i < len(self.parts):
            if self.cur is None:
                self.cur = self.parts[self.i](world)
                self.cur.team = self.team
                self.cur.enter(world)
                self.t0 = t
            if t - self.t0 > self.cur.timeout:
                raise SkillFailure(f"{self.cur.name}: timed out")
            if not self.cur.update(world, t - self.t0):
                return False
            self.cur = None
            self.i += 1
        return True


def arm_seeds(robot: SimRobot, q: np.ndarray, position: np.ndarray) -> list[np.ndarray]:
    """IK seeds: the current command plus the arm turned towards the target, bent forward
    and over the top (the youBot's joint 1 cannot point straight back)."""
    out = [q.copy()]
    bx, by, byaw = q[0], q[1], q[2]
    d = np.asarray(position[:2], float) - np.array([bx, by])
    local = np.array(
        [
            math.cos(byaw) * d[0] + math.sin(byaw) * d[1],
            -math.sin(byaw) * d[0] + math.cos(byaw) * d[1],
        ]
    )
    az = math.atan2(local[1], local[0] - 0.167)
    for over in (False, True):
        s = q.copy()
        a = az + math.pi if over else az
        a = (a + math.pi) % (2 * math.pi) - math.pi
        s[3] = 2.9496 - a
        s[4:8] = (
            (1.1345 - 0.6, -2.5482 - 0.6, 1.789, 2.9234)
            if over
            else (1.7345, -1.7482, 1.789, 2.9234)
        )
        out.append(robot.model.clip(s))
        s2 = s.copy()
        s2[7] = 2.9234 + (math.pi / 2 if s[7] < 2.9 else -math.pi / 2)
        out.append(robot.model.clip(s2))
    for arm in ((2.94, 0.82, -3.8, 0.2, 1.33), (2.94, 0.82, -3.8, 0.2, 4.47)):  # over the top, down
        s3 = q.copy()
        s3[ARM_SLICE] = arm
        out.append(s3)
    return out


def ik_config(
    robot: SimRobot, target: IkTarget, q: np.ndarray | None = None, whole_body: bool = False
) -> np.ndarray:
    """A configuration reaching ``target`` (several seeds); SkillFailure if none does."""
    from ikeabot.kinematics.ik import solve_ik_multi

    q0 = robot.q_cmd.copy() if q is None else q
    opts = IkOptions(
        dofs=WHOLE_BODY_DOFS if whole_body else ARM_DOFS,
        max_iter=300,
        joint_cost={0: 3.0, 1: 3.0, 2: 3.0},
    )
    res = solve_ik_multi(robot.model, arm_seeds(robot, q0, target.position), target, opts)
    if res.position_error > 0.003 or res.axis_error > 0.02:
        raise SkillFailure(
            f"no IK solution (err {res.position_error * 1000:.0f} mm, {res.axis_error:.2f} rad)"
        )
    return res.q


def move_to(
    robot: SimRobot,
    target: IkTarget,
    speed: float = 0.6,
    name: str = "move_to",
    whole_body: bool = False,
) -> PhaseFactory:
    """Joint-space move to an IK solution for ``target`` (solved when the state starts)."""

    def make(world: World) -> Phase:
        q = ik_config(robot, target, whole_body=whole_body)
        mask = arm_mask() if not whole_body else arm_mask() | base_mask()
        return JointMove(robot, q, mask, speed=speed, name=name)

    return make
