"""report.json's `phases` of a step event are those of the skill run it reports, also after a
held retry (which counts no attempt: attempt numbers do not index the runs)."""

from __future__ import annotations

from ikeabot.demo.run import _by_index, _phases
from ikeabot.dispatch.board import StepEvent
from ikeabot.sim.skills.base import PhaseRecord, SkillResult


class _Run:
    def __init__(self, index: int) -> None:
        self.index = index


def _result(start: float, phase: str, duration: float, ok: bool) -> SkillResult:
    return SkillResult(
        "screw", ("assembler",), ok, start, duration, (PhaseRecord(phase, start, duration),)
    )


def _event(start: float, end: float, ok: bool, attempt: int) -> StepEvent:
    return StepEvent(
        13, "screw", "step screw(assembler, leg[2]);", ("assembler",), start, end, ok, attempt
    )


def test_phases_after_a_held_retry_are_those_of_their_own_run() -> None:
    # measured shape (seed 7): held (attempt 0), jammed (1), jammed (2), seated (3)
    results = _by_index(
        [
            (_Run(13), _result(101.75, "navigate_coarse", 40.0, False)),
            (_Run(13), _result(157.95, "spin", 23.6, False)),
            (_Run(13), _result(181.58, "ring_fine", 24.7, False)),
            (_Run(13), _result(206.32, "tool_carry", 15.0, True)),
            (_Run(4), _result(206.32, "other", 1.0, True)),
        ]
    )
    events = [
        _event(101.75, 141.78, False, 0),
        _event(157.95, 181.58, False, 1),
        _event(181.58, 206.32, False, 2),
        _event(206.32, 221.32, True, 3),
    ]
    got = [_phases(results, e) for e in events]
    assert got == [
        {"navigate_coarse": 40.0},
        {"spin": 23.6},
        {"ring_fine": 24.7},
        {"tool_carry": 15.0},
    ]


def test_an_event_without_its_run_has_no_phases() -> None:
    assert _phases({}, _event(1.0, 2.0, False, 1)) == {}
