"""Between the flip's turns: the last turn takes what is left to turn, however the body
settled while the robots regrasped, and robots with nothing to do wait out of the flip's way."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from ikeabot.sim.skills.flip import angle_to_goal
from ikeabot.transforms import rot_axis

ROOT = Path(__file__).resolve().parents[3]


@pytest.mark.parametrize("settled_deg", [0.0, 6.0, -4.0])
def test_the_last_turn_takes_what_is_left(settled_deg: float) -> None:
    R0 = rot_axis((1, 0, 0), math.pi)  # upside down
    goal = R0 @ rot_axis((0, 1, 0), math.pi)  # two quarter turns about the body's y
    now = R0 @ rot_axis((0, 1, 0), math.radians(90.0 + settled_deg))
    theta = angle_to_goal(now, np.array([0.0, 1.0, 0.0]), goal)
    assert math.degrees(theta) == pytest.approx(90.0 - settled_deg, abs=1e-6)


def test_a_tilt_off_the_hinge_is_left_alone() -> None:
    goal = np.eye(3)
    now = rot_axis((1, 0, 0), math.radians(3.0)) @ rot_axis((0, 1, 0), math.radians(-50.0))
    theta = angle_to_goal(now, np.array([0.0, 1.0, 0.0]), goal)
    assert math.degrees(theta) == pytest.approx(50.0, abs=0.2)


def test_robots_wait_outside_the_flips_zone() -> None:
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import plan_layout
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.sim.skills.flip import FLIP_REACH

    bp = make_blueprint(load_kit(ROOT / "examples" / "kits" / "lack" / "lack.yaml"), DEFAULT_ROBOTS)
    layout = plan_layout(bp, {r.name: r.type for r in bp.robots})
    x_lo, x_hi, y_lo, y_hi = layout.flip_zone
    # A flipping robot stands FLIP_REACH off the base part's side: the zone reaches past it.
    assert y_hi > layout.root_half[1] + FLIP_REACH and y_lo < -(layout.root_half[1] + FLIP_REACH)
    assert x_lo < 0.0 < 2 * layout.root_half[0] < x_hi

    for home in layout.homes.values():
        x, y, _ = layout.flip_wait_spot(home)
        assert not (x_lo < x < x_hi and y_lo < y < y_hi)
        if x_lo < home[0] < x_hi and y_lo < home[1] < y_hi:
            assert x == home[0] and y * home[1] > 0  # straight out, on its own side
    far = (x_hi + 0.5, 0.0, 1.0)
    assert layout.flip_wait_spot(far) == far


class _At:
    """A robot standing somewhere (all `assign_sides` asks of one)."""

    def __init__(self, name: str, x: float, y: float) -> None:
        self.name, self.xy = name, (x, y)

    def base_pose(self) -> tuple[float, float, float]:
        return (*self.xy, 0.0)


class _Lying:
    """The body at the origin (all `assign_sides` asks of the world)."""

    def part_pose(self, body: str) -> np.ndarray:
        return np.eye(4)


def test_the_robots_take_the_sides_with_the_shorter_drive() -> None:
    from ikeabot.sim.skills.flip import FlipGrasp, QuarterTurn, assign_sides
    from ikeabot.transforms import frame_from_axes

    def rim(y: float, approach: float) -> FlipGrasp:
        T = np.eye(4)
        T[:3, :3] = frame_from_axes(np.array([1.0, 0.0, 0.0]), np.array([0.0, approach, 0.0]))
        T[:3, 3] = (0.15, y, 0.2)
        return FlipGrasp("top", T)

    turn = QuarterTurn(np.zeros(3), np.array([0.0, 1.0, 0.0]), (rim(-0.2, 1.0), rim(0.2, -1.0)))
    # Both start on the -y side: the one from far down the lane goes round to +y, the one
    # already beside the -y rim stays there (sorting by y would send it across).
    lane, beside = _At("deliverer", 2.0, -1.0), _At("assembler", -0.6, -0.95)
    first, second = assign_sides(_Lying(), [lane, beside], "top", turn)  # type: ignore[arg-type]
    assert (first.name, second.name) == ("assembler", "deliverer")
    first, second = assign_sides(_Lying(), [beside, lane], "top", turn)  # type: ignore[arg-type]
    assert (first.name, second.name) == ("assembler", "deliverer")
