"""Validation of matings: collision, covered and nearby holes, fasteners, hole matching."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from kit_copies import LACK_DIR, copied_kit

from ikeabot.kit import load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.fasteners import assign_fasteners
from ikeabot.preplan.matching import (
    base_rotation,
    candidate_spins,
    pair_holes,
    part_ends,
    pose_for_spin,
)

BOX = """<KinBody name="{0}"><Body name="{0}"><Geom type="box">
  <Extents>{1} {2} {3}</Extents><Translation>{1} {2} {3}</Translation>
</Geom></Body></KinBody>
"""


def box(folder: Path, name: str, size: tuple[float, float, float]) -> None:
    (folder / f"{name}.xml").write_text(BOX.format(name, *(s / 2 for s in size)))


def lack_with(tmp_path: Path, old: str, new: str) -> Path:
    return copied_kit(tmp_path, (old, new))


def pegs_kit(tmp_path: Path, spacing: float, peg: float) -> Path:
    """A plate with two holes `spacing` apart on its top face and two square pegs `peg` wide."""
    box(tmp_path, "plate", (0.2, 0.1, 0.02))
    box(tmp_path, "peg", (0.1, peg, peg))
    x0 = 0.05
    kit = tmp_path / "pegs.yaml"
    kit.write_text(
        "parts: {plate: 1, peg: 2}\nattach_parts: {dowel: 2}\nattach_diameters: {dowel: 0.006}\n"
        "plate: {file: plate.xml, center: [0.1, 0.05, 0.01], holes: [\n"
        f"  {{diameter: dowel, position: [{x0}, 0.05, 0.02], direction: [0, 0, -1]}},\n"
        f"  {{diameter: dowel, position: [{x0 + spacing}, 0.05, 0.02], direction: [0, 0, -1]}}]}}\n"
        f"peg: {{file: peg.xml, center: [0.05, {peg / 2}, {peg / 2}], holes: [\n"
        f"  {{diameter: dowel, position: [0, {peg / 2}, {peg / 2}], direction: [1, 0, 0]}}]}}\n"
    )
    return kit


def test_legs_pointing_the_wrong_way_collide(tmp_path: Path) -> None:
    """A leg whose hole points out of it would have to sink into the top: no assembly."""
    kit = lack_with(tmp_path, "direction: [1, 0, 0]", "direction: [-1, 0, 0]")
    result = preplan(load_kit(kit))
    assert result.assembly is None
    assert result.failure is not None and result.failure.startswith("no plausible assembly exists")
    assert "1 of 5 parts attached" in result.failure and "4 holes unfilled" in result.failure


def test_minor_penetration_is_a_penalty(tmp_path: Path) -> None:
    """Holes 1 mm inside the leg's end: the legs overlap the top by 1 mm, a small penalty.

    The overlap is at the join, so it is judged against the join allowance: 45 % of the
    thinner part (5 cm), capped at 8 mm. Along the screw's axis it weighs
    `weight_join_penetration` (0 by default: mating faces of approximate primitives).
    """
    kit = lack_with(tmp_path, "position: [0.0, 0.025, 0.025]", "position: [0.001, 0.025, 0.025]")
    assert preplan(load_kit(kit)).assembly.penalty == 0.0
    params = PreplanParams(weight_join_penetration=0.5)
    assembly = preplan(load_kit(kit), params).assembly
    assert assembly is not None
    allowance = min(params.join_penetration_fraction * 0.05, params.join_penetration_cap)
    per_leg = params.weight_join_penetration * 0.001 / allowance
    assert assembly.penalty == pytest.approx(4 * per_leg, rel=0.05)
    assert assembly.score == pytest.approx(4 - 4 * per_leg, rel=0.05)


def test_deep_penetration_rejects(tmp_path: Path) -> None:
    kit = lack_with(tmp_path, "position: [0.0, 0.025, 0.025]", "position: [0.01, 0.025, 0.025]")
    result = preplan(load_kit(kit))
    assert result.assembly is None and "no plausible assembly" in (result.failure or "")


def test_a_covered_hole_rejects(tmp_path: Path) -> None:
    """Holes 1.5 cm apart: a 5 cm peg on either covers the other, and two would collide."""
    result = preplan(load_kit(pegs_kit(tmp_path, spacing=0.015, peg=0.05)))
    assert result.assembly is None


def test_a_hole_near_a_part_is_a_penalty(tmp_path: Path) -> None:
    """2 cm pegs 2.1 cm apart: whichever goes first passes within 8 mm of the other's hole."""
    assembly = preplan(load_kit(pegs_kit(tmp_path, spacing=0.021, peg=0.02))).assembly
    assert assembly is not None
    params = PreplanParams()
    clearance = 0.021 - 0.01 - 0.003  # hole to the first peg's side, less the probe's radius
    assert assembly.penalty == pytest.approx(
        params.weight_near * (1 - clearance / params.near_distance), abs=1e-6
    )


def test_holes_far_apart_cost_nothing(tmp_path: Path) -> None:
    assembly = preplan(load_kit(pegs_kit(tmp_path, spacing=0.06, peg=0.02))).assembly
    assert assembly is not None and assembly.penalty == 0.0 and assembly.score == 2.0


def test_fastener_diameters_must_match(tmp_path: Path) -> None:
    kit = lack_with(
        tmp_path, "attach_parts: {double_screw: 4}", "attach_parts: {double_screw: 4, dowel: 4}"
    )
    text = kit.read_text().replace("{double_screw: 0.006}", "{double_screw: 0.006, dowel: 0.008}")
    text = text.replace("[0.006]", "[0.006, 0.008]")
    text = text.replace(
        "{ diameter: double_screw, position: [0.0,", "{ diameter: dowel, position: [0.0,"
    )
    kit.write_text(text)
    result = preplan(load_kit(kit))
    assert result.assembly is None


def test_fastener_counts_are_respected(tmp_path: Path) -> None:
    """Numeric holes take either screw; the kit has one of one kind and three of the other."""
    kit = lack_with(
        tmp_path,
        "attach_parts: {double_screw: 4}",
        "attach_parts: {double_screw: 1, wood_screw: 3}",
    )
    text = kit.read_text().replace(
        "{double_screw: 0.006}", "{double_screw: 0.006, wood_screw: 0.006}"
    )
    kit.write_text(text.replace("diameter: double_screw", "diameter: 0.006"))
    assembly = preplan(load_kit(kit)).assembly
    assert assembly is not None
    assert sorted(j.fastener for j in assembly.joins) == [
        "double_screw",
        "wood_screw",
        "wood_screw",
        "wood_screw",
    ]


def test_assign_fasteners() -> None:
    a, b = 0b01, 0b10
    assert assign_fasteners([a, a], [2, 0]) == [0, 0]
    assert assign_fasteners([a, a], [1, 5]) is None
    assert assign_fasteners([a | b, a, a | b], [1, 2]) == [1, 0, 1]
    assert assign_fasteners([a | b] * 4, [1, 2]) is None


def test_odd_hole_count_fails_before_searching(tmp_path: Path) -> None:
    kit = lack_with(tmp_path, "parts: {table_top: 1, leg: 4}", "parts: {table_top: 1, leg: 3}")
    result = preplan(load_kit(kit))
    assert result.assembly is None and "7 holes" in (result.failure or "")
    assert result.stats.nodes == 0


def test_search_budget(tmp_path: Path) -> None:
    kit = lack_with(tmp_path, "direction: [1, 0, 0]", "direction: [-1, 0, 0]")
    result = preplan(load_kit(kit), PreplanParams(max_matings=3, beam_matings=3))
    assert result.assembly is None and result.stats.budget_exhausted
    assert "within the search budget (3 matings)" in (result.failure or "")


# ---- hole matching ----


def test_join_makes_holes_coincident_and_antiparallel() -> None:
    kit = load_kit(LACK_DIR / "lack.yaml")
    bits = {"double_screw": 1}
    top = part_ends(kit.part("table_top"), bits).owned(0)
    leg = part_ends(kit.part("leg"), bits)
    base = base_rotation(top.directions[3], leg.directions[0])
    first, fallback = candidate_spins(top, 3, leg, 0, base, PreplanParams())
    assert len(first) == 4 and len(fallback) == 4  # quarter turns, then the eighth turns
    pose = pose_for_spin(top.positions[3], -top.directions[3], base, leg.positions[0], first[0])
    moved = leg.moved(pose)
    np.testing.assert_allclose(moved.positions[0], top.positions[3], atol=1e-12)
    np.testing.assert_allclose(moved.directions[0], -top.directions[3], atol=1e-12)
    np.testing.assert_allclose(np.abs(pose[:3, :3]), np.abs(np.round(pose[:3, :3])), atol=1e-12)


def shelf_kit(tmp_path: Path, offset: float) -> Path:
    """A shelf end with two dowels 0.2 m apart on a panel whose second hole is `offset` off."""
    box(tmp_path, "panel", (0.02, 0.3, 0.3))
    box(tmp_path, "shelf", (0.3, 0.3, 0.02))
    (tmp_path / "kit.yaml").write_text(
        "parts: {panel: 1, shelf: 1}\nattach_parts: {dowel: 2}\nattach_diameters: {dowel: 0.008}\n"
        "panel: {file: panel.xml, center: [0.01, 0.15, 0.15], holes: [\n"
        "  {diameter: dowel, position: [0.02, 0.05, 0.01], direction: [-1, 0, 0]},\n"
        f"  {{diameter: dowel, position: [0.02, {0.25 + offset}, 0.01], direction: [-1, 0, 0]}}]}}\n"
        "shelf: {file: shelf.xml, center: [0.15, 0.15, 0.01], holes: [\n"
        "  {diameter: dowel, position: [0, 0.05, 0.01], direction: [1, 0, 0]},\n"
        "  {diameter: dowel, position: [0, 0.25, 0.01], direction: [1, 0, 0]}]}\n"
    )
    return tmp_path / "kit.yaml"


def first_pairing(kit_path: Path):  # noqa: ANN201 - a Pairing or None
    kit = load_kit(kit_path)
    params = PreplanParams()
    bits = {"dowel": 1}
    panel = part_ends(kit.part("panel"), bits).owned(0)
    shelf = part_ends(kit.part("shelf"), bits)
    base = base_rotation(panel.directions[0], shelf.directions[0])
    first, _ = candidate_spins(panel, 0, shelf, 0, base, params)
    pose = pose_for_spin(
        panel.positions[0], -panel.directions[0], base, shelf.positions[0], first[0]
    )
    return pair_holes(panel, shelf, pose, 0, params)


def test_second_pair_resolves_the_spin_and_icp_pairs_fuzzy_holes(tmp_path: Path) -> None:
    pairing = first_pairing(shelf_kit(tmp_path, offset=0.001))
    assert pairing is not None and pairing.pairs == ((0, 0), (1, 1))
    # The fit shares the 1 mm between both pairs; the shelf stays square to the panel.
    assert max(pairing.distances) == pytest.approx(0.0005, abs=1e-4)
    assert all(angle < math.radians(0.5) for angle in pairing.angles)
    assembly = preplan(load_kit(tmp_path / "kit.yaml")).assembly
    assert assembly is not None and len(assembly.joins) == 2
    assert assembly.penalty == 0.0  # residuals of 0.5 mm are CAD noise (join_noise): free
    assert all(j.error == pytest.approx(0.0005, abs=1e-4) for j in assembly.joins)


def test_holes_beyond_the_threshold_stay_free(tmp_path: Path) -> None:
    """8 mm off is beyond the pairing threshold (5 mm): the shelf's second hole stays free, and
    since the panel covers it, the mating is rejected."""
    pairing = first_pairing(shelf_kit(tmp_path, offset=0.008))
    assert pairing is not None and pairing.pairs == ((0, 0),)
    assert preplan(load_kit(tmp_path / "kit.yaml")).assembly is None
