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

from pathlib import Path

import pytest
from demo_runs import built_report

KITS = Path(__file__).resolve().parent / "kits"


@pytest.mark.slow
@pytest.mark.parametrize("kit", ["bookend", "tray_stop"])
def test_a_panel_kit_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    report = built_report(KITS / kit / f"{kit}.yaml", tmp_path)
    assert report["team_action"] == "" and len(report["final_pose_error"]) == 2
    kinds = [s["action"].split("_")[0] for s in report["steps"] if s["ok"]]
    assert kinds == ["pick", "hand", "place", "press"]
    place = next(s for s in report["steps"] if s["action"].startswith("place_"))
    assert {"align_fine", "lower", "engage"} <= set(place["phases"])
    press = next(s for s in report["steps"] if s["action"].startswith("press_fit_"))
    assert {"grasp", "push", "seat"} <= set(press["phases"])
