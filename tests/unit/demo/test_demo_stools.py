"""Three-legged stools through `ikeabot demo`, end to end (slow: minutes each).

`three_leg_stool` (examples/kits: a KinBody cylinder seat, OBJ legs) and `mesh_stool`
(tests/unit/demo/kits: STL seat and legs): the seat starts underside up, the legs are placed
and pressed home on their dowels, and two robots flip the stool over a round seat whose
legs sit 120 degrees apart. The issue's done-when numbers: success and upright, every part
within 5 mm and 3 degrees of its blueprint pose relative to the seat, a makespan within 1.1x
of the lower bound, gantt.png and assembly.gif written.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ikeabot.cli import main

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]
STOOLS = {
    "three_leg_stool": ROOT / "examples" / "kits" / "three_leg_stool" / "three_leg_stool.yaml",
    "mesh_stool": HERE / "kits" / "mesh_stool" / "mesh_stool.yaml",
}


@pytest.mark.slow
@pytest.mark.parametrize("kit", sorted(STOOLS))
def test_a_three_legged_stool_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    status = main(["demo", str(STOOLS[kit]), "--out", str(tmp_path), "--no-progress"])
    path = tmp_path / "report.json"
    assert path.is_file(), f"exit {status} before simulating: no report.json"
    report = json.loads(path.read_text(encoding="utf-8"))
    assert status == 0, report.get("aborted") or report.get("verdict")
    assert report["success"] and report["upright"]
    assert report["makespan_s"] <= 1.1 * report["lower_bound_s"], report["bound"]
    assert len(report["final_pose_error"]) == 4
    for part, err in report["final_pose_error"].items():
        assert err["position_m"] <= 0.005 and err["rotation_deg"] <= 3.0, (part, err)
    assert (tmp_path / "gantt.png").stat().st_size > 0
    assert (tmp_path / "assembly.gif").stat().st_size > 0
