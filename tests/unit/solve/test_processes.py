"""Planner children: deadline, memory bound, and the whole tree killed, sessions included."""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import pytest

from abpl.solve.processes import descendants, run_child, run_forked, scratch_folder

pytestmark = pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux /proc")


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _py(code: str) -> list[str]:
    return [sys.executable, "-c", code]


def test_exit_code_and_log(tmp_path: Path) -> None:
    out = run_child(_py("print('hi'); raise SystemExit(11)"), cwd=tmp_path, log=tmp_path / "log")
    assert out.returncode == 11 and not out.timed_out
    assert (tmp_path / "log").read_text().strip() == "hi"


def test_deadline_kills_the_child_and_its_own_session(tmp_path: Path) -> None:
    """The child starts a grandchild in a session of its own (as unified-planning's engines
    start Fast Downward): both are gone when run_child returns."""
    pids = tmp_path / "pids"
    code = (
        "import os, subprocess, sys, time\n"
        "g = subprocess.Popen([sys.executable, '-c', 'import time; time.sleep(60)'],"
        " start_new_session=True)\n"
        f"open({str(pids)!r}, 'w').write(f'{{os.getpid()}} {{g.pid}}')\n"
        "time.sleep(60)\n"
    )
    start = time.monotonic()
    out = run_child(_py(code), cwd=tmp_path, log=tmp_path / "log", deadline=start + 1.5)
    assert out.timed_out
    child, grandchild = map(int, pids.read_text().split())
    assert os.getpgid(os.getpid()) != child  # the child had a process group of its own
    assert not _alive(child) and not _alive(grandchild)


def test_memory_bound_applies_to_the_child(tmp_path: Path) -> None:
    grab = "x = bytearray(1 << 30); print('got it')"
    out = run_child(_py(grab), cwd=tmp_path, log=tmp_path / "log", memory=256 * 2**20)
    assert out.returncode != 0
    assert "MemoryError" in (tmp_path / "log").read_text()
    ok = run_child(_py(grab), cwd=tmp_path, log=tmp_path / "log2", memory=4 * 2**30)
    assert ok.returncode == 0


def test_a_passed_deadline_starts_nothing(tmp_path: Path) -> None:
    out = run_child(_py("open('ran', 'w')"), cwd=tmp_path, log=tmp_path / "log", deadline=0.0)
    assert out.timed_out and not (tmp_path / "ran").exists()


def test_forked_work_reports_success_failure_and_deadline(tmp_path: Path) -> None:
    def ok() -> None:
        (tmp_path / "ok").write_text("yes")

    def fails() -> None:
        raise RuntimeError("inside the child")

    def hangs() -> None:
        time.sleep(60)

    assert run_forked(ok).returncode == 0 and (tmp_path / "ok").read_text() == "yes"
    assert run_forked(fails).returncode == 1
    out = run_forked(hangs, deadline=time.monotonic() + 0.5)
    assert out.timed_out
    assert descendants(os.getpid()) == []  # reaped, nothing left behind


def test_scratch_folder_is_removed_when_the_block_raises(tmp_path: Path) -> None:
    with pytest.raises(KeyboardInterrupt), scratch_folder() as scratch:
        (scratch / "f").write_text("x")
        seen = scratch
        raise KeyboardInterrupt
    assert not seen.exists()
