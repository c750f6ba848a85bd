"""Part bodies from kit geometry: boxes, cylinders, spheres, meshes and several at once."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest
import trimesh

from ikeabot.kit.model import Shape, frozen_array
from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.bodies import mass_properties
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import rot4, trans

ROOT = Path(__file__).resolve().parents[3]


def _shape(kind: str, T: np.ndarray | None = None, **kw) -> Shape:
    return Shape(kind, frozen_array(np.eye(4) if T is None else T), **kw)


def _mesh(mesh: trimesh.Trimesh, T: np.ndarray | None = None) -> Shape:
    return _shape(
        "mesh",
        T,
        vertices=frozen_array(mesh.vertices),
        faces=np.asarray(mesh.faces, dtype=np.int64),
    )


def test_primitive_volumes_and_inertia_are_the_textbook_ones() -> None:
    box = mass_properties([_shape("box", half_extents=(0.2, 0.1, 0.05))])
    assert box.volume == pytest.approx(0.4 * 0.2 * 0.1)
    m = 2.0
    assert np.diag(box.scaled(m)) == pytest.approx(
        [m * (0.2**2 + 0.1**2) / 12, m * (0.4**2 + 0.1**2) / 12, m * (0.4**2 + 0.2**2) / 12]
    )
    cyl = mass_properties([_shape("cylinder", radius=0.02, height=0.4)])
    assert cyl.volume == pytest.approx(math.pi * 0.02**2 * 0.4)
    assert np.diag(cyl.scaled(m))[2] == pytest.approx(m * 0.02**2 / 2)
    assert np.diag(cyl.scaled(m))[0] == pytest.approx(m * (3 * 0.02**2 + 0.4**2) / 12)
    ball = mass_properties([_shape("sphere", radius=0.1)])
    assert np.diag(ball.scaled(m)) == pytest.approx([0.4 * m * 0.01] * 3)


def test_a_mesh_counts_as_the_solid_it_bounds() -> None:
    mesh = trimesh.creation.cylinder(radius=0.03, height=0.4, sections=64)
    T = trans(0.0, 0.0, 0.2)
    props = mass_properties([_mesh(mesh, T)])
    exact = mass_properties([_shape("cylinder", T, radius=0.03, height=0.4)])
    assert props.volume == pytest.approx(exact.volume, rel=0.01)
    assert props.com == pytest.approx([0.0, 0.0, 0.2], abs=1e-6)
    assert np.diag(props.inertia) == pytest.approx(np.diag(exact.inertia), rel=0.02)
    # An open mesh (one face missing) counts as its convex hull.
    open_mesh = trimesh.Trimesh(mesh.vertices, mesh.faces[1:], process=False)
    assert mass_properties([_mesh(open_mesh, T)]).volume == pytest.approx(props.volume, rel=0.01)


def test_several_shapes_combine_by_the_parallel_axis_theorem() -> None:
    a = _shape("box", trans(0.0, 0.0, 0.0), half_extents=(0.05, 0.05, 0.05))
    b = _shape("box", trans(0.3, 0.0, 0.0), half_extents=(0.05, 0.05, 0.05))
    props = mass_properties([a, b])
    one = mass_properties([a])
    assert props.volume == pytest.approx(2 * one.volume)
    assert props.com == pytest.approx([0.15, 0.0, 0.0])
    iyy = 2 * (one.inertia[1, 1] + one.volume * 0.15**2)
    assert props.inertia[1, 1] == pytest.approx(iyy)
    assert props.inertia[0, 0] == pytest.approx(2 * one.inertia[0, 0])


def _rest(spec: PartSpec, seconds: float = 1.5) -> tuple[np.ndarray, tuple]:
    with World() as w:
        w.add_floor()
        body = w.add_part(spec)
        w.step(int(seconds / w.dt))
        return w.part_pose(spec.name), pb.getDynamicsInfo(body, -1, physicsClientId=w.client)


def test_a_round_leg_rolls_to_rest_on_its_side_with_its_own_inertia() -> None:
    shape = _shape("cylinder", trans(0.0, 0.0, 0.2), radius=0.02, height=0.4)
    lying = trans(0.0, 0.0, 0.05) @ rot4((1, 0, 0), math.pi / 2)
    T, info = _rest(PartSpec("leg", "bar", lying, (0, 0, 0), 0.1, shapes=(shape,)))
    axis_point = T @ np.array([0.0, 0.0, 0.2, 1.0])
    assert axis_point[2] == pytest.approx(0.02, abs=0.002)  # on its side: axis one radius up
    assert info[2] == pytest.approx([0.1 * (3 * 0.0004 + 0.16) / 12] * 2 + [0.1 * 0.0004 / 2])


def test_a_mesh_leg_from_the_kit_stands_on_its_end() -> None:
    from ikeabot.kit import load_kit

    kit = load_kit(ROOT / "examples" / "kits" / "three_leg_stool" / "three_leg_stool.yaml")
    shapes = kit.part("leg").shapes
    assert {s.kind for s in shapes} == {"mesh"}
    T, info = _rest(PartSpec("leg", "bar", trans(0.5, 0.0, 0.01), (0, 0, 0), 0.1, shapes=shapes))
    assert T[2, 3] == pytest.approx(0.0, abs=0.002)  # its z = 0 end on the floor, upright
    assert T[2, 2] == pytest.approx(1.0, abs=1e-3)
    props = mass_properties(shapes)
    assert props.com[2] == pytest.approx(0.21, abs=0.002)
    assert info[2][2] == pytest.approx(0.1 * 0.018**2 / 2, rel=0.05)


def test_a_part_of_two_boxes_collides_as_both() -> None:
    a = _shape("box", trans(0.0, 0.0, 0.05), half_extents=(0.05, 0.05, 0.05))
    b = _shape("box", trans(0.3, 0.0, 0.02), half_extents=(0.05, 0.05, 0.02))
    sphere = _shape("sphere", trans(0.15, 0.0, 0.03), radius=0.03)
    spec = PartSpec(
        "dumbbell", "bar", trans(0.0, 0.0, 0.001), (0, 0, 0), 0.2, shapes=(a, b, sphere)
    )
    T, _ = _rest(spec)
    # It rests flat on both boxes (their bottoms at z = 0): none sinks through the floor.
    low = min(
        float((T @ np.array([x, y, 0.0, 1.0]))[2]) for x in (0.25, 0.35) for y in (-0.05, 0.05)
    )
    assert low > -0.003
    assert abs(T[2, 3]) < 0.003


@pytest.mark.slow
def test_a_robot_picks_up_the_stools_stl_leg_about_its_axis() -> None:
    """The STL leg lying on the floor (its bar frame: x along the leg from its dowel end) is
    grasped top-down across its diameter and carried upright, as a box bar is."""
    from ikeabot.kit import load_kit
    from ikeabot.sim.bodies import shapes_in
    from ikeabot.sim.robot import add_robot
    from ikeabot.sim.skills import PickUp, run_skills

    kit = load_kit(ROOT / "tests" / "unit" / "demo" / "kits" / "mesh_stool" / "mesh_stool.yaml")
    leg = kit.part("leg").shapes
    # Bar frame: x along the leg's z, the round section in [0, 0.034]^2 (its bounding box).
    bar_in_part = np.eye(4)
    bar_in_part[:3, :3] = np.column_stack([(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    bar_in_part[:3, 3] = (-0.017, -0.017, 0.0)
    shapes = shapes_in(leg, np.linalg.inv(bar_in_part))
    assert shapes and shapes[0].kind == "mesh"
    bar = BarGeometry(0.40, (0.017, 0.017), 0.034)
    with World() as w:
        w.add_floor()
        half = (0.20, 0.017, 0.017)
        spec = PartSpec("leg", "bar", trans(1.2, -1.6, 0.0), half, 0.016, half, shapes=shapes)
        w.add_part(spec)
        r = add_robot(w, "r0", (0.5, -1.2, np.pi / 2))
        (res,) = run_skills(w, [PickUp(r, "leg", bar)], max_time=60.0)
        assert res.ok, res.message
        T = w.part_pose("leg")
        assert r.holding == "leg" and T[2, 0] > 0.99 and T[2, 3] > 0.15
