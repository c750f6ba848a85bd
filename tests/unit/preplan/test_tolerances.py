"""Tolerances for real CAD data: overlaps at joins, holes off the geometry, fuzzy joins."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from kit_copies import copied_kit

from ikeabot.kit import KitError, load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.collision import Overlap
from ikeabot.preplan.tolerance import JoinPoint, allowance
from ikeabot.problems import ProblemSink


def lack_with(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    return copied_kit(tmp_path, *edits)


def test_a_hole_off_the_geometry_is_a_warning_with_its_distance(tmp_path: Path) -> None:
    kit = lack_with(
        tmp_path, ("position: [0.525, 0.026, 0.050]", "position: [0.525, 0.026, 0.062]")
    )
    sink = ProblemSink()
    load_kit(kit, sink)
    (warning,) = sink.warnings
    assert warning.where == f"{kit}: table_top.holes[1].position"
    assert "12.0 mm outside the part's geometry" in warning.message
    assert warning.render().startswith("warning: ")


def test_a_hole_absurdly_far_off_is_an_error(tmp_path: Path) -> None:
    kit = lack_with(tmp_path, ("position: [0.525, 0.026, 0.050]", "position: [0.525, 0.026, 0.9]"))
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    assert caught.value.field == "table_top.holes[1].position"
    assert "too far for a part this size" in caught.value.message


def test_holes_on_the_visual_mesh_leave_a_gap_and_still_assemble(tmp_path: Path) -> None:
    """Every leg hole 8 mm off the leg's end: legs stand 8 mm proud of the top, still joined."""
    kit = lack_with(tmp_path, ("position: [0.0, 0.025, 0.025]", "position: [-0.008, 0.025, 0.025]"))
    sink = ProblemSink()
    assembly = preplan(load_kit(kit, sink)).assembly
    assert assembly is not None and len(assembly.joins) == 4
    assert len(sink.warnings) == 1  # one hole of the leg type
    for k in range(4):
        assert assembly.part(f"leg[{k}]").transform[2, 3] == pytest.approx(0.058)


@pytest.mark.parametrize("depth", [0.003, 0.005, 0.007])
def test_overlap_at_a_join_is_forgiven(tmp_path: Path, depth: float) -> None:
    """Leg holes inside the leg (its box grown past the hole): 3-7 mm into the top at the join."""
    kit = lack_with(
        tmp_path, ("position: [0.0, 0.025, 0.025]", f"position: [{depth}, 0.025, 0.025]")
    )
    assembly = preplan(load_kit(kit)).assembly
    assert assembly is not None and len(assembly.joins) == 4
    assert assembly.penalty == 0.0  # mating faces along the screw's axis: CAD noise, free
    params = PreplanParams(weight_join_penetration=1.0)
    assembly = preplan(load_kit(kit), params).assembly
    assert assembly is not None and len(assembly.joins) == 4
    assert assembly.penalty == pytest.approx(4 * depth / params.join_penetration_cap, rel=0.05)


def test_overlap_far_from_any_join_is_judged_strictly() -> None:
    """The default allowance away from a join is 25 % of the thinner part, at most 4 mm and
    at least 2 mm."""
    params = PreplanParams()
    overlap = Overlap(0.004, np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0]))
    assert allowance(params, 0.006, overlap, ()).limit == pytest.approx(0.002)
    assert allowance(params, 0.012, overlap, ()).limit == pytest.approx(0.003)
    assert allowance(params, 0.018, overlap, ()).limit == pytest.approx(0.004)
    assert allowance(params, 0.05, overlap, ()).limit == pytest.approx(0.004)
    far = JoinPoint(0, np.zeros(3), np.array([0.0, 0.0, 1.0]))
    assert allowance(params, 0.018, overlap, (far,)).limit == pytest.approx(0.004)
    along = JoinPoint(0, np.zeros(3), np.array([0.0, 1.0, 0.0]))
    assert allowance(params, 0.012, overlap, (along,)).limit == pytest.approx(0.0054)
    near = JoinPoint(0, np.array([0.98, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]))
    assert allowance(params, 0.05, overlap, (near,)).limit == pytest.approx(0.008)


def test_a_join_a_few_mm_off_is_still_a_join_with_its_residual(tmp_path: Path) -> None:
    """Two pegs whose holes are 4 mm further apart than the plate's: both still join."""
    from tests.unit.preplan.test_preplan_validation import shelf_kit

    assembly = preplan(load_kit(shelf_kit(tmp_path, offset=0.004))).assembly
    assert assembly is not None and len(assembly.joins) == 2
    assert all(j.error == pytest.approx(0.002, abs=2e-4) for j in assembly.joins)
    assert assembly.penalty == 0.0  # within the default noise (4 mm): CAD noise, free
    params = PreplanParams(join_noise=0.001)  # the residual beyond the noise costs a little
    assembly = preplan(load_kit(shelf_kit(tmp_path, offset=0.004)), params).assembly
    assert assembly is not None and len(assembly.joins) == 2
    expected = 2 * (0.002 - params.join_noise) / params.pair_distance
    assert assembly.penalty == pytest.approx(expected, abs=0.02)
