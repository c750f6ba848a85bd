"""Messages between robot agents and the in-process bus that carries them.

The bus is a totally ordered broadcast log: every agent reads every message in the same
order, so agents that apply the same deterministic rules to it keep identical views of
the assembly (state machine replication); a claim that loses a race is rejected by all.
Another transport (ROS topics, sockets) only has to keep that total order.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Union

Value = Union[str, bool, None]  # a fluent value on the wire: an object path, a bool or None


@dataclass(frozen=True)
class Claim:
    """`lead` proposes to run `step` with these robots (planned robot -> robot that runs it).

    Robots still busy finishing their current step join when they are done."""

    step: int
    lead: str
    robots: tuple[tuple[str, str], ...]
    t: float


@dataclass(frozen=True)
class Start:
    """The lead saw every robot of its claim free and the preconditions hold: go."""

    step: int
    lead: str
    t: float


@dataclass(frozen=True)
class Done:
    """A step ended. `observed` is what the world shows for the fluents the step touches;
    `blocked_by` names the robots whose being in the way made a failed step give up."""

    step: int
    lead: str
    ok: bool
    t: float
    message: str = ""
    observed: tuple[tuple[tuple[str, str], Value], ...] = ()
    blocked_by: tuple[str, ...] = ()


@dataclass(frozen=True)
class Abort:
    lead: str
    t: float
    reason: str


Message = Union[Claim, Start, Done, Abort]


@dataclass
class Bus:
    """In-process, totally ordered broadcast. Subscribers read the log at their own pace."""

    log: list[Message] = field(default_factory=list)

    def publish(self, msg: Message) -> int:
        self.log.append(msg)
        return len(self.log) - 1

    def subscribe(self) -> Mailbox:
        return Mailbox(self)


@dataclass
class Mailbox:
    bus: Bus
    cursor: int = 0

    def drain(self) -> list[Message]:
        out = self.bus.log[self.cursor :]
        self.cursor = len(self.bus.log)
        return out


def message_json(msg: Message, t0: float = 0.0) -> dict:
    """A message as JSON: steps numbered from 1 as in the recipe, times from `t0`."""
    d = asdict(msg)
    d["kind"] = type(msg).__name__
    d["t"] = round(msg.t - t0, 4)
    if "step" in d:
        d["step"] += 1
    if isinstance(msg, Done):
        d["observed"] = {".".join(k): v for k, v in msg.observed}
    if isinstance(msg, Claim):
        d["robots"] = dict(msg.robots)
    return d
