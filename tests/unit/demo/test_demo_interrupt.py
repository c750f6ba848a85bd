"""Interrupting the demo mid-simulation still writes a (partial) report."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["INT", "TERM"])
def test_a_signal_during_the_simulation_leaves_a_partial_report(tmp_path: Path, sig) -> None:
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "ikeabot", "demo", "lack", "--out", str(out), "--no-gif"],
        cwd=ROOT,
        stderr=subprocess.PIPE,
        stdout=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + 240
        for line in proc.stderr:  # the simulation starts after the dispatcher's line
            if line.startswith("dispatcher:") or time.monotonic() > deadline:
                break
        time.sleep(3.0)
        proc.send_signal(sig)
        _, err = proc.communicate(timeout=120)
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    assert "partial report" in err and "Traceback" not in err
    report = json.loads((out / "report.json").read_text(encoding="utf-8"))
    assert report["interrupted"] is True and report["success"] is False
    assert "interrupted" in report["aborted"]
