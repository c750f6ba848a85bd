"""Which turns about a bar's axis leave the part the same, from its section's symmetry (a
hexagonal leg is not a square one: the place may turn it by sixths of a turn, a square one by
quarters, and the pose check counts no error for a turn that leaves it the same)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from ikeabot.kit.model import Hole, PartType, Shape, frozen_array
from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.turns import symmetric_turns

Z = np.array([0.0, 0.0, 1.0])
ORIGIN = np.zeros(3)
KITS = Path(__file__).resolve().parents[1] / "demo" / "kits"


def _part(*shapes: Shape, holes: tuple[Hole, ...] = ()) -> PartType:
    return PartType("leg", 1, Path("leg.yaml"), (0.0, 0.0, 0.0), holes, shapes)


def _mesh(mesh: trimesh.Trimesh) -> Shape:
    return Shape(
        "mesh",
        frozen_array(np.eye(4)),
        vertices=frozen_array(mesh.vertices),
        faces=np.asarray(mesh.faces, dtype=np.int64),
    )


def _box(hx: float, hy: float, hz: float) -> Shape:
    return Shape("box", frozen_array(np.eye(4)), half_extents=(hx, hy, hz))


def _degrees(turns: tuple[float, ...]) -> tuple[int, ...]:
    return tuple(round(np.degrees(t)) for t in turns)


def _turns(part: PartType, point: np.ndarray = ORIGIN) -> tuple[int, ...]:
    return _degrees(symmetric_turns(part, point, Z))


def test_square_rectangular_hexagonal_and_round_bars():
    assert _turns(_part(_box(0.02, 0.02, 0.2))) == (0, 90, 180, 270)
    assert _turns(_part(_box(0.03, 0.02, 0.2))) == (0, 180)
    hexagon = trimesh.creation.cylinder(radius=0.02, height=0.4, sections=6)
    assert _turns(_part(_mesh(hexagon))) == (0, 60, 120, 180, 240, 300)
    pentagon = trimesh.creation.cylinder(radius=0.02, height=0.4, sections=5)
    assert _turns(_part(_mesh(pentagon))) == (0, 72, 144, 216, 288)
    triangle = trimesh.creation.cylinder(radius=0.02, height=0.4, sections=3)
    assert _turns(_part(_mesh(triangle))) == (0, 120, 240)
    # sections the quarter turns leave the same are placed at the quarters only
    octagon = trimesh.creation.cylinder(radius=0.02, height=0.4, sections=8)
    assert _turns(_part(_mesh(octagon))) == (0, 90, 180, 270)
    sixteen = trimesh.creation.cylinder(radius=0.017, height=0.3, sections=16)
    assert _turns(_part(_mesh(sixteen))) == (0, 90, 180, 270)
    cylinder = Shape("cylinder", frozen_array(np.eye(4)), radius=0.02, height=0.4)
    assert _turns(_part(cylinder)) == (0, 90, 180, 270)
    # off the axis nothing but no turn is the same
    assert _turns(_part(_box(0.02, 0.02, 0.2)), np.array([0.01, 0, 0])) == (0,)


def test_a_hole_off_the_axis_breaks_the_symmetry():
    on_axis = Hole(0, (0.0, 0.0, -0.2), (0.0, 0.0, 1.0), 0.008, None, ())
    side = Hole(1, (0.02, 0.0, 0.0), (-1.0, 0.0, 0.0), 0.008, None, ())
    square = _box(0.02, 0.02, 0.2)
    assert _turns(_part(square, holes=(on_axis,))) == (0, 90, 180, 270)
    assert _turns(_part(square, holes=(on_axis, side))) == (0,)


def test_bar_frame_turned_about_its_axis_keeps_the_axis():
    bar = BarGeometry(0.4, (0.02, 0.03), 0.04)
    for k in range(6):
        T = bar.turned(k * np.pi / 3)
        on_axis = np.array([0.25, 0.02, 0.03, 1.0])
        assert np.allclose(T @ on_axis, on_axis)
        assert np.allclose(T[:3, 0], [1.0, 0.0, 0.0])
    assert np.allclose(bar.turned(np.pi)[:3, 1], [0.0, -1.0, 0.0])


def test_the_hexagonal_stool_legs_turn_by_sixths():
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.capability import part_model
    from ikeabot.demo.cell import bar_geometry, cell_work_frame
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit

    kit = load_kit(KITS / "hex_stool" / "hex_stool.yaml")
    bp = make_blueprint(kit, DEFAULT_ROBOTS, work=cell_work_frame)
    legs = [p for p in bp.parts if p != bp.root]
    assert legs and all(
        _degrees(bar_geometry(part_model(bp, p), bp.part_type(p)).turns)
        == (0, 60, 120, 180, 240, 300)
        for p in legs
    )
