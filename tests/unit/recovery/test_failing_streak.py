"""A step that fails on and on across re-plans, each time a little differently, ends in a
verdict that names it (not at the run's time limit); a run out of time says why."""

from __future__ import annotations

from dataclasses import dataclass

from ikeabot.recovery.streak import MAX_IN_A_ROW, failing_streak, out_of_time

FLIP = "step flip_table(robot, leg, table_top) where robot[0] = assembler, robot[1] = deliverer;"
WAYS = (
    "flip: fingers closed without holding leg[2]",
    "turn0_approach: timed out",
    "navigate: no collision-free path",
    "flip: assembler reached a joint limit at 0 deg",
)


@dataclass
class _Event:
    text: str
    ok: bool
    message: str = ""


def _failures(n: int, text: str = FLIP) -> list[_Event]:
    return [_Event(text, False, WAYS[k % len(WAYS)]) for k in range(n)]


def test_a_step_failing_nine_times_in_a_row_in_four_ways_is_a_verdict() -> None:
    streak = failing_streak(_failures(MAX_IN_A_ROW))
    assert streak is not None and streak.text == FLIP
    text = streak.verdict()
    assert f"failed {MAX_IN_A_ROW} times in a row" in text
    assert "4 different failures" in text and all(w in text for w in WAYS)


def test_fewer_failures_or_a_success_between_is_no_verdict() -> None:
    assert failing_streak(_failures(MAX_IN_A_ROW - 1)) is None
    done = _Event(FLIP, True)
    assert failing_streak([*_failures(5), done, *_failures(MAX_IN_A_ROW - 1)]) is None


def test_other_steps_between_do_not_break_the_streak_but_held_attempts_do_not_count() -> None:
    other = _Event("step screw(assembler, leg[2]);", True)
    held = _Event(FLIP, False, "navigate: assembler_2 in the way (held until step 3 ends)")
    events = []
    for e in _failures(MAX_IN_A_ROW - 1):
        events += [e, other, held]
    assert failing_streak(events) is None
    streak = failing_streak([*events, *_failures(1)])
    assert streak is not None and len(streak.messages) == MAX_IN_A_ROW


def test_a_run_out_of_time_names_its_last_failure() -> None:
    assert out_of_time(900.0, []) == "out of time (900 s simulated) before the recipe was done"
    text = out_of_time(900.0, [*_failures(2), _Event("step dock_tool(assembler);", True)])
    assert text.endswith(f"the last failure: `{FLIP}`: {WAYS[1]}")
