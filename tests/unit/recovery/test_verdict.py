"""A crew that can no longer do what the goal needs stops with a verdict and exit 4."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the Lack kit is not here")


def test_both_assemblers_broken_is_a_verdict_with_parts_at_rest(tmp_path: Path, capsys) -> None:
    from ikeabot.cli import main

    out = tmp_path / "out"
    rc = main(
        [
            "demo",
            str(KIT),
            "--out",
            str(out),
            "--no-gif",
            "--no-progress",
            "--faults",
            "breakdown=assembler@1,breakdown=assembler_2@1",
        ]
    )
    err = capsys.readouterr().err
    assert rc == 4, err
    assert "verdict: the crew cannot finish" in err
    r = json.loads((out / "report.json").read_text())
    assert not r["success"] and r["verdict"]
    assert r["faults"]["broken"] == ["assembler", "assembler_2"]
    assert [i["kind"] for i in r["faults"]["injected"]] == ["breakdown", "breakdown"]
    # nothing moves any more: the last two trace samples agree
    lines = (out / "trace.csv").read_text().splitlines()
    a, b = ([float(v) for v in ln.split(",")[1:]] for ln in lines[-2:])
    assert max(abs(x - y) for x, y in zip(a, b)) < 1e-3


@pytest.mark.slow
def test_a_robot_breaking_down_as_it_places_drops_the_part(tmp_path: Path, capsys) -> None:
    """Its fingers fall open: the leg falls where it falls (onto the base part, beside the
    broken robot, where no free side is left to grasp it from): a verdict, not a hang."""
    from ikeabot.cli import main

    out = tmp_path / "out"
    rc = main(
        ["demo", str(KIT), "--out", str(out), "--no-gif", "--no-progress"]
        + ["--faults", "breakdown=assembler_2@60"]
    )
    err = capsys.readouterr().err
    assert rc == 4, err
    r = json.loads((out / "report.json").read_text())
    assert r["faults"]["broken"] == ["assembler_2"]
    assert "no free side to take" in r["verdict"]
    held = [s for s in r["steps"] if s["message"] == "assembler_2 broke down"]
    assert held and held[0]["action"] == "place"
    part = held[0]["text"].split(",")[1].strip()
    assert r["final_pose_error"][part]["position_m"] > 0.005  # it fell: not in its hole
