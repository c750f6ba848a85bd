"""`ikeabot demo` end to end (slow: minutes each on a busy machine).

The Lack from the repository with the default crew, and kits the demo was not written
for: a coffee table (a long top, legs screwed by their far end), a side table (a thin top,
legs of a rectangular section), a peg board (pegs screwed into the board's +x face: it
lies on its back) and a two-board shelf (a shelf dowelled into a side board's face: the
side lies flat, the shelf goes in standing). Each is laid out, fetched, placed, screwed and flipped from
its geometry alone and must end upright with every part within 5 mm / 3 degrees of its
blueprint pose, a makespan within 1.1x of the lower bound, gantt.png and assembly.gif.
The shipped non-Lack kits do not pass yet (strict xfail: the test
fails once they do, so the marker is taken off): see docs/demo.md, "Which kits it builds".
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from ikeabot.cli import main

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


def _assembled(path: Path, out: Path) -> dict:
    status = main(["demo", str(path), "--out", str(out), "--no-progress"])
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


@pytest.mark.slow
def test_the_lack_is_built_end_to_end_within_229_s(tmp_path: Path) -> None:
    report = _assembled(ROOT / "examples" / "kits" / "lack" / "lack.yaml", tmp_path)
    assert report["makespan_s"] <= 229.0
    assert (tmp_path / "blueprint" / "poses.json").is_file()


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        "coffee_table",
        "side_table",
        "peg_board",
        "two_board_shelf",
        "screwed_rail",
        "carried_top",  # the stool without its lower legs: carried top, overhanging flip
    ],
)
def test_a_kit_never_seen_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    _assembled(HERE / "kits" / kit / f"{kit}.yaml", tmp_path)


SHIPPED_NOT_YET = {
    "stool": "assembled and upright (the platform's far end sized from where the flip lands "
    "it; worst part 0.96 mm / 0.86 deg), but the makespan is 1.18x the bound (577.9 s vs "
    "488.2 s): one assembler screws the four lower legs one after another (34-40 s each, "
    "12-18 s of it driving) while the deliverer waits 73 s for the flip (docs/demo.md)",
    "bench": "exit 3: its wood screws go in through the seat from its top face, which lies on "
    "the platform as the bench is built for the flip; standing on the floor the seat's would "
    "be reached, but not the stretcher's upper screws (0.165 m up, driven level; the tool from "
    "above holds a ring 0.154 m up at most), docs/demo.md",
    "bookshelf": "assembled on its back (shelves slid onto their dowels, the second side panel "
    "carried onto them across its face; every part within 0.3 mm), but the makespan is 1.23x "
    "the lower bound, over 1.1x: three robots run one two-robot shelf step at a time while "
    "the bound's crew-work term packs them 1.5 at a time; as one-robot steps "
    "(`make_blueprint(work=...)`, not wired in) three slides run at once and two robots' "
    "paths cross (198.8 s): the dispatcher would need to give each lane the robot that "
    "reaches it without crossing (80.8 s = bound when it does), docs/demo.md",
    "cube_shelf": "exit 3 before simulation: built on its back, the panels' cams are driven "
    "level, their Torq rings 0.260 m up, and the fasten skill brings the tool from above, where "
    "the arm holds a ring 0.154 m up at most (it has no level pose rolled for them)",
}


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        pytest.param(k, marks=pytest.mark.xfail(strict=True, raises=AssertionError, reason=why))
        for k, why in SHIPPED_NOT_YET.items()
    ],
)
def test_a_shipped_kit_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    _assembled(ROOT / "examples" / "kits" / kit / f"{kit}.yaml", tmp_path)
