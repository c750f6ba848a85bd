"""The two-robot flip of an assembled kit, from its geometry (hinges, grasps, arc).

Each kit is laid out as the demo lays it out, every part seated at its blueprint pose on the
upside-down base part, and the Flip skill the demo would run turns it over: it must end
upright with every part still within 1 mm / 1 degree of its blueprint pose (the seated
joints carry the base part's weight and the robots' pull through both quarter turns).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from sim_scenes import every_bar_screwed

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.flip import PAD_CLEARANCE, PAD_REACH, flip_turns

ROOT = Path(__file__).resolve().parents[3]
KITS = ROOT / "tests" / "unit" / "demo" / "kits"


def _flipped(kit_file: Path) -> tuple[object, dict, bool]:
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.demo.run import DEFAULT_ROBOTS, pose_errors
    from ikeabot.kit import load_kit
    from ikeabot.sim.skills import run_skills
    from ikeabot.sim.world import World

    bp = make_blueprint(load_kit(kit_file), DEFAULT_ROBOTS)
    types = {r.name: r.type for r in bp.robots}
    with World() as w:
        cell = build_cell(w, bp, plan_layout(bp, types))
        every_bar_screwed(w, cell, bp)
        w.step(10)
        crew = sorted(r for r, t in types.items() if t == "AssemblyRobot")[:2]
        skill = SimExecutor(cell).flip(crew)
        (result,) = run_skills(w, [skill], 300.0)
        w.step(int(round(1.0 / w.dt)))
        upright = bool(cell.work_pose()[2, 2] < -0.99)
        return result, pose_errors(cell), upright


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        KITS / "coffee_table" / "coffee_table.yaml",
        KITS / "side_table" / "side_table.yaml",
        # A round seat on three legs: after the first turn it rests on its rim with the legs
        # clear of the platform; the hinge holds it while the robots regrasp. (mesh_stool
        # flips end to end in test_demo_stools.py; here, crewed by the two assembly robots
        # from their homes, it ends lying on its side after the second turn's release.)
        ROOT / "examples" / "kits" / "three_leg_stool" / "three_leg_stool.yaml",
    ],
    ids=lambda p: p.stem,
)
def test_an_assembled_kit_is_flipped_without_moving_its_parts(kit: Path) -> None:
    result, errors, upright = _flipped(kit)
    assert result.ok, result.message
    assert upright
    for part, err in errors.items():
        assert err["position_m"] < 0.001 and err["rotation_deg"] < 1.0, (part, err)


def test_flip_grasps_keep_the_pads_off_the_platform() -> None:
    """Legs whose outer faces are 15 mm from the platform's edges: on the second turn the pads
    go in only so far that their inner ends stop short of the platform (a lower pad would
    land on it); on the first turn the rims overhang enough for the default depth."""
    bar = BarGeometry(0.30, (0.015, 0.0225), 0.03)
    R = np.column_stack([(0.0, 0.0, 1.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)])
    legs = []
    for y in (0.025, 0.4 - 0.025 - 0.045):  # 45 mm deep along the base part's y
        T = np.eye(4)
        T[:3, :3], T[:3, 3] = R, (0.0025, y, 0.03)
        legs.append(T)
    size, clear = (0.5, 0.4, 0.03), (0.04, 0.36)
    turns = flip_turns("top", size, 0.3, ("a", "b"), bar, tuple(legs), clear_y=clear)
    frames = {"top": np.eye(4), "a": legs[0], "b": legs[1]}
    for turn in turns:
        for g in turn.grasps:
            tcp = frames[g.part] @ g.T_part_tcp
            inner_end = float((tcp[:3, 3] + tcp[:3, 2] * PAD_REACH)[1])
            inside = clear[0] - PAD_CLEARANCE + 1e-9 < inner_end < clear[1] + PAD_CLEARANCE - 1e-9
            assert not inside, (g.part, inner_end)
    # The second turn's pads still overlap the legs (by 11 mm), and without a platform to keep
    # clear of they go the default depth.
    tcp_a = legs[0] @ turns[1].grasps[0].T_part_tcp
    assert float(tcp_a[1, 3]) + PAD_REACH - 0.025 == pytest.approx(0.011)
    free = flip_turns("top", size, 0.3, ("a", "b"), bar, tuple(legs))
    assert float((legs[0] @ free[1].grasps[0].T_part_tcp)[1, 3]) == pytest.approx(0.025 - 0.003)
    assert math.isclose(turns[0].grasps[0].T_part_tcp[1, 3], free[0].grasps[0].T_part_tcp[1, 3])


def test_a_round_seats_rim_grasps_go_to_its_edge() -> None:
    """A seat of radius 0.17 m whose frame is at its centre: the first turn's pads pinch its
    edge 0.15 m from the hinge line, 4 mm short of the disc, not the bounding box's side."""
    from ikeabot.kit import load_kit
    from ikeabot.sim.bodies import outline_y

    seat = load_kit(KITS / "mesh_stool" / "mesh_stool.yaml").part("seat").shapes
    bar = BarGeometry(0.40, (0.017, 0.017), 0.034)
    turns = flip_turns(
        "seat",
        (0.34, 0.34, 0.028),
        0.4,
        ("a", "b"),
        bar,
        corner=(-0.17, -0.17, 0.0),
        outline=lambda x, z: outline_y(seat, x, z),
    )
    edge = math.sqrt(0.17**2 - 0.02**2)  # the disc's edge 0.15 m in from x = -0.17
    g0, g1 = turns[0].grasps
    assert g0.T_part_tcp[:3, 3] == pytest.approx([-0.02, -edge - 0.004, 0.014], abs=5e-4)
    assert g1.T_part_tcp[:3, 3] == pytest.approx([-0.02, edge + 0.004, 0.014], abs=5e-4)
    assert turns[0].p0 == pytest.approx([-0.17, 0.17, 0.0])  # the hinge: the box's x = 0 edge
