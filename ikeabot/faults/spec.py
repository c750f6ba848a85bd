"""Fault specs: `kind=p` per step (or `breakdown=ROBOT@T[:p]`), checked before simulation.

A fault can also be tied to an event of the run rather than drawn or timed (`Trigger`):
`drop=leg[2]@hand_off` (the first hand-off of leg[2] drops it), `breakdown=assembler_2@
screw:leg[2]/spin+1` (assembler_2 stops 1 s into the spin of the first screw of leg[2]).
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass, field

#: Fault kinds drawn once per step attempt, and the steps they apply to (library skills).
KINDS: dict[str, tuple[str, ...]] = {
    "noise": ("place",),  # perception noise: the robot sees the hole where it is not
    "drop": ("pick_up", "hand_off"),  # the grasp slips: the part falls in transport or hand-off
    "jam": ("screw",),  # the screw jams before it seats
    "offhole": ("place",),  # the part is placed off its hole
    "slip": ("team",),  # a flip whose grip slips as it takes the load
}
BREAKDOWN = "breakdown"
LIMIT = "max"

#: The default fault model of `ikeabot trials` (docs/faults.md): every kind, and a breakdown
#: of the second assembler at 130 s (after its last placement: the crew can do without
#: it) in one run of five.
DEFAULT_FAULTS = "noise=0.3,drop=0.05,jam=0.08,offhole=0.05,slip=0.1,breakdown=assembler_2@130:0.2"


#: The faults a trigger may delay to a phase of its step (the others act when the step starts).
TIMED = ("drop", "slip")
_NAME = re.compile(r"[A-Za-z_][\w]*")
_PHASE = re.compile(r"[A-Za-z_][\w.]*")


class FaultSpecError(ValueError):
    """A fault spec that cannot be used; `where` names the offending item."""

    def __init__(self, message: str, where: str) -> None:
        super().__init__(message)
        self.message = message
        self.where = where


@dataclass(frozen=True)
class Trigger:
    """A moment named by what the crew does: the first step of `action` (a recipe action, or
    its library skill kind: `pick_up`, `hand_off`, `place`, `screw`, `team`) on `part`
    (empty: any part); with `phase`, once a phase of it of that name starts; `delay`
    simulated seconds after that."""

    action: str
    part: str = ""
    phase: str = ""
    delay: float = 0.0

    def names(self, action: str, kind: str, part: str) -> bool:
        """Whether a step of `action` (library skill `kind`) on `part` is this trigger's."""
        return self.action in (action, kind) and self.part in ("", part)

    def at(self, state: str) -> bool:
        """Whether the step's current state is the trigger's phase (any, without one)."""
        return not self.phase or state == self.phase or state.endswith("." + self.phase)

    def when(self, with_part: bool = False) -> str:
        """ACTION[/PHASE][+SECONDS] (`with_part`: ACTION[:PART][/PHASE][+SECONDS]; else the
        part is written by the caller)."""
        return (
            self.action
            + (f":{self.part}" if with_part and self.part else "")
            + (f"/{self.phase}" if self.phase else "")
            + (f"+{self.delay:g}" if self.delay else "")
        )


@dataclass(frozen=True)
class Forced:
    """Fault `kind` forced once, at the step attempt (or phase) `on` names."""

    kind: str
    on: Trigger

    def text(self) -> str:
        return f"{self.kind}={self.on.part or '*'}@{self.on.when()}"


@dataclass(frozen=True)
class Breakdown:
    """Robot `robot` stops for good at `at_s` simulated seconds (in a run with probability p),
    or, with `on`, at that event."""

    robot: str
    at_s: float
    p: float = 1.0
    on: Trigger | None = None

    def text(self) -> str:
        if self.on is not None:
            return f"{BREAKDOWN}={self.robot}@{self.on.when(with_part=True)}"
        return f"{BREAKDOWN}={self.robot}@{self.at_s:g}" + (f":{self.p:g}" if self.p < 1 else "")


@dataclass(frozen=True)
class FaultSpec:
    """Probabilities per step attempt by kind, and the breakdowns."""

    rates: tuple[tuple[str, float], ...] = ()
    breakdowns: tuple[Breakdown, ...] = field(default=())
    #: At most this many injections of each kind in a run (`max=1`; None: no limit).
    limit: int | None = None
    #: Faults forced once at an event (`drop=leg[2]@hand_off`).
    forced: tuple[Forced, ...] = ()

    def rate(self, kind: str) -> float:
        return dict(self.rates).get(kind, 0.0)

    @property
    def empty(self) -> bool:
        return not any(p > 0 for _, p in self.rates) and not self.breakdowns and not self.forced

    def text(self) -> str:
        items = [f"{k}={p:g}" for k, p in self.rates] + [f.text() for f in self.forced]
        items += [b.text() for b in self.breakdowns]
        if self.limit is not None:
            items.append(f"{LIMIT}={self.limit}")
        return ",".join(items)

    def check_robots(self, robots: Iterable[str]) -> None:
        """A breakdown must name a robot of the crew."""
        crew = list(robots)
        for b in self.breakdowns:
            if b.robot not in crew:
                raise FaultSpecError(
                    f"breakdown names robot `{b.robot}`, not in the crew ({', '.join(crew)})",
                    b.text(),
                )

    def check_events(self, parts: Iterable[str], actions: Iterable[str]) -> None:
        """An event must name a part of the kit and an action of the recipe (or a library
        skill kind)."""
        kit, known = set(parts), set(actions)
        ons = [(f.text(), f.on) for f in self.forced]
        ons += [(b.text(), b.on) for b in self.breakdowns if b.on is not None]
        for where, on in ons:
            if on.action not in known:
                raise FaultSpecError(
                    f"the event names action `{on.action}`, not one of the recipe's "
                    f"({', '.join(sorted(known))})",
                    where,
                )
            if on.part and on.part not in kit:
                raise FaultSpecError(
                    f"the event names part `{on.part}`, not in the kit ({', '.join(sorted(kit))})",
                    where,
                )


def parse_faults(text: str) -> FaultSpec:
    """`drop=0.1,jam=0.1,breakdown=assembler@120` (empty or `none`: no faults)."""
    text = text.strip()
    if text in ("", "none"):
        return FaultSpec()
    rates: dict[str, float] = {}
    breakdowns: list[Breakdown] = []
    forced: list[Forced] = []
    limit: int | None = None
    for item in (s.strip() for s in text.split(",")):
        if not item:
            continue
        kind, eq, value = item.partition("=")
        kind = kind.strip()
        if not eq:
            raise FaultSpecError("expected KIND=VALUE", item)
        if kind == BREAKDOWN:
            breakdowns.append(_breakdown(value.strip(), item))
            continue
        if kind == LIMIT:
            if not value.strip().isdigit() or int(value) < 1:
                raise FaultSpecError("`max` is a whole number of injections, 1 or more", item)
            limit = int(value)
            continue
        if kind not in KINDS:
            known = ", ".join([*KINDS, BREAKDOWN, LIMIT])
            raise FaultSpecError(f"unknown fault kind `{kind}` (known: {known})", item)
        if "@" in value:
            forced.append(_forced(kind, value.strip(), item))
            continue
        if kind in rates:
            raise FaultSpecError(f"fault kind `{kind}` given twice", item)
        rates[kind] = _probability(value.strip(), item)
    return FaultSpec(tuple(rates.items()), tuple(breakdowns), limit, tuple(forced))


def _forced(kind: str, text: str, item: str) -> Forced:
    part, _, when = text.partition("@")
    part = part.strip()
    if not part:
        raise FaultSpecError(f"a forced fault is {kind}=PART@ACTION[/PHASE][+SECONDS]", item)
    on = _trigger(when.strip(), "" if part == "*" else part, item)
    if kind not in TIMED and (on.phase or on.delay):
        raise FaultSpecError(
            f"`{kind}` acts as its step starts: no /PHASE or +SECONDS "
            f"(only {', '.join(TIMED)} and breakdown take them)",
            item,
        )
    return Forced(kind, on)


def _trigger(text: str, part: str, item: str, with_part: bool = False) -> Trigger:
    """ACTION[/PHASE][+SECONDS] on `part` (`with_part`: ACTION[:PART][/PHASE][+SECONDS])."""
    head, plus, delay = text.partition("+")
    action, slash, phase = head.partition("/")
    if with_part:
        action, colon, part = action.partition(":")
        if colon and not part.strip():
            raise FaultSpecError("`:` names no part (ACTION:PART)", item)
    action, phase, part = action.strip(), phase.strip(), part.strip()
    if not _NAME.fullmatch(action):
        raise FaultSpecError(f"`{action}` is not an action name (ACTION[/PHASE][+SECONDS])", item)
    if slash and not _PHASE.fullmatch(phase):
        raise FaultSpecError(f"`{phase}` is not a phase name", item)
    d = _seconds(delay, item, "a delay", "delay") if plus else 0.0
    return Trigger(action, part, phase, d)


def _seconds(text: str, item: str, what: str, named: str) -> float:
    """`text` as 0 or more (finite) seconds; FaultSpecError saying it is not `what` in
    seconds, or that the `named` value must be 0 or more seconds."""
    try:
        t = float(text)
    except ValueError:
        raise FaultSpecError(f"`{text}` is not {what} in seconds", item) from None
    if not (t >= 0.0) or math.isinf(t):
        raise FaultSpecError(f"{named} {text} must be 0 or more seconds", item)
    return t


def _probability(text: str, item: str) -> float:
    try:
        p = float(text)
    except ValueError:
        raise FaultSpecError(f"`{text}` is not a probability", item) from None
    if not (0.0 <= p <= 1.0) or math.isnan(p):
        raise FaultSpecError(f"probability {text} is outside [0, 1]", item)
    return p


def _breakdown(text: str, item: str) -> Breakdown:
    robot, at, rest = text.partition("@")
    if not at or not robot.strip():
        raise FaultSpecError(
            "a breakdown is ROBOT@SECONDS[:PROBABILITY] or ROBOT@ACTION[:PART][/PHASE][+SECONDS]",
            item,
        )
    if _NAME.match(rest.strip()):  # an event: ACTION[:PART][/PHASE][+SECONDS]
        return Breakdown(robot.strip(), 0.0, 1.0, _trigger(rest.strip(), "", item, with_part=True))
    when, colon, prob = rest.partition(":")
    t = _seconds(when, item, "a time", "breakdown time")
    return Breakdown(robot.strip(), t, _probability(prob, item) if colon else 1.0)
