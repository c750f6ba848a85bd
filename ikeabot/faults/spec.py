"""Fault specs: `kind=p` per step (or `breakdown=ROBOT@T[:p]`), checked before simulation."""

from __future__ import annotations

import math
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


class FaultSpecError(ValueError):
    """A fault spec that cannot be used; `where` names the offending item."""

    def __init__(self, message: str, where: str) -> None:
        super().__init__(message)
        self.message = message
        self.where = where


@dataclass(frozen=True)
class Breakdown:
    """Robot `robot` stops for good at `at_s` simulated seconds (in a run with probability p)."""

    robot: str
    at_s: float
    p: float = 1.0

    def text(self) -> str:
        return f"{BREAKDOWN}={self.robot}@{self.at_s:g}" + (f":{self.p:g}" if self.p < 1 else "")


@dataclass(frozen=True)
class FaultSpec:
    """Probabilities per step attempt by kind, and the breakdowns."""

    rates: tuple[tuple[str, float], ...] = ()
    breakdowns: tuple[Breakdown, ...] = field(default=())
    #: At most this many injections of each kind in a run (`max=1`; None: no limit).
    limit: int | None = None

    def rate(self, kind: str) -> float:
        return dict(self.rates).get(kind, 0.0)

    @property
    def empty(self) -> bool:
        return not any(p > 0 for _, p in self.rates) and not self.breakdowns

    def text(self) -> str:
        items = [f"{k}={p:g}" for k, p in self.rates] + [b.text() for b in self.breakdowns]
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


def parse_faults(text: str) -> FaultSpec:
    """`drop=0.1,jam=0.1,breakdown=assembler@120` (empty or `none`: no faults)."""
    text = text.strip()
    if text in ("", "none"):
        return FaultSpec()
    rates: dict[str, float] = {}
    breakdowns: list[Breakdown] = []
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
        if kind in rates:
            raise FaultSpecError(f"fault kind `{kind}` given twice", item)
        rates[kind] = _probability(value.strip(), item)
    return FaultSpec(tuple(rates.items()), tuple(breakdowns), limit)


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
        raise FaultSpecError("a breakdown is ROBOT@SECONDS[:PROBABILITY]", item)
    when, colon, prob = rest.partition(":")
    try:
        t = float(when)
    except ValueError:
        raise FaultSpecError(f"`{when}` is not a time in seconds", item) from None
    if not (t >= 0.0) or math.isinf(t):
        raise FaultSpecError(f"breakdown time {when} must be 0 or more seconds", item)
    return Breakdown(robot.strip(), t, _probability(prob, item) if colon else 1.0)
