"""Seeded draws: which step attempt gets which fault, the same for the same seed.

A draw is keyed by (seed, kind, step text, attempt), not by the order of calls, so two runs
with one seed inject the same faults into the same step attempts even when re-planning
changes the recipe around them.
"""

from __future__ import annotations

import zlib
from dataclasses import dataclass, field

import numpy as np

from ikeabot.faults.spec import FaultSpec, Trigger


@dataclass(frozen=True)
class FaultEvent:
    """A fault that was injected: kind, simulated time, the step (or robot) and the detail."""

    kind: str
    t: float
    where: str
    detail: str

    def as_json(self, t0: float = 0.0) -> dict:
        return {
            "kind": self.kind,
            "t": round(self.t - t0, 3),
            "where": self.where,
            "detail": self.detail,
        }


@dataclass
class FaultPlan:
    """The spec with a seed: `fires` says whether a kind strikes a step attempt, `rng` gives
    the fault's own magnitudes (offsets, times) from the same key."""

    spec: FaultSpec
    seed: int
    injected: list[FaultEvent] = field(default_factory=list)
    strikes: dict[str, int] = field(default_factory=dict)  # faults drawn, by kind
    used: set[int] = field(default_factory=set)  # forced faults (by index) already given

    def rng(self, kind: str, where: str, attempt: int) -> np.random.Generator:
        key = zlib.crc32(f"{kind}|{where}".encode())
        return np.random.default_rng([self.seed, key, attempt])

    def fires(self, kind: str, where: str, attempt: int) -> np.random.Generator | None:
        """A generator for the fault's magnitudes when `kind` strikes, else None."""
        p = self.spec.rate(kind)
        if p <= 0.0:
            return None
        lim = self.spec.limit
        if lim is not None and self.strikes.get(kind, 0) >= lim:
            return None
        g = self.rng(kind, where, attempt)
        if g.random() >= p:
            return None
        self.strikes[kind] = self.strikes.get(kind, 0) + 1
        return g

    def forced(self, kind: str, action: str, skill: str, part: str) -> Trigger | None:
        """The trigger of a `kind` fault forced at this step (action, library skill kind,
        part), once per run: None when there is none or it was given already."""
        for i, f in enumerate(self.spec.forced):
            if f.kind == kind and i not in self.used and f.on.names(action, skill, part):
                self.used.add(i)
                return f.on
        return None

    def triggered_breakdowns(self) -> list[tuple[str, Trigger]]:
        """(robot, event) of the breakdowns tied to an event."""
        return [(b.robot, b.on) for b in self.spec.breakdowns if b.on is not None]

    def breakdowns(self) -> list[tuple[str, float]]:
        """(robot, time) of the timed breakdowns that happen in this run."""
        out = []
        for b in self.spec.breakdowns:
            if b.on is not None:
                continue
            if b.p >= 1.0 or self.rng("breakdown", b.robot, 0).random() < b.p:
                out.append((b.robot, b.at_s))
        return out

    def record(self, kind: str, t: float, where: str, detail: str) -> None:
        self.injected.append(FaultEvent(kind, t, where, detail))
