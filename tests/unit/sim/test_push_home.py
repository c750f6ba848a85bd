"""A carried standing panel whose leading-face fingers sit where its partners' ends will be
(a cube shelf's last side, carried across its face onto two panels standing at its ends) is
let go short of home and pushed the rest of the way from its far face
(`ikeabot.sim.skills.push_home`): the partners stay where they were seated."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pybullet as pb
import pytest
from scipy.spatial.transform import Rotation

from ikeabot.sim.skills.carry import edge_grasps
from ikeabot.sim.skills.push_home import pads_blocked
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, inv, rot4, trans

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
#: The side: 0.018 x 0.3 x 0.4 m standing on its 0.4 m edge, its face's normal along world x.
SIDE = (0.009, 0.15, 0.2)
#: Its goal: the leading face at x = 0.382 (the panels' free ends), spanning y -0.2..0.2.
SIDE_GOAL = trans(0.391, 0.0, 0.33) @ rot4((1, 0, 0), math.pi / 2)
#: A panel standing on its 0.3 m edge: 0.364 x 0.018 x 0.3 m, its end at x = 0.382.
PANEL = (0.182, 0.009, 0.15)


def _blocked(panel_y: float) -> bool:
    """Whether the side's grasps are blocked with two panels at y = +-`panel_y` (centres)."""
    with World() as w:
        for k, s in enumerate((-1.0, 1.0)):
            T = trans(0.2, s * panel_y, 0.33)
            w.add_part(PartSpec(f"panel[{k}]", "panel", T, PANEL, 0.5, (0.0, 0.0, 0.0)))
        start = trans(1.5, 0.0, 0.0) @ SIDE_GOAL
        w.add_part(PartSpec("side", "side", start, SIDE, 0.9, (0.0, 0.0, 0.0)))
        T_part = w.part_pose("side")
        grasps = edge_grasps(T_part, SIDE, (0.0, 0.0, 0.0), np.array([-1.0, 0.0, 0.0]))
        local = [inv(T_part) @ np.array([*g.point, 1.0]) for g in grasps]
        d = np.array([-1.0, 0.0, 0.0])
        return pads_blocked(w, "side", SIDE_GOAL, local, grasps, d, 0.009, 0.02)


def test_fingers_where_the_partners_ends_will_be_are_blocked() -> None:
    # the panels flush with the side's ends (a cube shelf): the leading finger, 2 cm in from
    # each end, would be inside a panel's end
    assert _blocked(0.191)
    # the panels 6 cm in (a bookshelf's shelves stand well inside its sides' ends): clear
    assert not _blocked(0.14)


@pytest.mark.slow
def test_the_cube_shelf_side_is_pushed_home_onto_the_panels_free_ends() -> None:
    """In the cube shelf's cell, both panels seated on the base side: the second side is
    carried across its face, let go short of their free ends and pushed home. Every hole
    pair meets, the side is within 2 mm / 1 deg of its blueprint pose, and the panels have
    not been shoved round on their seats (within 0.2 deg; they leaned ~1 deg when the
    fingers jammed between the side and their ends)."""
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, hole_pairs, plan_layout
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.sim.joins import pair_errors
    from ikeabot.sim.skills import run_skills
    from ikeabot.sim.skills.carry import CarryPlace
    from ikeabot.sim.skills.engage import engage_on_holes

    bp = make_blueprint(load_kit(KITS / "cube_shelf" / "cube_shelf.yaml"), DEFAULT_ROBOTS)
    roles = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}
    layout = plan_layout(bp, roles | {"assembler_2": "AssemblyRobot"})
    with World() as w:
        cell = build_cell(w, bp, layout, 0)
        w.step(10)
        root = cell.root
        T_root = w.part_pose(root)
        for p in ("panel[0]", "panel[1]"):  # the slides' outcome: seated at their poses
            spec = w.parts[p]
            T = T_root @ bp.parts[p][1] @ trans(*spec.center_in_part)
            quat = Rotation.from_matrix(T[:3, :3]).as_quat()
            pb.resetBasePositionAndOrientation(
                w.part_body(p), T[:3, 3].tolist(), list(quat), physicsClientId=w.client
            )
            on = SimpleNamespace(
                part=p,
                base_part=root,
                target_in_base=bp.parts[p][1],
                pairs=hole_pairs(bp, p),
                seat=True,
                capture=0.003,
                axial=0.004,
            )
            engage_on_holes(w, on, "test")
        w.step(30)
        seated = {p: inv(w.part_pose(root)) @ w.part_pose(p) for p in ("panel[0]", "panel[1]")}
        part = "side[1]"
        robots = (cell.robots["deliverer"], cell.robots["assembler_2"])
        pairs = hole_pairs(bp, part)
        carry = CarryPlace(robots, part, root, bp.parts[part][1], pairs, seat=True)
        (res,) = run_skills(w, [carry], max_time=150.0)
        assert res.ok, res.message
        w.step(60)
        errors = pair_errors(w, part, root, pairs)
        assert max(e[0] for e in errors) <= 0.003 and max(e[1] for e in errors) <= 0.004
        T = inv(w.part_pose(root)) @ w.part_pose(part)
        assert np.linalg.norm(T[:3, 3] - bp.parts[part][1][:3, 3]) <= 0.002
        assert math.degrees(angle_between(T[:3, :3], bp.parts[part][1][:3, :3])) <= 1.0
        for p, before in seated.items():
            now = inv(w.part_pose(root)) @ w.part_pose(p)
            assert math.degrees(angle_between(now[:3, :3], before[:3, :3])) <= 0.2, p
        print(f"cube shelf side pushed home: {res.duration:.1f} s")
