"""Two robots stand a panel on the floor at a fixed world pose (`StandPlace`, the floor
build's `stand_<part>`): a bench's 0.03 x 0.3 x 0.42 m leg panel (0.17 kg, beyond one
wrist standing), taken from a rack by its upright side edges, carried across its face and
let go once at its pose; it then stands on its lower edge within 5 mm / 3 deg of it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import run_skills
from ikeabot.sim.skills.carry import CarryPlace
from ikeabot.sim.skills.stand import StandPlace
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, trans

#: The leg panel, its thin axis along y: box [0, 0.3] x [0, 0.03] x [0, 0.42] in its frame.
HALF = (0.15, 0.015, 0.21)
MASS = 0.17
#: In its rack: standing between two low walls, its lower edge 1 cm up on a plinth.
START = trans(0.0, -0.45, 0.01)
#: On the floor 0.4 m across its face from the rack.
GOAL = trans(0.0, -0.05, 0.0)


def _cell(w: World):
    w.add_floor()
    c = START @ np.array([*HALF, 1.0])
    low = float(START[2, 3])
    w.add_static_box("rack", (c[0], c[1], low / 2), (0.1, 0.015, low / 2))
    for k, side in enumerate((-1.0, 1.0)):
        w.add_static_box(f"wall_{k}", (c[0], c[1] + side * 0.026, low + 0.03), (0.1, 0.01, 0.03))
    w.add_part(PartSpec("leg", "panel", START, HALF, MASS, HALF))
    return (
        add_robot(w, "r0", (-0.6, -0.9, 0.0)),
        add_robot(w, "r1", (0.9, -0.9, math.pi)),
    )


def test_a_stand_has_no_holes_and_goes_straight_down_in_the_world_frame() -> None:
    with World() as w:
        r0, r1 = _cell(w)
        stand = StandPlace((r0, r1), "leg", GOAL)
        assert np.allclose(stand.goal(w), GOAL) and np.allclose(stand.direction(), [0, 0, -1])
        assert isinstance(stand, CarryPlace) and stand.pairs == ()
        from ikeabot.sim.skills.base import SkillFailure

        with pytest.raises(SkillFailure, match="no joined holes"):
            CarryPlace((r0, r1), "leg", "rack", GOAL, ())  # the carry itself still needs them
        # held 1 cm off its pose (on its rack, far from it): it is not let go
        with pytest.raises(SkillFailure, match=r"off its pose on the floor \(at most 5 mm"):
            stand.set_down(w)
        near = StandPlace((r0, r1), "leg", trans(0.0, 0.0, -0.002) @ START)
        near.set_down(w)  # at its pose, the release gap above it
        shifted = StandPlace((r0, r1), "leg", trans(0.006, 0.0, -0.002) @ START)
        with pytest.raises(SkillFailure, match="6.0 mm and 0.0 deg"):
            shifted.set_down(w)


@pytest.mark.slow
def test_two_robots_stand_a_leg_panel_on_the_floor_at_its_pose() -> None:
    with World() as w:
        r0, r1 = _cell(w)
        w.step(20)
        stand = StandPlace((r0, r1), "leg", GOAL, lift=0.08)  # clear of the rack's walls
        (res,) = run_skills(w, [stand], max_time=150.0)
        assert res.ok, res.message
        assert sum(stand.loads) == pytest.approx(MASS, rel=0.1)
        assert r0.holding is None and r1.holding is None
        assert "leg" not in w.threads  # nothing holds it: it stands by its own weight
        w.step(round(1.0 / w.dt))  # a second after letting go
        T = w.part_pose("leg")
        mm = float(np.linalg.norm(T[:3, 3] - GOAL[:3, 3])) * 1000
        deg = math.degrees(angle_between(T[:3, :3], GOAL[:3, :3]))
        assert mm <= 5.0 and deg <= 3.0, (mm, deg)
        print(f"stand: {res.duration:.1f} s simulated, {mm:.1f} mm, {deg:.2f} deg off")
