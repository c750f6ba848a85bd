"""Kits as an outsider writes them (tests/unit/demo/kits/{hex_stool,low_table,...}): what the
loader accepts, and the mistakes it names by file and field instead of failing later with
"no plausible assembly" or a geometry file "not found"."""

from __future__ import annotations

from pathlib import Path

import pytest
from kit_copies import copied_kit

from ikeabot.kit import KitError, load_kit
from ikeabot.problems import ProblemSink

KITS = Path(__file__).resolve().parents[1] / "demo" / "kits"
HEX_STOOL = KITS / "hex_stool"
THICK_LEG = KITS / "thick_leg_table"


def error_of(kit: Path) -> KitError:
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    assert caught.value.file == str(kit)
    return caught.value


def warnings_of(kit: Path) -> list[str]:
    problems = ProblemSink()
    load_kit(kit, problems)
    return [p.render() for p in problems.warnings]


def test_block_style_numeric_diameters_and_fields_in_any_order_load() -> None:
    stool = load_kit(HEX_STOOL / "hex_stool.yaml")
    assert [(p.name, p.count) for p in stool.parts] == [("seat", 1), ("leg", 3)]
    assert stool.part("seat").holes[0].accepts == ("beech_dowel",)
    table = load_kit(KITS / "low_table" / "low_table.yaml")  # holes before file, 6.0e-3
    assert table.fastener("dowel_screw").diameter == pytest.approx(0.006)
    assert [p.name for p in table.parts] == ["tableTop", "front_leg", "back_leg"]


def test_a_millimetre_mesh_scaled_by_its_kinbody_is_in_meters() -> None:
    leg = load_kit(THICK_LEG / "thick_leg_table.yaml").part("leg")
    assert leg.bounds().ravel().tolist() == pytest.approx([-0.025, -0.025, 0, 0.025, 0.025, 0.42])


@pytest.mark.parametrize(
    ("old", "new", "field"),
    [
        ("beech_dowel: 0.010", "beech_dowel: 10", "attach_diameters.beech_dowel"),
        ("hole_diameters: [0.010]", "hole_diameters: [10]", "hole_diameters[0]"),
    ],
)
def test_a_diameter_in_millimetres_is_named_with_the_fix(
    tmp_path: Path, old: str, new: str, field: str
) -> None:
    err = error_of(copied_kit(tmp_path, (old, new), source=HEX_STOOL))
    assert err.field == field
    assert "lengths are meters" in err.message and "write 0.01" in err.message


def test_a_numeric_hole_diameter_in_millimetres_is_named(tmp_path: Path) -> None:
    kit = copied_kit(
        tmp_path,
        ("hole_diameters: [0.010]\n", ""),
        ("direction: [0, 0, 1], diameter: 0.010}", "direction: [0, 0, 1], diameter: 10}"),
        source=HEX_STOOL,
    )
    assert error_of(kit).field == "leg.holes[0].diameter"


def test_a_hole_direction_pointing_out_of_its_part_is_a_warning(tmp_path: Path) -> None:
    kit = copied_kit(
        tmp_path,
        (
            "{position: [0, 0, 0], direction: [0, 0, 1]",
            "{position: [0, 0, 0], direction: [0, 0, -1]",
        ),
        source=HEX_STOOL,
    )
    (warning,) = warnings_of(kit)
    assert "leg.holes[0].direction" in warning and "points out of the part" in warning


def test_kits_whose_directions_point_in_have_no_direction_warning() -> None:
    root = Path(__file__).resolve().parents[3]
    kits = [*root.glob("examples/kits/*/*.yaml"), *KITS.glob("*/*.yaml")]
    assert len(kits) >= 20
    for kit in kits:
        assert not [w for w in warnings_of(kit) if "direction" in w], kit


def test_a_mesh_in_millimetres_is_refused_with_the_kinbody_scale_as_the_fix(
    tmp_path: Path,
) -> None:
    kit = copied_kit(tmp_path, ("file: leg.xml", "file: leg_mm.stl"), source=THICK_LEG)
    err = error_of(kit)
    assert err.field == "leg.file"
    assert "millimetres" in err.message and "<Data>mesh.stl 0.001</Data>" in err.message


def test_a_windows_path_with_backslashes_is_read(tmp_path: Path) -> None:
    kit = copied_kit(tmp_path, ("file: leg.stl", "file: meshes\\leg.stl"), source=HEX_STOOL)
    (kit.parent / "meshes").mkdir()
    (kit.parent / "leg.stl").rename(kit.parent / "meshes" / "leg.stl")
    assert load_kit(kit).part("leg").file == kit.parent / "meshes" / "leg.stl"


def test_a_backslash_path_still_may_not_leave_the_kit_folder(tmp_path: Path) -> None:
    kit = copied_kit(tmp_path, ("file: leg.stl", "file: ..\\..\\leg.stl"), source=HEX_STOOL)
    err = error_of(kit)
    assert err.field == "leg.file" and "outside the kit folder" in err.message


def test_the_demo_shows_the_kits_warnings_before_it_stops(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """A reversed leg hole leaves no assembly (exit 3); the warning says which field."""
    from ikeabot.cli import main

    kit = copied_kit(
        tmp_path,
        (
            "{position: [0, 0, 0], direction: [0, 0, 1]",
            "{position: [0, 0, 0], direction: [0, 0, -1]",
        ),
        source=HEX_STOOL,
    )
    status = main(["demo", str(kit), "--out", str(tmp_path / "out"), "--no-progress", "--no-gif"])
    out = capsys.readouterr()
    assert status == 3
    text = out.out + out.err
    assert "warning:" in text and "leg.holes[0].direction: [0, 0, -1] points out of" in text
    assert "no plausible assembly" in text
