"""`abpl solve` / `abpl compile` at their edges: limits, planner names, output paths,
and no planner process or scratch folder left after Ctrl-C or SIGTERM."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from hard_problems import gripper
from reference_material import shared_file

from abpl.cli import main

ROOT = Path(__file__).resolve().parents[3]
LISTING2 = shared_file("paper", "listing2-lack-blueprint.abpl")


def run(*args: str, tmp: Path, timeout: float = 120) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "abpl", *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=_env(tmp),
        timeout=timeout,
    )


def _env(tmp: Path) -> dict[str, str]:
    return {
        **os.environ,
        "PYTHONPATH": str(ROOT),
        "ABPL_CACHE_DIR": str(tmp / "cache"),
        "TMPDIR": str(tmp),  # scratch folders land here, where the test can see them
    }


# ---- limits ----


@pytest.mark.parametrize("value", ["nan", "inf", "1e12", "0", "-1", "soon"])
def test_bad_timeout_is_a_usage_error(value: str, capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["solve", str(LISTING2), "--timeout", value])
    assert exit_.value.code == 2
    err = capsys.readouterr().err
    assert "argument --timeout:" in err and value in err and "Traceback" not in err


@pytest.mark.parametrize("value", ["1K", "a lot", "100000T"])
def test_bad_memory_is_a_usage_error(value: str, capsys) -> None:
    with pytest.raises(SystemExit) as exit_:
        main(["solve", str(LISTING2), "--memory", value])
    assert exit_.value.code == 2
    assert "argument --memory:" in capsys.readouterr().err


def test_timeout_bounds_a_hard_search(tmp_path: Path) -> None:
    path = tmp_path / "gripper.abpl"
    path.write_text(gripper(14), encoding="utf-8")
    start = time.monotonic()
    proc = run("solve", str(path), "--optimal", "--timeout", "1", "--json", tmp=tmp_path)
    elapsed = time.monotonic() - start
    assert proc.returncode == 4, proc.stderr
    out = json.loads(proc.stdout)
    assert out["status"] == "no-answer" and "time" in out["detail"]
    assert elapsed < 30  # a functional bound (the planner alone needs minutes), not a benchmark
    assert not list(tmp_path.glob("abpl-solve-*"))


def test_memory_option_reaches_the_planner(tmp_path: Path) -> None:
    proc = run("solve", str(LISTING2), "--memory", "64M", "--json", tmp=tmp_path)
    assert proc.returncode == 0, proc.stderr  # Listing 2 needs far less than 64 MB


# ---- planner names ----


@pytest.mark.parametrize(
    "name, what",
    [("no-such-planner", "is not installed"), ("sequential_plan_validator", "is not a planner")],
)
def test_bad_planner_lists_the_planners(name: str, what: str, capsys) -> None:
    assert main(["solve", str(LISTING2), "--planner", name]) == 2
    err = capsys.readouterr().err
    assert f"planner `{name}` {what}" in err
    assert "installed planners: " in err and "fast-downward" in err
    assert "sequential_plan_validator" not in err.split("installed planners: ")[1]


def test_planner_by_name_goes_through_unified_planning(capsys) -> None:
    assert (
        main(["solve", str(LISTING2), "--planner", "fast-downward-opt", "--optimal", "--json"]) == 0
    )
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "solved-optimally" and out["plan_length"] == 9
    assert out["via"] == "unified-planning" and out["replayed"]


def test_default_planner_is_fast_downward_run_directly(capsys) -> None:
    assert main(["solve", str(LISTING2), "--optimal", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "solved-optimally" and out["plan_length"] == 9
    assert out["via"] == "direct" and out["planner"] == "fast-downward-opt"
    assert out["expanded_states"] > 0
    assert out["plan_cost"] == 9  # unit costs: the plan's length


# ---- output paths ----


def test_compile_onto_an_existing_file(tmp_path: Path, capsys) -> None:
    existing = tmp_path / "f.txt"
    existing.write_text("keep", encoding="utf-8")
    assert main(["compile", str(LISTING2), "-o", str(existing)]) == 2
    assert "exists and is not a folder" in capsys.readouterr().err
    assert existing.read_text(encoding="utf-8") == "keep"


def test_compile_into_proc(capsys) -> None:
    assert main(["compile", str(LISTING2), "-o", "/proc/x"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: -o /proc/x:") and "Traceback" not in err


def test_solve_to_a_missing_folder(capsys) -> None:
    assert main(["solve", str(LISTING2), "-o", "/bad/path"]) == 2
    assert "error: -o /bad/path: no folder /bad" in capsys.readouterr().err


def test_solve_to_a_directory(tmp_path: Path, capsys) -> None:
    assert main(["solve", str(LISTING2), "-o", str(tmp_path)]) == 2
    assert "is a directory" in capsys.readouterr().err


def test_solve_writes_the_recipe(tmp_path: Path, capsys) -> None:
    out = tmp_path / "recipe.abpl"
    assert main(["solve", str(LISTING2), "-o", str(out)]) == 0
    assert out.read_text(encoding="utf-8") == capsys.readouterr().out


# ---- signals ----


def _planner_processes(tmp: Path) -> list[int]:
    """Processes working in a scratch folder under `tmp` (FD's translator and search)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            cwd = os.readlink(entry / "cwd")
            state = (entry / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if cwd.startswith(str(tmp)) and state != "Z":
            found.append(int(entry.name))
    return found


def _search_running(tmp: Path) -> bool:
    for pid in _planner_processes(tmp):
        try:
            if os.readlink(f"/proc/{pid}/exe").endswith("downward"):
                return True
        except OSError:
            continue
    return False


@pytest.mark.skipif(not Path("/proc/self").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize(
    "sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)], ids=["INT", "TERM"]
)
@pytest.mark.parametrize(
    "planner", [[], ["--planner", "fast-downward-opt"]], ids=["direct", "via-UP"]
)
def test_signal_mid_search_leaves_no_planner_and_no_scratch(
    tmp_path: Path, sig: int, code: int, planner: list[str]
) -> None:
    """Issue 14: unified-planning starts Fast Downward in a session of its own, so a
    signal to `abpl` alone never reached it; now its whole tree goes, on either path."""
    path = tmp_path / "gripper.abpl"
    path.write_text(gripper(14), encoding="utf-8")
    proc = subprocess.Popen(
        [sys.executable, "-m", "abpl", "solve", str(path), "--optimal", *planner],
        cwd=ROOT,
        env=_env(tmp_path),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        end = time.monotonic() + 60
        while not _search_running(tmp_path):
            assert proc.poll() is None, proc.communicate()
            assert time.monotonic() < end, "the search never started"
            time.sleep(0.05)
        assert list(tmp_path.glob("abpl-solve-*"))  # the scratch folder exists mid-search
        proc.send_signal(sig)
        time.sleep(2)
        assert _planner_processes(tmp_path) == []
        assert [p.name for p in tmp_path.iterdir() if p.name != "gripper.abpl"] in ([], ["cache"])
        assert proc.wait(10) == code
        assert "Traceback" not in proc.stderr.read()
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()


def test_timeout_holds_for_an_engine_that_ignores_it(tmp_path: Path) -> None:
    """pyperplan ignores unified-planning's timeout; it runs in a child killed at the deadline."""
    path = tmp_path / "gripper.abpl"
    path.write_text(gripper(14), encoding="utf-8")
    args = ["--planner", "pyperplan-opt", "--optimal", "--timeout", "3"]  # A*: takes long
    proc = run("solve", str(path), *args, tmp=tmp_path)
    assert proc.returncode == 4, proc.stderr
    assert "time" in proc.stderr and "(3 s)" in proc.stderr
    assert not list(tmp_path.glob("abpl-solve-*"))


def test_timeout_covers_lowering(monkeypatch, capsys) -> None:
    """The deadline interrupts a slow phase in the compiler itself, not only the planner."""
    import abpl.pipeline

    def slow_lowering(*args, **kwargs):
        time.sleep(30)

    monkeypatch.setattr(abpl.pipeline, "compile_checked", slow_lowering)
    start = time.monotonic()
    assert main(["solve", str(LISTING2), "--timeout", "0.5"]) == 4
    assert time.monotonic() - start < 10
    assert "ran out while lowering" in capsys.readouterr().err
