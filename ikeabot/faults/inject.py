"""Making the drawn faults happen in the pybullet world (never in the planner's books).

The executor tells the injector when a step attempt starts (`begin`) and calls `tick` every
control period. Faults act on the simulation only: a grasp constraint removed while the
fingers stay closed (drop, slip), a thread that stops turning (jam), a placement target
offset from the hole as the robot perceives it (noise, offhole), a robot whose motors stop
for good (breakdown). Finding out is the monitor's job.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.faults.plan import FaultPlan
from ikeabot.transforms import trans

if TYPE_CHECKING:
    from ikeabot.dispatch import StepRun
    from ikeabot.faults.spec import Trigger
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: Perception noise: standard deviation (m) of the hole position a robot sees, across the axis.
NOISE_SIGMA = 0.0012
#: A placement off its hole: this far (m) across the axis, in a random direction.
OFFHOLE_RANGE = (0.006, 0.012)
#: A drop happens this long (s) after the robot has the part in its gripper.
DROP_DELAY = (0.5, 5.0)
#: A slipping bar pivots out of the fingers about their closing axis at this rate (rad/s).
SLIP_SPIN = (2.0, 4.0)
#: A broken-down robot's fingers fall open this wide (m).
SLACK_OPENING = 0.076
#: A jam stops the screw after this fraction of the turns it had left.
JAM_FRACTION = (0.2, 0.8)


@dataclass
class _Pending:
    """A time-triggered fault armed for one running step attempt."""

    kind: str
    step: str
    robots: tuple[str, ...]
    part: str
    delay: float
    choice: float
    since: float | None = None
    phase: Trigger | None = None  # a forced fault waits for its trigger's phase


@dataclass
class _Event:
    """A breakdown tied to an event: `since` is when the event was first seen."""

    robot: str
    on: Trigger
    since: float | None = None


#: What the executor tells `Injector.tick` about each running step: (run, library skill
#: kind, current state).
Running = Mapping[object, tuple["StepRun", str, str]]


@dataclass
class Injector:
    """The fault plan applied to one run's world and robots."""

    plan: FaultPlan
    robots: dict[str, SimRobot]
    t0: float = 0.0
    attempts: dict[str, int] = field(default_factory=dict)
    pending: dict[object, _Pending] = field(default_factory=dict)
    broken: set[str] = field(default_factory=set)
    offsets: dict[tuple[str, str], np.ndarray] = field(default_factory=dict)
    _breakdowns: list[tuple[str, float]] = field(default_factory=list)
    _events: list[_Event] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._breakdowns = sorted(self.plan.breakdowns(), key=lambda b: b[1])
        self._events = [_Event(r, on) for r, on in self.plan.triggered_breakdowns()]

    # ---- step attempts ----
    def begin(self, run: StepRun, kind: str, now: float) -> int:
        """A step attempt starts: count it, return its attempt number."""
        where = run.step.text()
        k = self.attempts.get(where, 0) + 1
        self.attempts[where] = k
        return k

    def perceive(self, run: StepRun, attempt: int, now: float) -> None:
        """Draw this place attempt's perception error: noise, or a placement off the hole
        (offsets across the part's axis, in the part's frame)."""
        where = run.step.text()
        part = str(run.args.get("part", ""))
        offset = np.zeros(3)
        g = self._draw("offhole", run, "place", part, attempt)
        if g is not None:
            ang = g.uniform(0, 2 * np.pi)
            r = g.uniform(*OFFHOLE_RANGE)
            offset += (0.0, r * np.cos(ang), r * np.sin(ang))
            self.plan.record("offhole", now, where, f"placed {r * 1000:.1f} mm off the hole")
        g = self._draw("noise", run, "place", part, attempt)
        if g is not None:
            d = g.normal(0.0, NOISE_SIGMA, 2)
            offset += (0.0, d[0], d[1])
            self.plan.record(
                "noise", now, where, f"hole seen {np.hypot(*d) * 1000:.1f} mm from where it is"
            )
        key = (run.robots[0], part)
        if offset.any():
            self.offsets[key] = offset
        else:
            self.offsets.pop(key, None)

    def seen(self, robot: str, part: str, target: np.ndarray) -> np.ndarray:
        """`target` as `robot` perceives it while it places `part`."""
        off = self.offsets.get((robot, part))
        return target if off is None else target @ trans(*off)

    def _draw(
        self, fault: str, run: StepRun, kind: str, part: str, attempt: int
    ) -> np.random.Generator | None:
        """A generator for the fault's magnitudes when `fault` is forced at this step (an
        event) or drawn for this attempt, else None."""
        where = run.step.text()
        if self.plan.forced(fault, run.action, kind, part) is not None:
            return self.plan.rng(fault, where, attempt)
        return self.plan.fires(fault, where, attempt)

    def arm(self, handle: object, run: StepRun, kind: str, attempt: int, world: World) -> None:
        """Time-triggered faults of this attempt (drop, jam, slip)."""
        where = run.step.text()
        part = str(run.args.get("part", ""))
        if kind in ("pick_up", "hand_off") and part:
            on = self.plan.forced("drop", run.action, kind, part)
            if on is not None:  # forced: at the trigger's phase, after its delay
                g = self.plan.rng("drop", where, attempt)
                self.pending[handle] = _Pending(
                    "drop", where, run.robots, part, on.delay, g.random(), phase=on
                )
                return
            g = self.plan.fires("drop", where, attempt)
            if g is not None:
                self.pending[handle] = _Pending(
                    "drop", where, run.robots, part, g.uniform(*DROP_DELAY), g.random()
                )
        elif kind == "screw" and part:
            g = self._draw("jam", run, kind, part, attempt)
            th = world.threads.get(part)
            if g is not None and th is not None and hasattr(th, "jam_at"):
                th.jam_at = th.phi * (1.0 - g.uniform(*JAM_FRACTION))
                self.plan.record(
                    "jam", world.time, where, f"jams {th.jam_at / (2 * np.pi):.1f} turns short"
                )
        elif kind == "team":
            on = self.plan.forced("slip", run.action, kind, part)
            g = (
                self.plan.rng("slip", where, attempt)
                if on
                else self.plan.fires("slip", where, attempt)
            )
            if g is not None:
                self.pending[handle] = _Pending(
                    "slip", where, run.robots, "", on.delay if on else 0.0, g.random(), phase=on
                )

    def end(self, handle: object) -> None:
        self.pending.pop(handle, None)

    # ---- every control period ----
    def tick(self, world: World, running: Running | None = None) -> list[str]:
        """Fire what is due; returns the robots that broke down in this period. `running`:
        the steps running now (for faults tied to a step's phase)."""
        running = running or {}
        for handle, pend in list(self.pending.items()):
            state = running[handle][2] if handle in running else ""
            if (pend.phase is None or pend.phase.at(state)) and self._fire(pend, world):
                del self.pending[handle]
        down = []
        due = []
        while self._breakdowns and world.time - self.t0 >= self._breakdowns[0][1]:
            due.append((self._breakdowns.pop(0)[0], "stops for good"))
        for ev in list(self._events):
            if ev.since is None and any(
                ev.on.names(run.action, kind, str(run.args.get("part", ""))) and ev.on.at(state)
                for run, kind, state in running.values()
            ):
                ev.since = world.time
            if ev.since is not None and world.time - ev.since >= ev.on.delay - 1e-9:
                self._events.remove(ev)
                due.append((ev.robot, f"stops for good (at {ev.on.when()})"))
        for name, detail in due:
            if name in self.robots and name not in self.broken:
                self.broken.add(name)
                down.append(name)
                self.plan.record("breakdown", world.time, name, detail)
        return down

    def let_fall(self, robot: SimRobot, world: World) -> str | None:
        """A broken-down robot's gripper goes slack: its fingers open and what it held falls
        where it falls, tipping over (a sudden stop: nobody puts it down)."""
        if robot.holding is None or robot.tool_held:
            return None
        axis = robot.tcp_pose()[:3, 1]
        part = robot.release()
        robot.open_to(SLACK_OPENING)  # else friction of closed pads holds the part up
        if part is not None:
            _pivot(world, part, axis, SLIP_SPIN[0])
        return part

    def _fire(self, pend: _Pending, world: World) -> bool:
        robots = [self.robots[r] for r in pend.robots if r in self.robots]
        if pend.kind == "drop":
            holder = next((r for r in robots if r.holding == pend.part), None)
            if holder is None:
                return False
            if pend.since is None:
                pend.since = world.time
            if world.time - pend.since < pend.delay - 1e-9:
                return False
            axis = holder.tcp_pose()[:3, 1]  # the fingers close along the TCP's y axis
            holder.release()  # the constraint goes, the fingers stay closed: a slip
            _pivot(
                world, pend.part, axis, SLIP_SPIN[0] + pend.choice * (SLIP_SPIN[1] - SLIP_SPIN[0])
            )
            self.plan.record("drop", world.time, pend.step, f"{holder.name} drops {pend.part}")
            return True
        # slip: as soon as every robot of the team has its grip (and the trigger's delay has
        # passed since), one of them loses it
        if robots and all(r.holding is not None for r in robots):
            if pend.since is None:
                pend.since = world.time
            if world.time - pend.since < pend.delay - 1e-9:
                return False
            r = robots[min(int(pend.choice * len(robots)), len(robots) - 1)]
            part = r.release()
            self.plan.record("slip", world.time, pend.step, f"{r.name}'s grip on {part} slips")
            return True
        return False


def _pivot(world: World, part: str, axis: np.ndarray, rate: float) -> None:
    """Give a released part the spin of a bar pivoting out of the fingers about `axis`."""
    import pybullet as pb

    body = world.part_body(part)
    v, w = pb.getBaseVelocity(body, physicsClientId=world.client)
    w = np.asarray(w) + rate * np.asarray(axis) / np.linalg.norm(axis)
    pb.resetBaseVelocity(body, list(v), list(w), physicsClientId=world.client)
