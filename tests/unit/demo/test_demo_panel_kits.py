"""Panels placed through two dowel holes at once, end to end through `ikeabot demo` (slow:
about a minute each).

- `bookend`: an upright board dowelled onto the rear edge of a base board; its plane along
  the base's length, taken by its side edges (placed from the base part's free end).
- `tray_stop`: a stop board dowelled across the far end of a tray; its plane across the base,
  placed from the delivery lane's side.

Each panel stands in a rack sized from its box and grasp edge, is taken by its pick edge,
handed over face to face to the assembling robot, which places it through both holes at
once (`PlaceJoins`) and later presses it home (`PressJoins`); nothing is turned over (turned
over they would topple), so the goal is the panel fastened.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ikeabot.cli import main

KITS = Path(__file__).resolve().parent / "kits"


@pytest.mark.slow
@pytest.mark.parametrize("kit", ["bookend", "tray_stop"])
def test_a_panel_kit_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    status = main(
        ["demo", str(KITS / kit / f"{kit}.yaml"), "--out", str(tmp_path), "--no-progress"]
    )
    assert status == 0, f"exit {status}"
    report = json.loads((tmp_path / "report.json").read_text(encoding="utf-8"))
    assert report["success"] and report["upright"] and report["team_action"] == ""
    assert report["makespan_s"] <= 1.1 * report["lower_bound_s"]
    errors = report["final_pose_error"]
    assert len(errors) == 2
    for part, err in errors.items():
        assert err["position_m"] <= 0.005 and err["rotation_deg"] <= 3.0, part
    kinds = [s["action"].split("_")[0] for s in report["steps"] if s["ok"]]
    assert kinds == ["pick", "hand", "place", "press"]
    place = next(s for s in report["steps"] if s["action"].startswith("place_"))
    assert {"align_fine", "lower", "engage"} <= set(place["phases"])
    press = next(s for s in report["steps"] if s["action"].startswith("press_fit_"))
    assert {"grasp", "push", "seat"} <= set(press["phases"])
    assert (tmp_path / "gantt.png").stat().st_size > 0
    assert (tmp_path / "assembly.gif").stat().st_size > 0
