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

from pathlib import Path

import pytest
from demo_runs import built_report

HERE = Path(__file__).resolve().parent
ROOT = HERE.parents[2]


_assembled = built_report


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


@pytest.mark.slow
def test_the_bookshelf_is_built_within_1_1x_of_its_bound(tmp_path: Path) -> None:
    """Built on its back, the three shelves slid at once by three robots (one-robot steps,
    `make_blueprint(work=...)`), each lane given the robot that reaches it without crossing
    another's route (dispatcher rule 8)."""
    report = _assembled(ROOT / "examples" / "kits" / "bookshelf" / "bookshelf.yaml", tmp_path)
    assert report["ratio"] <= 1.1
    slides = [s for s in report["steps"] if s["action"].startswith("slide_") and s["ok"]]
    assert len(slides) == 3 and len({s["robots"][0] for s in slides}) == 3


@pytest.mark.slow
def test_the_cube_shelf_is_built_within_1_1x_of_its_bound(tmp_path: Path) -> None:
    """Built on its back, the panels slid and their cams drawn home, side[1] carried on and
    its two cams turned with the wrist rolled; the robot at rest after the carry on the
    second cam's stance goes aside at once (the fasten skill claims its stances ahead,
    ikeabot/demo/aside.py): each cam step succeeds at its first attempt."""
    report = _assembled(ROOT / "examples" / "kits" / "cube_shelf" / "cube_shelf.yaml", tmp_path)
    assert report["ratio"] <= 1.1
    screws = [s for s in report["steps"] if s["action"].startswith("screw_")]
    assert len(screws) == 3 and all(s["ok"] and s["attempt"] == 1 for s in screws)


SHIPPED_NOT_YET = {
    "stool": "assembled and upright (the platform's far end sized from where the flip lands "
    "it; worst part 0.96 mm / 0.86 deg), but the makespan is 1.18x the bound (577.9 s vs "
    "488.2 s): one assembler screws the four lower legs one after another (34-40 s each, "
    "12-18 s of it driving) while the deliverer waits 73 s for the flip (docs/demo.md)",
    "bench": "exit 3: its wood screws go in through the seat from its top face, which lies on "
    "the platform as the bench is built for the flip; lying on a long edge the flip cannot "
    "stand it up, the seat's upper rings are 0.405 m up (beyond 0.391 m) and the stretcher is a "
    "bar screwed through several holes; standing on the floor every ring would be held but the "
    "stretcher hangs 0.12 m up between the leg panels (orientation.py), and its base-last "
    "recipe has no skill to stand a leg panel (floor_build.py), docs/demo.md",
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
