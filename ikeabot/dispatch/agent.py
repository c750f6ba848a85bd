"""A robot agent: its own dispatcher loop over its own board, talking over the bus.

Each tick an agent reads the bus, reports its finished step (`Done`, with what the world
shows), starts a claimed step once all its robots are free and the ABPL interpreter finds
its preconditions hold in the tracked state (`Start`), or claims what the greedy rule gives
it (`Claim`). The agent that leads a step executes it through an `Executor` (the
simulation's skills, or fixed durations in tests); partners of a team step just follow.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

from ikeabot.dispatch.assign import RouteModel
from ikeabot.dispatch.board import Board, StepRun
from ikeabot.dispatch.bus import Abort, Bus, Claim, Done, Mailbox, Message, Start, Value
from ikeabot.dispatch.effects import Fluent
from ikeabot.dispatch.plan import DispatchPlan


@dataclass(frozen=True)
class Outcome:
    ok: bool
    message: str = ""
    observed: dict[Fluent, Value] = field(default_factory=dict)
    blocked_by: tuple[str, ...] = ()  # robots in the way that made the step give up


class Executor(Protocol):
    def start(self, run: StepRun, now: float) -> object: ...

    def poll(self, handle: object, now: float) -> Outcome | None: ...


class RobotAgent:
    def __init__(
        self,
        robot: str,
        plan: DispatchPlan,
        bus: Bus,
        executor: Executor,
        max_attempts: int = 3,
        routes: RouteModel | None = None,
    ) -> None:
        self.robot = robot
        self.board = Board(plan, max_attempts, routes)
        self.bus = bus
        self.mail: Mailbox = bus.subscribe()
        self.executor = executor
        self.handle: object | None = None
        self.leading: StepRun | None = None
        self._idle_at = -1  # board version at which there was nothing to do

    def _sync(self) -> None:
        for msg in self.mail.drain():
            self.board.apply(msg)

    def _send(self, msg: Message) -> None:
        self.bus.publish(msg)
        self._sync()

    def tick(self, now: float) -> None:
        if self.handle is not None and self.leading is not None:
            out = self.executor.poll(self.handle, now)
            if out is not None:
                run = self.leading
                self.handle = self.leading = None
                self._send(
                    Done(
                        run.index,
                        self.robot,
                        out.ok,
                        now,
                        out.message,
                        tuple(sorted(out.observed.items())),
                        out.blocked_by,
                    )
                )
        self._sync()
        for _ in range(8):
            if self.board.version == self._idle_at or not self._decide(now):
                self._idle_at = self.board.version
                break

    def _decide(self, now: float) -> bool:
        b = self.board
        if b.aborted is not None or b.finished or not b.idle(self.robot):
            return False
        for j, c in sorted(b.claims.items()):
            if c.lead == self.robot and b.startable(j):
                m = dict(c.robots)
                failing = b.failing(j, m)
                if failing:
                    if not b.running and not any(b.startable(i) for i in b.claims if i != j):
                        self._send(
                            Abort(
                                self.robot,
                                now,
                                f"step {j + 1} "
                                f"`{b.plan.steps[j].text()}`: preconditions do not hold "
                                f"({', '.join(failing)})",
                            )
                        )
                        return True
                    return False
                run = b.concrete(j, m)
                self._send(Start(j, self.robot, now))
                self.leading = run
                self.handle = self.executor.start(run, now)
                return True
        if self.robot in b.robot_claim:
            return False  # waiting for the partners of a claimed team step
        for c in b.choose(now):
            if c.lead == self.robot:
                self._send(c)
                return True
        return False

    @property
    def busy(self) -> bool:
        return self.handle is not None


@dataclass
class Crew:
    """All agents of one run, sharing a bus; `tick` gives each its turn (in a fixed order).
    `routes`: where robots would drive for a step (board rule 8); by default the executor's
    own, when it has a `route` method (the simulation's)."""

    plan: DispatchPlan
    executor: Executor
    bus: Bus = field(default_factory=Bus)
    max_attempts: int = 3
    routes: RouteModel | None = None
    agents: list[RobotAgent] = field(init=False)
    observer: Board = field(init=False)  # a passive replica, for reporting
    _mail: Mailbox = field(init=False)

    def __post_init__(self) -> None:
        if self.routes is None and isinstance(self.executor, RouteModel):
            self.routes = self.executor
        self.agents = [
            RobotAgent(r, self.plan, self.bus, self.executor, self.max_attempts, self.routes)
            for r in self.plan.robots
        ]
        self.observer = Board(self.plan, self.max_attempts)
        self._mail = self.bus.subscribe()

    def tick(self, now: float) -> None:
        for _ in range(4):
            before = len(self.bus.log)
            for a in self.agents:
                a.tick(now)
            if len(self.bus.log) == before:
                break
        for msg in self._mail.drain():
            self.observer.apply(msg)

    @property
    def over(self) -> bool:
        b = self.observer
        return b.finished or b.aborted is not None

    def check_stuck(self, now: float) -> bool:
        """Abort (once) when nothing runs and nothing can start: a deadlock or a dead end."""
        b = self.observer
        if b.stuck() and not any(a.busy for a in self.agents):
            pending = [j + 1 for j, s in enumerate(b.status) if s != "done"]
            self.bus.publish(
                Abort("dispatcher", now, f"no step can start; pending steps {pending}")
            )
            self.tick(now)
            return True
        return False


def run_timed(
    plan: DispatchPlan,
    duration: Callable[[StepRun], float],
    fail: Callable[[StepRun, int], str | Outcome | None] | None = None,
    max_time: float = 1e6,
    max_attempts: int = 3,
    routes: RouteModel | None = None,
) -> Crew:
    """Discrete-event run with fixed step durations (no simulation): tests and estimates.

    `fail(run, attempt)` may return a message to make that attempt fail (or an `Outcome`);
    `routes`: where robots would drive (board rule 8)."""
    ex = TimedExecutor(duration, fail)
    crew = Crew(plan, ex, max_attempts=max_attempts, routes=routes)
    now = 0.0
    crew.tick(now)
    while not crew.over and now <= max_time:
        if not ex.pending:
            if crew.check_stuck(now):
                break
            crew.tick(now)
            if not ex.pending:
                crew.check_stuck(now)
                break
            continue
        now = min(end for end, _, _ in ex.pending.values())
        crew.tick(now)
    return crew


class TimedExecutor:
    """Each step takes `duration(run)`; the world does what the step says (or fails)."""

    def __init__(
        self,
        duration: Callable[[StepRun], float],
        fail: Callable[[StepRun, int], str | Outcome | None] | None = None,
    ) -> None:
        self.duration, self.fail = duration, fail
        self.pending: dict[int, tuple[float, StepRun, int]] = {}
        self.attempts: dict[int, int] = {}
        self._next = 0

    def start(self, run: StepRun, now: float) -> int:
        h = self._next
        self._next += 1
        k = self.attempts.get(run.index, 0) + 1
        self.attempts[run.index] = k
        self.pending[h] = (now + self.duration(run), run, k)
        return h

    def poll(self, handle: object, now: float) -> Outcome | None:
        end, run, k = self.pending[handle]  # type: ignore[index]
        if now + 1e-9 < end:
            return None
        del self.pending[handle]  # type: ignore[arg-type]
        msg = self.fail(run, k) if self.fail else None
        return msg if isinstance(msg, Outcome) else Outcome(msg is None, msg or "")


__all__ = ["Claim", "Crew", "Executor", "Outcome", "RobotAgent", "TimedExecutor", "run_timed"]
