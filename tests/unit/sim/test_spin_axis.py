"""Which parts are solids of revolution about a hole axis (a round leg turns freely on its dowel)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import trimesh

from ikeabot.kit import load_kit
from ikeabot.kit.model import Shape, frozen_array
from ikeabot.sim.bodies import is_solid_of_revolution, spin_axis
from ikeabot.transforms import rot4, trans

ROOT = Path(__file__).resolve().parents[3]
Z = (0.0, 0.0, 1.0)
ORIGIN = (0.0, 0.0, 0.0)


def _mesh(mesh: trimesh.Trimesh, T: np.ndarray | None = None) -> Shape:
    return Shape(
        "mesh",
        frozen_array(np.eye(4) if T is None else T),
        vertices=frozen_array(mesh.vertices),
        faces=np.asarray(mesh.faces, dtype=np.int64),
    )


def test_faceted_cylinder_mesh_is_round_but_a_square_leg_is_not():
    round_leg = _mesh(trimesh.creation.cylinder(radius=0.02, height=0.4, sections=48))
    square_leg = _mesh(trimesh.creation.box(extents=[0.04, 0.04, 0.4]))
    coarse = _mesh(trimesh.creation.cylinder(radius=0.02, height=0.4, sections=6))
    assert is_solid_of_revolution([round_leg], ORIGIN, Z)
    assert not is_solid_of_revolution([square_leg], ORIGIN, Z)
    assert not is_solid_of_revolution([coarse], ORIGIN, Z)


def test_axis_must_be_the_shapes_axis():
    leg = _mesh(trimesh.creation.cylinder(radius=0.02, height=0.4, sections=48))
    assert not is_solid_of_revolution([leg], (0.01, 0.0, 0.0), Z)
    assert not is_solid_of_revolution([leg], ORIGIN, (1.0, 0.0, 0.0))
    tilted = Shape("cylinder", frozen_array(rot4((1, 0, 0), math.pi / 2)), radius=0.02, height=0.4)
    assert is_solid_of_revolution([tilted], ORIGIN, (0.0, 1.0, 0.0))
    assert not is_solid_of_revolution([tilted], ORIGIN, Z)
    ball = Shape("sphere", frozen_array(trans(0, 0, 0.3)), radius=0.03)
    assert is_solid_of_revolution(
        [Shape("cylinder", frozen_array(np.eye(4)), radius=0.02, height=0.4), ball], ORIGIN, Z
    )
    box = Shape("box", frozen_array(np.eye(4)), half_extents=(0.02, 0.02, 0.2))
    assert not is_solid_of_revolution([box], ORIGIN, Z)


def test_kit_parts():
    stool = load_kit(ROOT / "examples/kits/three_leg_stool/three_leg_stool.yaml")
    p, a = spin_axis(stool.part("leg"))
    assert np.allclose(p, 0.0) and np.allclose(a, Z)
    assert spin_axis(stool.part("seat")) is None  # round, but its holes are off the axis
    lack = load_kit(ROOT / "examples/kits/lack/lack.yaml")
    assert spin_axis(lack.part("leg")) is None
    assert spin_axis(lack.part("table_top")) is None
