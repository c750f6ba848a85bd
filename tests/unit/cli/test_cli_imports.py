"""`abpl check` stays light: it does not import unified-planning (nor the later phases)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from reference_material import shared_file

ROOT = Path(__file__).resolve().parents[3]
LISTING2 = shared_file("paper", "listing2-lack-blueprint.abpl")

PROBE = """
import json, sys
from abpl.cli import main
status = main(sys.argv[1:])
heavy = sorted(m for m in sys.modules
               if m.split(".")[0] in ("unified_planning", "up_fast_downward", "up_pyperplan")
               or m.startswith(("abpl.lower", "abpl.solve", "abpl.lift", "abpl.interp")))
print(json.dumps({"status": status, "heavy": heavy}))
"""


def probe(*args: str, tmp: Path) -> dict:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "ABPL_CACHE_DIR": str(tmp)}
    proc = subprocess.run(
        [sys.executable, "-c", PROBE, *args],
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=60,
    )
    assert proc.returncode == 0, proc.stderr
    return json.loads(proc.stdout.strip().splitlines()[-1])


def test_check_does_not_import_unified_planning(tmp_path: Path) -> None:
    result = probe("check", str(LISTING2), tmp=tmp_path)
    assert result == {"status": 0, "heavy": []}


def test_check_with_errors_does_not_import_it_either(tmp_path: Path) -> None:
    bad = tmp_path / "bad.abpl"
    bad.write_text("type A { property(B) x; }\n", encoding="utf-8")
    result = probe("check", "--format", "json", str(bad), tmp=tmp_path)
    assert result["status"] == 1 and result["heavy"] == []


def test_fmt_does_not_import_it(tmp_path: Path) -> None:
    assert probe("fmt", "--check", str(LISTING2), tmp=tmp_path)["heavy"] == []


def test_default_solve_does_not_import_unified_planning(tmp_path: Path) -> None:
    """The cold-start path (issue 9): Fast Downward run directly, no UP model or engines."""
    result = probe("solve", str(LISTING2), tmp=tmp_path)
    assert result["status"] == 0
    assert not [m for m in result["heavy"] if m.startswith(("unified_planning", "up_"))]
    assert "abpl.solve.downward" in result["heavy"]  # it did take the direct path
