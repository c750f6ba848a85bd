"""Congruent parts found by shape; bad input named; the timeout."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from kit_copies import copied_kit

from ikeabot.blueprint.generate import generate_abpl
from ikeabot.kit import load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.congruence import congruence, find_classes
from tests.unit.preplan.perturb import LEVELS, perturb

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "kits"
LACK_DIR = EXAMPLES / "lack"
MILD = next(level for level in LEVELS if level.name == "mild")


def test_split_legs_in_another_frame_are_one_class(tmp_path: Path) -> None:
    kit = load_kit(LACK_DIR / "lack.yaml")
    case = perturb(kit, preplan(kit).assembly, MILD, 3, tmp_path / "lack")
    split = load_kit(case.path)
    assert [p.name for p in split.parts] == ["table_top", "leg", "leg_copy"]
    result = preplan(split)
    (cls,) = result.classes
    assert cls.name == "leg" and [m.type for m in cls.members] == ["leg", "leg_copy"]
    assert cls.count == 4 and cls.origin(3) == (cls.members[1], 1)
    # The motion takes leg_copy's frame onto leg's: its hole onto leg's hole.
    copy, leg = split.part("leg_copy"), split.part("leg")
    motion = cls.members[1].transform
    moved = motion[:3, :3] @ np.asarray(copy.holes[0].position) + motion[:3, 3]
    np.testing.assert_allclose(moved, leg.holes[cls.members[1].holes[0]].position, atol=1e-3)
    assert any(n.message.startswith("merged: part types leg, leg_copy") for n in result.notes)
    assert result.assembly is not None and result.assembly.kit.part("leg").count == 4
    assert "group leg(Leg)[4] {\n  end.fits = leg_fit;\n}" in generate_abpl(result.assembly)


def test_mirror_images_are_not_congruent(tmp_path: Path) -> None:
    """A part and its mirror image (hole at the other end of an asymmetric part) differ."""
    kit = load_kit(EXAMPLES / "stool" / "stool.yaml")
    assert congruence(kit.part("upper_leg"), kit.part("lower_leg"), 0.003) is None
    assert find_classes(kit, 0.003) == ()
    for path in sorted(EXAMPLES.glob("*/*.yaml")):
        assert find_classes(load_kit(path), 0.003) == (), path


def lack_with(tmp_path: Path, *edits: tuple[str, str]) -> Path:
    return copied_kit(tmp_path, *edits)


def test_incompatible_fasteners_are_named(tmp_path: Path) -> None:
    kit = lack_with(
        tmp_path,
        ("attach_parts: {double_screw: 4}", "attach_parts: {double_screw: 4, dowel: 4}"),
        ("{double_screw: 0.006}", "{double_screw: 0.006, dowel: 0.008}"),
        ("[0.006]", "[0.006, 0.008]"),
        ("{ diameter: double_screw, position: [0.0,", "{ diameter: dowel, position: [0.0,"),
    )
    result = preplan(load_kit(kit))
    assert result.assembly is None and result.stats.nodes == 0
    assert result.failure == (
        "no plausible assembly exists: table_top.holes[0] takes double_screw, "
        "but no hole of another part does"
    )


def test_a_part_without_holes_is_named(tmp_path: Path) -> None:
    kit = lack_with(
        tmp_path,
        (
            "holes: [\n    { diameter: double_screw, position: [0.0,",
            "holes: [\n    { diameter: double_screw, position: [0.0,",
        ),
    )
    text = kit.read_text()
    start = text.index("leg: {")
    kit.write_text(
        text[:start] + "leg: { file: leg.xml, center: [0.2, 0.025, 0.025], holes: [] }\n"
    )
    result = preplan(load_kit(kit))
    assert result.assembly is None
    assert "part type 'leg' has no holes" in (result.failure or "")


def test_the_timeout_returns_the_best_so_far_or_says_it_timed_out() -> None:
    kit = load_kit(EXAMPLES / "bookshelf" / "bookshelf.yaml")
    result = preplan(kit, PreplanParams(timeout=0.0))
    assert not result.complete
    if result.assembly is None:
        assert result.failure is not None and "timed out after 0 s" in result.failure
    else:
        assert any("best assembly found so far" in n.message for n in result.notes)
    assert preplan(kit).complete


def test_the_progress_bar_draws_during_a_search() -> None:
    from ikeabot.preplan.progress import search_progress

    calls: list[tuple[int, int, bool]] = []
    kit = load_kit(EXAMPLES / "bookshelf" / "bookshelf.yaml")
    with search_progress(enabled=True, delay=0.0) as draw:

        def progress(evaluated: int, budget: int, found: bool) -> None:
            calls.append((evaluated, budget, found))
            draw(evaluated, budget, found)

        result = preplan(kit, progress=progress)
    assert result.assembly is not None and calls
    assert all(0 < evaluated <= budget for evaluated, budget, _ in calls)
