"""Planner child processes: each in its own process group, bounded, and always killed.

A child runs with `RLIMIT_AS` (the memory bound, as Fast Downward's own driver sets it) and,
on Linux, a parent-death signal, so it cannot outlive a killed `abpl`. Whatever ends the wait
(exit, deadline, an exception, Ctrl-C, SIGTERM turned into an exception), `run_child` kills
the child's whole tree before it returns: SIGTERM to every process group in the tree, then
SIGKILL to what is left after a grace period. The tree is read from /proc, so a grandchild
that started a session of its own (unified-planning's engines do) is found too.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import signal
import subprocess
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

GRACE_S = 0.5  # between SIGTERM and SIGKILL
_BLOCKED = {signal.SIGINT, signal.SIGTERM, signal.SIGALRM}


@dataclass(frozen=True)
class ChildOutcome:
    returncode: int | None  # None: killed at the deadline
    elapsed_s: float

    @property
    def timed_out(self) -> bool:
        return self.returncode is None


def run_child(
    cmd: list[str],
    *,
    cwd: Path,
    log: Path,
    stdin: Path | None = None,
    deadline: float | None = None,
    memory: int | None = None,
    env: dict[str, str] | None = None,
) -> ChildOutcome:
    """Run `cmd` (stdout and stderr appended to `log`) until it exits or `deadline`
    (a `time.monotonic()` value) passes."""
    start = time.monotonic()
    if deadline is not None and deadline <= start:
        return ChildOutcome(None, 0.0)
    with contextlib.ExitStack() as files:
        out = files.enter_context(open(log, "ab"))
        inp = files.enter_context(open(stdin, "rb")) if stdin else subprocess.DEVNULL
        with _signals_blocked():  # no Ctrl-C between starting the child and owning it
            proc = subprocess.Popen(
                cmd,
                cwd=cwd,
                stdin=inp,
                stdout=out,
                stderr=subprocess.STDOUT,
                env=env,
                process_group=0,
                preexec_fn=_child_setup(memory),
            )
    return _wait_and_kill(proc, start, deadline)


def run_forked(
    work: Callable[[], None], *, deadline: float | None = None, memory: int | None = None
) -> ChildOutcome:
    """Run `work()` in a forked copy of this process (POSIX), bounded like `run_child`.
    Its exit code is 0 when `work` returned, 1 when it raised; it reports through files."""
    start = time.monotonic()
    if deadline is not None and deadline <= start:
        return ChildOutcome(None, 0.0)
    setup = _child_setup(memory)
    with _signals_blocked():  # no Ctrl-C between the fork and owning the child
        pid = os.fork()
        if pid == 0:  # the child: never return into the parent's stack
            code = 1
            try:
                os.setpgid(0, 0)
                for sig in _BLOCKED:
                    signal.signal(sig, signal.SIG_DFL)
                setup()
                work()
                code = 0
            except BaseException:  # noqa: BLE001 - reported by the exit code
                code = 1
            finally:
                os._exit(code)
        with contextlib.suppress(OSError):
            os.setpgid(pid, pid)  # also here: the parent may signal before the child ran
    return _wait_and_kill(_Forked(pid), start, deadline)


@contextlib.contextmanager
def scratch_folder():
    """A fresh temporary folder, removed on the way out however the block ends."""
    path = Path(tempfile.mkdtemp(prefix="abpl-solve-"))
    try:
        yield path
    finally:
        with _signals_blocked():
            shutil.rmtree(path, ignore_errors=True)


def _wait_and_kill(proc, start: float, deadline: float | None) -> ChildOutcome:
    try:
        wait = None if deadline is None else max(0.0, deadline - time.monotonic())
        try:
            code = proc.wait(wait)
        except subprocess.TimeoutExpired:
            code = None
        return ChildOutcome(code, time.monotonic() - start)
    finally:
        with _signals_blocked():
            kill_tree(proc)


class _Forked:
    """The part of `subprocess.Popen`'s interface that `kill_tree` needs, for a fork."""

    def __init__(self, pid: int) -> None:
        self.pid = pid
        self.returncode: int | None = None

    def poll(self) -> int | None:
        if self.returncode is None:
            try:
                done, status = os.waitpid(self.pid, os.WNOHANG)
            except ChildProcessError:
                self.returncode = -1
                return self.returncode
            if done:
                self.returncode = os.waitstatus_to_exitcode(status)
        return self.returncode

    def wait(self, timeout: float | None = None) -> int:
        end = None if timeout is None else time.monotonic() + timeout
        while self.poll() is None:
            if end is not None and time.monotonic() >= end:
                raise subprocess.TimeoutExpired(str(self.pid), timeout or 0.0)
            time.sleep(0.005)
        return self.returncode


def kill_tree(proc) -> None:
    """SIGTERM the process groups of `proc` and all its descendants, SIGKILL survivors,
    and reap `proc`. (Once `proc` has exited its descendants belong to init: none left.)"""
    if proc.poll() is not None:
        return
    tree = [proc.pid, *descendants(proc.pid)]
    groups = {g for g in (_pgid(p) for p in tree) if g is not None and g != os.getpgrp()}
    _signal_all(groups, tree, signal.SIGTERM)
    end = time.monotonic() + GRACE_S
    while time.monotonic() < end and _alive(proc, tree):
        time.sleep(0.01)
    if _alive(proc, tree):
        _signal_all(groups, tree, signal.SIGKILL)
    with contextlib.suppress(subprocess.TimeoutExpired):
        proc.wait(5)


def descendants(pid: int) -> list[int]:
    """Every process below `pid`, read from /proc (empty where there is no /proc)."""
    children: dict[int, list[int]] = {}
    for entry in _proc_entries():
        stat = _stat(entry)
        if stat is not None:
            children.setdefault(stat[1], []).append(entry)
    found, todo = [], list(children.get(pid, ()))
    while todo:
        p = todo.pop()
        found.append(p)
        todo += children.get(p, ())
    return found


def _proc_entries() -> list[int]:
    try:
        return [int(n) for n in os.listdir("/proc") if n.isdigit()]
    except OSError:
        return []


def _stat(pid: int) -> tuple[str, int] | None:
    """(state, parent pid) from /proc/PID/stat."""
    try:
        text = Path(f"/proc/{pid}/stat").read_text()
    except OSError:
        return None
    fields = text[text.rfind(")") + 2 :].split()
    return fields[0], int(fields[1])


def _pgid(pid: int) -> int | None:
    try:
        return os.getpgid(pid)
    except OSError:
        return None


def _signal_all(groups: set[int], pids: list[int], sig: int) -> None:
    for g in groups:
        with contextlib.suppress(OSError):
            os.killpg(g, sig)
    for p in pids:
        with contextlib.suppress(OSError):
            os.kill(p, sig)


def _alive(proc, pids: list[int]) -> bool:
    if proc.poll() is None:
        return True
    for p in pids:
        if p == proc.pid:
            continue
        stat = _stat(p)
        if stat is not None and stat[0] != "Z":
            return True
    return False


@contextlib.contextmanager
def _signals_blocked():
    """Cleanup must not be cut short by a second Ctrl-C, SIGTERM or the deadline alarm;
    a signal that arrives meanwhile is delivered afterwards."""
    try:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, _BLOCKED)
    except (AttributeError, OSError, ValueError):
        yield
        return
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _child_setup(memory: int | None):
    import resource

    prctl = _prctl()

    def setup() -> None:  # runs in the child between fork and exec: no imports here
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _BLOCKED)  # the parent blocked them
        if memory is not None:
            resource.setrlimit(resource.RLIMIT_AS, (memory, memory))
        resource.setrlimit(resource.RLIMIT_CORE, (0, 0))
        if prctl is not None:
            prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG: die with abpl

    return setup


def _prctl():
    """libc's prctl on Linux (for the parent-death signal), else None."""
    if not os.path.exists("/proc/self"):
        return None
    try:
        import ctypes

        return ctypes.CDLL(None, use_errno=True).prctl
    except (OSError, AttributeError):
        return None
