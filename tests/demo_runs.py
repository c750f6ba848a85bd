"""`ikeabot demo` run end to end as a user runs it, held to issue 8's targets: assembled
(exit 0, upright), every part within 5 mm and 3 degrees of its blueprint pose, the makespan
within 1.1x of the lower bound, gantt.png and assembly.gif written."""

from __future__ import annotations

import json
from pathlib import Path


def built_report(kit: Path, out: Path) -> dict:
    """The report.json of `ikeabot demo KIT --out OUT`, asserted to meet the targets."""
    from ikeabot.cli import main

    status = main(["demo", str(kit), "--out", str(out), "--no-progress"])
    path = out / "report.json"
    assert path.is_file(), f"exit {status} before simulating: no report.json"
    report = json.loads(path.read_text(encoding="utf-8"))
    assert status == 0, report.get("aborted") or report["final_pose_error"]
    assert report["success"] and report["upright"]
    assert report["makespan_s"] <= 1.1 * report["lower_bound_s"]
    for part, err in report["final_pose_error"].items():
        assert err["position_m"] <= 0.005 and err["rotation_deg"] <= 3.0, part
    assert (out / "gantt.png").stat().st_size > 0
    assert (out / "assembly.gif").stat().st_size > 0
    return report
