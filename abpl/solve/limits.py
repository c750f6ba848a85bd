"""Time and memory bounds of `abpl solve` (docs/solving.md).

`--timeout S` bounds the whole command: a deadline armed once (SIGALRM, main thread only)
interrupts checking, lowering, lifting or replaying with `TimeLimit`, and every planner child
gets the time that is left. `--memory SIZE` bounds each planner process's address space.
"""

from __future__ import annotations

import contextlib
import math
import os
import re
import signal
import threading
import time

MAX_TIMEOUT_S = 1e6  # about 11.6 days; beyond that a limit is a typo, not a bound
MIN_MEMORY = 64 * 2**20  # the translator (Python) needs about 30 MB of address space to start
ALARM_SLACK_S = 1.0  # the planner's own deadline comes first and leaves its statistics
_UNITS = {"": 2**20, "K": 2**10, "M": 2**20, "G": 2**30, "T": 2**40}


class TimeLimit(BaseException):
    """The `--timeout` deadline passed. A BaseException, so that no `except Exception`
    on the way swallows it; `finally` blocks still clean up."""


class Terminated(BaseException):
    """`abpl` received SIGTERM; raised in the main thread so cleanup runs."""


def parse_timeout(text: str) -> float:
    """`--timeout` value: seconds, finite, > 0 and at most MAX_TIMEOUT_S."""
    try:
        value = float(text)
    except ValueError:
        raise ValueError(f"expected a number of seconds, got `{text}`") from None
    if math.isnan(value) or math.isinf(value):
        raise ValueError(f"must be a finite number of seconds, got `{text}`")
    if value <= 0:
        raise ValueError(f"must be more than 0 seconds, got `{text}`")
    if value > MAX_TIMEOUT_S:
        raise ValueError(f"must be at most {MAX_TIMEOUT_S:g} seconds, got `{text}`")
    return value


def parse_memory(text: str) -> int:
    """`--memory` value in bytes: `4G`, `512M`, `1.5G`; a bare number is MiB."""
    m = re.fullmatch(r"\s*(\d+(?:\.\d+)?)\s*([KMGT]?)(?:i?B)?\s*", text, re.IGNORECASE)
    if not m:
        raise ValueError(f"expected a size such as 2G or 512M, got `{text}`")
    value = int(float(m.group(1)) * _UNITS[m.group(2).upper()])
    if value < MIN_MEMORY:
        raise ValueError(f"must be at least {MIN_MEMORY // 2**20}M, got `{text}`")
    total = physical_memory()
    if total is not None and value > total:
        raise ValueError(f"more than this machine has ({_size(total)}), got `{text}`")
    return value


def physical_memory() -> int | None:
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return None


def default_memory() -> int:
    """Half of the machine's memory (and at least MIN_MEMORY)."""
    total = physical_memory()
    return max(MIN_MEMORY, total // 2) if total else 4 * 2**30


def _size(n: int) -> str:
    return f"{n / 2**30:.1f}G" if n >= 2**30 else f"{n // 2**20}M"


class Deadline:
    """An absolute point in `time.monotonic()` time, or none."""

    def __init__(self, seconds: float | None) -> None:
        self.seconds = seconds
        self.at = None if seconds is None else time.monotonic() + seconds

    def remaining(self) -> float | None:
        return None if self.at is None else max(0.0, self.at - time.monotonic())

    def passed(self) -> bool:
        return self.at is not None and time.monotonic() >= self.at


@contextlib.contextmanager
def armed(deadline: Deadline):
    """Raise TimeLimit in the main thread shortly after `deadline` passes. A no-op off the
    main thread, without a deadline, or inside an enclosing `armed` (which already covers it)."""
    if (
        deadline.at is None
        or threading.current_thread() is not threading.main_thread()
        or signal.getsignal(signal.SIGALRM) is _on_alarm
    ):
        yield
        return

    previous = signal.signal(signal.SIGALRM, _on_alarm)
    signal.setitimer(signal.ITIMER_REAL, (deadline.remaining() or 0.0) + ALARM_SLACK_S)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def _on_alarm(signum, frame) -> None:
    raise TimeLimit()


@contextlib.contextmanager
def sigterm_raises():
    """Within the block, SIGTERM raises Terminated (main thread only), so that `finally`
    blocks kill planner children and remove scratch folders."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return

    def on_term(signum, frame) -> None:
        raise Terminated()

    previous = signal.signal(signal.SIGTERM, on_term)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)
