"""A step that keeps failing: the verdict instead of the time limit.

The dispatcher retries a failed step (3 attempts), then the loop re-plans (6 re-plans at
most), and a re-plan whose start repeats the last one's is a verdict (`ReplanStart`). A
step whose failures differ a little each time (the world moved a few centimetres, another
phase gave up) passes that test and could go on failing until the run's time limit, with
no verdict to say why. `failing_streak` finds the step that failed `MAX_IN_A_ROW` times in
a row across the plans (the same step: its text, robots included), so the run stops with a
verdict that names it and how it failed.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Protocol

#: Failures in a row of one step, across re-plans, after which the run stops: three plans'
#: attempts (the dispatcher's 3 each). A fault drawn per attempt (a slip, a jam, p <= 0.1)
#: fails a step nine times in a row with a chance below 1e-9.
MAX_IN_A_ROW = 9
#: A step held for a busy robot in its way (`Board`, rule 6) did not fail.
HELD = "(held until step"


class _Event(Protocol):
    text: str
    ok: bool
    message: str


@dataclass(frozen=True)
class Streak:
    """One step's failures in a row: its text and their messages, oldest first."""

    text: str
    messages: tuple[str, ...]

    def verdict(self) -> str:
        ways = list(dict.fromkeys(self.messages))
        shown = "; ".join(ways[:4]) + (f"; and {len(ways) - 4} more" if len(ways) > 4 else "")
        return (
            f"`{self.text}` failed {len(self.messages)} times in a row across re-plans "
            f"({len(ways)} different failures: {shown})"
        )


def failing_streak(events: Iterable[_Event], limit: int = MAX_IN_A_ROW) -> Streak | None:
    """The step whose last `limit` or more ends were failures (none done in between), in the
    order of `events` (every dispatch's, in time); None when no step has failed so often."""
    runs: dict[str, list[str]] = {}
    for e in events:
        if e.ok:
            runs.pop(e.text, None)
        elif HELD not in e.message:
            runs.setdefault(e.text, []).append(e.message)
    worst = max(runs.items(), key=lambda kv: len(kv[1]), default=None)
    if worst is None or len(worst[1]) < limit:
        return None
    return Streak(worst[0], tuple(worst[1]))


def out_of_time(limit: float, events: Iterable[_Event]) -> str:
    """The verdict of a run that reached its time limit unfinished: the limit and the last
    failure, if any (a run never just stops)."""
    failed = [e for e in events if not e.ok and HELD not in e.message]
    text = f"out of time ({limit:.0f} s simulated) before the recipe was done"
    if not failed:
        return text
    last = failed[-1]
    return f"{text}; the last failure: `{last.text}`: {last.message}"
