"""Faults tied to events reach the injector at that event (no simulation: the injector's
bookkeeping driven by hand-made step states)."""

from __future__ import annotations

from dataclasses import dataclass, field

from ikeabot.faults import FaultPlan, parse_faults
from ikeabot.faults.inject import Injector


@dataclass
class _Step:
    words: str

    def text(self) -> str:
        return self.words


@dataclass
class _Run:
    action: str
    robots: tuple[str, ...]
    args: dict = field(default_factory=dict)

    @property
    def step(self) -> _Step:
        return _Step(f"step {self.action}({', '.join(self.robots)}, {self.args.get('part')});")


@dataclass
class _World:
    time: float = 0.0


def _injector(spec: str) -> Injector:
    robots = {n: object() for n in ("deliverer", "assembler", "assembler_2")}
    return Injector(FaultPlan(parse_faults(spec), 0), robots)  # type: ignore[arg-type]


def test_a_breakdown_at_a_phase_waits_for_it_and_its_delay() -> None:
    inj = _injector("breakdown=assembler_2@place:leg[3]/back_off+0.5")
    w = _World()
    place3 = _Run("place", ("assembler_2",), {"part": "leg[3]"})
    place2 = _Run("place", ("assembler_2",), {"part": "leg[2]"})
    assert inj.tick(w, {1: (place2, "place", "back_off")}) == []  # another part
    w.time = 10.0
    assert inj.tick(w, {2: (place3, "place", "insert")}) == []  # another phase
    w.time = 11.0
    assert inj.tick(w, {2: (place3, "place", "back_off")}) == []  # seen: 0.5 s to go
    w.time = 11.3
    assert inj.tick(w, {}) == []  # the step may end: the event was seen
    w.time = 11.5
    assert inj.tick(w, {}) == ["assembler_2"]
    assert inj.broken == {"assembler_2"}
    ev = inj.plan.injected[-1]
    assert ev.kind == "breakdown" and ev.where == "assembler_2" and ev.t == 11.5
    assert "place/back_off+0.5" in ev.detail
    w.time = 20.0
    assert inj.tick(w, {2: (place3, "place", "back_off")}) == []  # once


def test_a_breakdown_at_a_step_matches_its_library_kind_and_chained_states() -> None:
    inj = _injector("breakdown=assembler@team/lift")
    flip = _Run("flip_table", ("assembler", "deliverer"), {})
    assert inj.tick(_World(1.0), {7: (flip, "team", "grasp")}) == []
    assert inj.tick(_World(2.0), {7: (flip, "team", "flip.lift")}) == ["assembler"]


def test_a_timed_breakdown_is_unchanged() -> None:
    inj = _injector("breakdown=deliverer@5")
    assert inj.tick(_World(4.9), {}) == []
    assert inj.tick(_World(5.0), {}) == ["deliverer"]
