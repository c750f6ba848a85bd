"""One robot slides a standing panel along the platform onto level dowels: a bookshelf's
shelf, built on its back, waits in line with its dowels and is pushed home by its free end
(`ikeabot.sim.skills.slide`); the grasp geometry and its refusals need no simulation."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.slide import slide_axis, trailing_grasp
from ikeabot.transforms import angle_between, rot4, trans

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
HALF = (0.282, 0.14, 0.009)  # a bookshelf shelf: 0.564 x 0.28 x 0.018 m
CENTRE = np.array(HALF)
#: Standing on its long edge (its 0.28 m side vertical, its thickness along world y).
STANDING = trans(0.1, -0.45, 0.46) @ rot4((1, 0, 0), -math.pi / 2)


def test_the_grasp_is_at_the_trailing_end_coming_in_along_the_push() -> None:
    g = trailing_grasp(STANDING, HALF, CENTRE, np.array([-1.0, 0.0, 0.0]), depth=0.02)
    # the end away from the dowels (x = 0.664), 2 cm in, at the panel's mid height
    assert np.allclose(g.point, [0.1 + 0.564 - 0.02, -0.441, 0.32], atol=1e-9)
    assert np.allclose(g.approach, [-1, 0, 0]) and np.allclose(g.roll, [0, 0, 1])
    # pushed the other way, the other end
    g = trailing_grasp(STANDING, HALF, CENTRE, np.array([1.0, 0.0, 0.0]), depth=0.02)
    assert np.allclose(g.point, [0.12, -0.441, 0.32], atol=1e-9)


@pytest.mark.parametrize(
    ("T", "d", "why"),
    [
        (trans(0, 0, 0.2), (-1.0, 0.0, 0.0), "does not stand on an edge"),
        (STANDING, (0.0, 0.0, -1.0), "its holes are not level"),
        (STANDING, (0.0, 1.0, 0.0), "do not run along its length"),
    ],
)
def test_a_panel_that_cannot_be_slid_is_refused_saying_why(T, d, why: str) -> None:
    d = np.array(d)
    _k, reason = slide_axis(T[:3, :3], HALF, d)
    assert reason is not None and why in reason
    with pytest.raises(SkillFailure, match=why):
        trailing_grasp(T, HALF, CENTRE, d)


@pytest.mark.slow
def test_one_robot_slides_a_bookshelf_shelf_onto_its_dowels(tmp_path: Path) -> None:
    """In the bookshelf's cell (built on its back), the shelf starts 8 cm short of its
    dowels; one robot pushes it home: every hole pair meets, the dowels are seated, the
    shelf is within a millimetre of its blueprint pose, the world reads it as joined, and the
    fence kept the base side panel where it stood on its edge."""
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, hole_pairs, plan_layout
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.monitor.mapping import observe
    from ikeabot.sim.joins import JoinState, pair_errors
    from ikeabot.sim.skills import run_skills
    from ikeabot.sim.skills.slide import SlidePlace
    from ikeabot.sim.world import World

    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), DEFAULT_ROBOTS)
    roles = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}
    layout = plan_layout(bp, roles | {"assembler_2": "AssemblyRobot"})
    part = "shelf[0]"
    with World() as w:
        cell = build_cell(w, bp, layout, 0)
        w.step(10)
        T_base = w.part_pose(cell.root).copy()
        start = np.linalg.inv(T_base) @ w.part_pose(part)
        assert np.linalg.norm(start[:3, 3] - bp.parts[part][1][:3, 3]) > 0.07
        robot = cell.robots["assembler"]
        pairs = hole_pairs(bp, part)
        skill = SlidePlace(robot, part, cell.root, bp.parts[part][1], pairs, seat=True)
        (res,) = run_skills(w, [skill], max_time=120.0)
        assert res.ok, res.message
        state = w.threads[part]
        assert isinstance(state, JoinState) and state.fastened
        assert robot.holding is None
        w.step(60)
        errors = pair_errors(w, part, cell.root, pairs)
        assert max(e[0] for e in errors) <= 0.001 and max(e[1] for e in errors) <= 0.001
        T = np.linalg.inv(w.part_pose(cell.root)) @ w.part_pose(part)
        assert np.linalg.norm(T[:3, 3] - bp.parts[part][1][:3, 3]) <= 0.001
        # the fence held the base panel on its edge while the shelf was pushed onto it
        moved = w.part_pose(cell.root)
        assert np.linalg.norm(moved[:3, 3] - T_base[:3, 3]) <= 0.001
        assert angle_between(moved[:3, :3], T_base[:3, :3]) <= np.radians(0.1)
        seen = observe(cell, [("side_panel[0].hole_0", "attached_to")])
        assert seen[("side_panel[0].hole_0", "attached_to")] == "shelf[0].hole_0"
