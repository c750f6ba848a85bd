"""Pairing used-up member classes (abpl/lower/matching.py), static typing of symmetry
variants (abpl/lower/bindings.py) and folded witness chains (abpl/lower/fold.py), on the
Lack-like N-leg table (bench/lack_like.py)."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from abpl.api import check_text
from abpl.lower import LowerOptions, lower_model
from abpl.pipeline import solve_checked

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "bench"))
from lack_like import lack_like  # noqa: E402

NO_COUNTING = LowerOptions(counting=False)


def _lowered(n: int, options: LowerOptions = NO_COUNTING):
    checked = check_text(lack_like(n), f"lack{n}.abpl")
    return lower_model(checked.model, checked.sink, options)


def test_holes_paired_with_legs_by_index() -> None:
    lowered = _lowered(16)
    assert any("table_top.hole paired with leg" in n for n in lowered.notes), lowered.notes
    pairs = sorted(a.args for a in lowered.task.init if a.pred == "pair_leg_attachmentspot")
    assert pairs == sorted((f"leg_{i}", f"table_top_hole_{i}") for i in range(16))
    attach = [s for s in lowered.task.schemas if s.source == "attach_leg_to_top"]
    assert attach and all(
        any(lit.atom.pred == "pair_leg_attachmentspot" for lit in s.pre) for s in attach
    )
    # the holes are paired, so they get no first-use order of their own
    assert "ready_attachmentspot" not in lowered.task.predicates


def test_no_pairing_when_a_member_is_not_used_up() -> None:
    # a leg can be attached again: its hole is not required free, so no partial injection
    text = lack_like(6).replace(
        "    robot.arm.holding == leg;\n    leg.hole.attached_to == None;\n",
        "    robot.arm.holding == leg;\n",
    )
    checked = check_text(text, "lack6.abpl")
    lowered = lower_model(checked.model, checked.sink, NO_COUNTING)
    assert not any("paired" in n for n in lowered.notes)
    assert not any(p.startswith("pair_") for p in lowered.task.predicates)


def test_static_typing_leaves_out_dead_variants() -> None:
    lowered = _lowered(16, LowerOptions(counting=False, pairing=False))
    # `?leg_hole` of pick_up_leg is a leg's hole (part_leg_hole), never a table-top hole
    pick = [s.name for s in lowered.task.schemas if s.source == "pick_up_leg"]
    assert len(pick) == 4, pick  # legs x robots first-use variants only
    assert not any(p.startswith("outside_") for p in lowered.task.predicates)


def test_witness_chain_folded_into_three_schemas() -> None:
    folded, chained = _lowered(16), _lowered(16, LowerOptions(counting=False, fold=False))
    flip = [s.name for s in folded.task.schemas if s.source == "flip_table"]
    assert len(flip) == 5, flip  # robots' part, first/next/last over the holes, the effect
    assert len([s for s in chained.task.schemas if s.source == "flip_table"]) == 18
    stages = {p for p in folded.task.predicates if "_stage_" in p}
    assert stages == {"flip_table_stage_0", "flip_table_stage_1"}  # not one per hole


@pytest.mark.parametrize(
    "options",
    [
        LowerOptions(counting=False),
        LowerOptions(counting=False, pairing=False, fold=False),
        LowerOptions(symmetry=False, counting=False),
    ],
    ids=["paired-folded", "previous", "no-symmetry"],
)
def test_same_optimal_length_and_replays(options: LowerOptions) -> None:
    checked = check_text(lack_like(4), "lack4.abpl")
    sol = solve_checked(checked, optimal=True, options=options, timeout=60)
    assert sol.status == "solved-optimally" and sol.replayed
    assert len(sol.steps) == 9  # 4 x (pick up, attach) + flip


def test_n64_lama_first_solves_and_replays() -> None:
    checked = check_text(lack_like(64), "lack64.abpl")
    sol = solve_checked(checked, timeout=120)
    assert sol.replayed and len(sol.steps) == 129
