"""Kit loading: the Lack kit as written in the paper, geometry formats, and bad input."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from kit_copies import copied_kit

from ikeabot.kit import KitError, load_kit

ROOT = Path(__file__).resolve().parents[3]
LACK_DIR = ROOT / "examples" / "kits" / "lack"
EXAMPLES = ROOT / "examples" / "kits"


def lack_copy(tmp_path: Path, edit: tuple[str, str] | None = None) -> Path:
    """The Lack kit copied into tmp_path/lack, with one text replacement in lack.yaml."""
    return copied_kit(tmp_path, *([] if edit is None else [edit]), count=1)


def test_lack_kit_as_in_listing_1() -> None:
    kit = load_kit(LACK_DIR / "lack.yaml")
    assert [(p.name, p.count) for p in kit.parts] == [("table_top", 1), ("leg", 4)]
    assert [(f.name, f.count, f.diameter) for f in kit.fasteners] == [("double_screw", 4, 0.006)]
    assert kit.hole_diameters == (0.006,)
    top, leg = kit.parts
    assert [h.position for h in top.holes] == [
        (0.026, 0.026, 0.05),
        (0.525, 0.026, 0.05),
        (0.026, 0.525, 0.05),
        (0.525, 0.525, 0.05),
    ]
    assert all(
        h.direction == (0.0, 0.0, -1.0) and h.accepts == ("double_screw",) for h in top.holes
    )
    assert leg.holes[0].direction == (1.0, 0.0, 0.0)
    # Extents are half sizes: the top is 0.551 x 0.551 x 0.05, the leg 0.4 x 0.05 x 0.05.
    np.testing.assert_allclose(top.bounds(), [[0, 0, 0], [0.551, 0.551, 0.05]])
    np.testing.assert_allclose(leg.bounds(), [[0, 0, 0], [0.4, 0.05, 0.05]])
    assert [i.name for i in kit.instances()] == [
        "table_top",
        "leg[0]",
        "leg[1]",
        "leg[2]",
        "leg[3]",
    ]


def test_directions_are_normalised(tmp_path: Path) -> None:
    kit = load_kit(lack_copy(tmp_path, ("direction: [1, 0, 0]", "direction: [2, 0, 0]")))
    assert kit.part("leg").holes[0].direction == (1.0, 0.0, 0.0)


def test_kinbody_cylinder_runs_along_y_and_rotates() -> None:
    kit = load_kit(EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml")
    seat = kit.part("seat")
    (shape,) = seat.shapes
    assert shape.kind == "cylinder" and shape.radius == 0.16 and shape.height == 0.03
    # OpenRAVE cylinders run along y; the seat's RotationAxis 1 0 0 90 stands it on z.
    axis = shape.transform[:3, :3] @ [0, 0, 1]  # coal's cylinders run along their z axis
    np.testing.assert_allclose(np.abs(axis), [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(seat.bounds(), [[-0.16, -0.16, 0], [0.16, 0.16, 0.03]], atol=1e-12)


def test_kinbody_rotation_forms_and_sphere(tmp_path: Path) -> None:
    (tmp_path / "body.xml").write_text(
        """<KinBody name="b"><Body name="b">
          <Geom type="box"><Extents>0.1 0.2 0.3</Extents><RotationAxis>0 0 1 90</RotationAxis></Geom>
          <Geom type="box"><Extents>0.1 0.2 0.3</Extents><Quat>0.7071068 0 0 0.7071068</Quat>
            <Translation>1 0 0</Translation></Geom>
          <Geom type="box"><Extents>0.1 0.2 0.3</Extents><RotationMat>0 -1 0 1 0 0 0 0 1</RotationMat>
            <Translation>2 0 0</Translation></Geom>
          <Geom type="sphere"><Radius>0.05</Radius><Translation>3 0 0</Translation></Geom>
        </Body></KinBody>"""
    )
    (tmp_path / "kit.yaml").write_text(
        "parts: {b: 1}\nattach_parts: {}\nattach_diameters: {}\n"
        "b: {file: body.xml, center: [0, 0, 0], holes: []}\n"
    )
    boxes = load_kit(tmp_path / "kit.yaml").part("b").shapes
    for shape in boxes[:3]:  # three spellings of a quarter turn about z
        np.testing.assert_allclose(
            shape.bounds()[1] - shape.transform[:3, 3], [0.2, 0.1, 0.3], atol=1e-6
        )
    assert boxes[3].kind == "sphere"
    np.testing.assert_allclose(boxes[3].bounds(), [[2.95, -0.05, -0.05], [3.05, 0.05, 0.05]])


@pytest.mark.parametrize("suffix", [".stl", ".obj", ".ply", ".glb"])
def test_mesh_files(tmp_path: Path, suffix: str) -> None:
    import trimesh

    mesh = trimesh.creation.box([0.4, 0.05, 0.05])
    mesh.apply_translation([0.2, 0.025, 0.025])
    mesh.export(tmp_path / f"leg{suffix}")
    (tmp_path / "kit.yaml").write_text(
        "parts: {leg: 2}\nattach_parts: {dowel: 1}\nattach_diameters: {dowel: 0.006}\n"
        f"leg: {{file: leg{suffix}, center: [0.2, 0.025, 0.025], holes: [\n"
        "  {diameter: dowel, position: [0.0, 0.025, 0.025], direction: [1, 0, 0]}]}\n"
    )
    leg = load_kit(tmp_path / "kit.yaml").part("leg")
    assert {s.kind for s in leg.shapes} == {"mesh"}
    np.testing.assert_allclose(leg.bounds(), [[0, 0, 0], [0.4, 0.05, 0.05]], atol=1e-6)


def test_kinbody_trimesh_geometry() -> None:
    kit = load_kit(EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml")
    leg = kit.part("leg")
    assert leg.shapes[0].kind == "mesh"
    np.testing.assert_allclose(leg.bounds(), [[-0.018, -0.018, 0], [0.018, 0.018, 0.42]], atol=1e-6)


def test_a_part_types_corners_are_its_bounds_corners() -> None:
    leg = load_kit(EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml").part("leg")
    (lx, ly, lz), (hx, hy, hz) = leg.bounds()
    want = [[x, y, z] for x in (lx, hx) for y in (ly, hy) for z in (lz, hz)]
    assert leg.corners().tolist() == want  # exactly: the bounds' own numbers


# ---- bad input: an error naming the file and the field ----

BAD_KITS = [
    ("center: [0.28, 0.28, 0.025],", "", "table_top.center", "missing field"),
    (
        "position: [0.026, 0.026",
        "positon: [0.026, 0.026",
        "table_top.holes[0].positon",
        "did you mean 'position'",
    ),
    ("attach_parts:", "attach_part:", "attach_part", "did you mean 'attach_parts'"),
    ("[0.026, 0.026, 0.050]", "[.nan, 0.026, 0.050]", "table_top.holes[0].position[0]", "finite"),
    ("[0.026, 0.026, 0.050]", "[0.026, 0.026]", "table_top.holes[0].position", "list of 3 numbers"),
    ("direction: [1, 0, 0]", "direction: [0, 0, 0]", "leg.holes[0].direction", "zero length"),
    (
        "direction: [1, 0, 0]",
        "direction: [1, zero, 0]",
        "leg.holes[0].direction[1]",
        "expected a number",
    ),
    (
        "{ diameter: double_screw, position: [0.0",
        "{ diameter: triple_screw, position: [0.0",
        "table_top.holes[0].diameter",
        "unknown fastener 'triple_screw' (did you mean 'double_screw'?)",
    ),
    ("file: leg.xml", "file: nope.xml", "leg.file", "not found"),
    ("file: leg.xml", "file: ../leg.xml", "leg.file", "outside the kit folder"),
    ("file: leg.xml", "file: /etc/passwd", "leg.file", "absolute path"),
    ("file: leg.xml", "file: lack.yaml", "leg.file", "unsupported geometry format '.yaml'"),
    (
        "{double_screw: 4}",
        "{double_screw: 3}",
        "attach_parts",
        "8 holes need at least 4 fasteners, the kit has 3",
    ),
    ("{table_top: 1, leg: 4}", "{table_top: one, leg: 4}", "parts.table_top", "whole number"),
    ("{table_top: 1, leg: 4}", "{table_top: 1, leg: 0}", "parts.leg", "at least 1"),
    ("{table_top: 1, leg: 4}", "{table_top: 1, leg: 4, shelf: 2}", "shelf", "no description"),
    (
        "{double_screw: 0.006}",
        "{double_screw: -0.006}",
        "attach_diameters.double_screw",
        "positive",
    ),
    (
        "{double_screw: 0.006}",
        "{double_screw: 0.006, dowel: 0.008}",
        "attach_diameters.dowel",
        "not listed",
    ),
    (
        "diameter: double_screw, position: [0.525, 0.026",
        "diameter: 0.008, position: [0.525, 0.026",
        "table_top.holes[1].diameter",
        "not listed in hole_diameters",
    ),
    (
        "position: [0.525, 0.026, 0.050]",
        "position: [5.25, 0.026, 0.050]",
        "table_top.holes[1].position",
        "outside the part's geometry",
    ),
    (
        "parts: {table_top: 1, leg: 4}",
        "parts: {table_top: 1, leg: 4}\nparts: {leg: 2}",
        "line 4",
        "duplicate key",
    ),
    ("parts: {table_top: 1, leg: 4}", "parts: {table_top: 1, leg: 4", "line", "invalid YAML"),
    (
        "direction: [1, 0, 0] }",
        "direction: [1, 0, 0], pass_through: 0 }",
        "leg.holes[0].pass_through",
        "positive",
    ),
]


@pytest.mark.parametrize(("old", "new", "field", "message"), BAD_KITS, ids=[c[2] for c in BAD_KITS])
def test_bad_kit(tmp_path: Path, old: str, new: str, field: str, message: str) -> None:
    (tmp_path / "leg.xml").write_text((LACK_DIR / "leg.xml").read_text())  # exists, but outside
    kit = lack_copy(tmp_path, (old, new))
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    error = caught.value
    assert error.file == str(kit)
    assert error.field.startswith(field), error.render()
    assert message in error.message, error.render()
    assert error.render() == f"error: {kit}: {error.field}: {error.message}"


BAD_XML = [
    ('<KinBody name="leg">', '<KinBody name="leg"', "line", "malformed XML"),
    (
        "<Extents>0.200 0.025 0.025</Extents>",
        "",
        "KinBody/Body[0]/Geom[0]/Extents",
        "missing <Extents>",
    ),
    (
        "<Extents>0.200 0.025 0.025</Extents>",
        "<Extents>0.2 0.025</Extents>",
        "KinBody/Body[0]/Geom[0]/Extents",
        "expected 3 numbers",
    ),
    (
        "<Extents>0.200 0.025 0.025</Extents>",
        "<Extents>0.2 nan 0.025</Extents>",
        "KinBody/Body[0]/Geom[0]/Extents",
        "finite",
    ),
    ('type="box"', 'type="cone"', "KinBody/Body[0]/Geom[0]", "unsupported Geom type 'cone'"),
    (
        '<KinBody name="leg">',
        '<!DOCTYPE k [<!ENTITY a "aaaa">]>\n<KinBody name="leg">',
        "<xml>",
        "unsafe XML",
    ),
]


@pytest.mark.parametrize(("old", "new", "field", "message"), BAD_XML, ids=[c[3] for c in BAD_XML])
def test_bad_geometry_file(tmp_path: Path, old: str, new: str, field: str, message: str) -> None:
    kit = lack_copy(tmp_path)
    xml = kit.parent / "leg.xml"
    text = xml.read_text()
    assert old in text
    xml.write_text(text.replace(old, new, 1))
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    assert caught.value.file == str(kit.parent / "leg.xml")
    assert caught.value.field.startswith(field), caught.value.render()
    assert message in caught.value.message, caught.value.render()


def test_missing_kit_file(tmp_path: Path) -> None:
    with pytest.raises(KitError) as caught:
        load_kit(tmp_path / "none.yaml")
    assert caught.value.render() == f"error: {tmp_path / 'none.yaml'}: <file>: no such file"


def test_mesh_referenced_from_kinbody_must_stay_inside(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path)
    (tmp_path / "outside.stl").write_text("solid x\nendsolid x\n")
    (kit.parent / "leg.xml").write_text(
        '<KinBody name="leg"><Body name="leg"><Geom type="trimesh"><Data>../outside.stl</Data></Geom></Body></KinBody>'
    )
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    assert caught.value.field == "KinBody/Body[0]/Geom[0]/Data"
    assert "outside the kit folder" in caught.value.message


def test_numeric_hole_diameter_accepts_every_fastener_of_that_size(tmp_path: Path) -> None:
    kit = load_kit(_two_screw_kit(tmp_path))
    hole = kit.part("leg").holes[0]
    assert hole.fastener is None and hole.accepts == ("double_screw", "wood_screw")
    assert math.isclose(hole.diameter, 0.006)


def _two_screw_kit(tmp_path: Path) -> Path:
    kit = lack_copy(tmp_path)
    text = kit.read_text()
    text = text.replace(
        "attach_parts: {double_screw: 4}", "attach_parts: {double_screw: 2, wood_screw: 2}"
    )
    text = text.replace("{double_screw: 0.006}", "{double_screw: 0.006, wood_screw: 0.006}")
    text = text.replace("diameter: double_screw", "diameter: 0.006")
    kit.write_text(text)
    return kit
