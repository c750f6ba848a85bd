"""`--timeout` and `--memory` values, and the whole-command deadline."""

from __future__ import annotations

import time

import pytest

from abpl.solve.limits import (
    MAX_TIMEOUT_S,
    MIN_MEMORY,
    Deadline,
    TimeLimit,
    armed,
    parse_memory,
    parse_timeout,
)


@pytest.mark.parametrize("text", ["1", "0.5", "60", "1e3", str(MAX_TIMEOUT_S)])
def test_good_timeouts(text: str) -> None:
    assert parse_timeout(text) == float(text)


@pytest.mark.parametrize(
    "text, why",
    [
        ("nan", "finite"),
        ("inf", "finite"),
        ("-inf", "finite"),
        ("1e12", "at most"),
        ("0", "more than 0"),
        ("-1", "more than 0"),
        ("soon", "number of seconds"),
        ("", "number of seconds"),
    ],
)
def test_bad_timeouts_say_why(text: str, why: str) -> None:
    with pytest.raises(ValueError, match=why):
        parse_timeout(text)


@pytest.mark.parametrize(
    "text, size",
    [("1G", 2**30), ("512M", 512 * 2**20), ("1.5G", 3 * 2**29), ("300", 300 * 2**20)],
)
def test_memory_sizes(text: str, size: int) -> None:
    assert parse_memory(text) == size


@pytest.mark.parametrize(
    "text, why",
    [("1K", "at least"), ("lots", "a size such as"), ("-1G", "a size such as"), ("1P", "size")],
)
def test_bad_memory_sizes(text: str, why: str) -> None:
    with pytest.raises(ValueError, match=why):
        parse_memory(text)


def test_memory_beyond_the_machine_is_refused() -> None:
    with pytest.raises(ValueError, match="more than this machine has"):
        parse_memory("100000T")


def test_min_memory_is_accepted() -> None:
    assert parse_memory(f"{MIN_MEMORY // 2**20}M") == MIN_MEMORY


def test_armed_deadline_interrupts_python_code() -> None:
    deadline = Deadline(0.2)
    start = time.monotonic()
    with pytest.raises(TimeLimit), armed(deadline):
        while time.monotonic() - start < 10:
            pass
    assert deadline.passed()


def test_armed_is_a_no_op_without_a_deadline_and_disarms_on_exit() -> None:
    with armed(Deadline(None)):
        pass
    with armed(Deadline(5)):
        pass
    time.sleep(0.01)  # no alarm left behind: nothing raises here
    import signal

    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)


def test_nested_armed_keeps_the_outer_deadline() -> None:
    outer = Deadline(0.2)
    start = time.monotonic()
    with pytest.raises(TimeLimit), armed(outer):
        with armed(Deadline(100)):
            while time.monotonic() - start < 10:
                pass
