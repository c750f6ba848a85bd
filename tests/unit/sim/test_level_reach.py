"""How high a level hand reaches, and the grasp a bar gets for a hole high up.

`level_height` comes from the youBot's kinematic model (pinocchio IK); `high_grasp` holds a
bar lower down when the hole it goes into is high (the stacked stool's lower top, 0.48 m up)
and leaves the grasp alone for a hole as low as the Lack's. The stool's lower legs, which go
into a hole of the lower top (a part placed before them), pass the capability check.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import check_part
from ikeabot.kinematics.ik import IkTarget, solve_ik_multi
from ikeabot.kinematics.model import YoubotModel
from ikeabot.kit import load_kit
from ikeabot.sim.skills.manipulation import (
    MIN_GRASP,
    MIN_LIFT,
    PLACE_REACH,
    PLANNED_LIFT,
    PRE_LIFT,
    TIP_CLEARANCE,
    high_grasp,
)
from ikeabot.sim.skills.reach import level_height, reach_seeds

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"


def test_the_level_hand_reaches_to_the_height_found_and_no_higher() -> None:
    ym = YoubotModel.build()
    top = level_height(ym, PLACE_REACH)
    assert 0.45 < top < 0.60
    level = np.array([1.0, 0.0, 0.0])

    def reached(z: float) -> bool:
        res = solve_ik_multi(ym, reach_seeds(ym), IkTarget(np.array([PLACE_REACH, 0.0, z]), level))
        return res.converged

    assert reached(top - 0.002)
    assert not reached(top + 0.01)
    # further out the arm is straighter: it reaches less high
    assert level_height(ym, PLACE_REACH + 0.1) < top


def test_a_bar_for_a_low_hole_keeps_its_grasp() -> None:
    assert high_grasp(0.52, 0.23, 0.23) == 0.23  # the Lack: the top face 0.23 m up


def test_a_bar_for_a_high_hole_is_held_nearer_its_hole_end() -> None:
    top, hole = 0.522, 0.48
    s = high_grasp(top, hole, 0.17)
    assert MIN_GRASP <= s < 0.17
    insert = hole + 0.010 + TIP_CLEARANCE + s  # the TCP with the tip at the hole's mouth
    assert insert + PLANNED_LIFT == pytest.approx(top) or s == MIN_GRASP
    assert insert + MIN_LIFT < top  # Place's least lift, with room to spare
    assert insert + PRE_LIFT > top  # the default lift would not have fitted


def test_a_hole_out_of_reach_gets_the_lowest_grasp() -> None:
    assert high_grasp(0.52, 0.60, 0.17) == MIN_GRASP


def test_the_stools_lower_legs_go_into_the_lower_top() -> None:
    bp = make_blueprint(
        load_kit(KITS / "stool" / "stool.yaml"), ("deliverer", "assembler", "assembler_2")
    )
    leg = next(p for p in bp.parts if p.startswith("lower_leg"))
    assert {j.a_part for j in bp.joins if j.b_part == leg} == {"lower_top"}
    model = check_part(bp, leg)
    assert model.bar_in_part is not None and model.panel is None


def test_the_highest_level_hand_is_the_level_height_at_its_best_reach() -> None:
    """One computation of the level reach: the capability check's height (the base free to
    stand anywhere) is `level_height` at its best distance, at least the place reach's and
    higher than further out; the demo's `level_reach_height` is that number."""
    from ikeabot.demo.reach import level_reach_height
    from ikeabot.sim.skills.reach import REACH_TOL, highest_level, highest_level_of

    ym = YoubotModel.build()
    top = highest_level(ym)
    at_place = level_height(ym, PLACE_REACH)
    assert at_place <= top < at_place + 0.005
    assert level_height(ym, 0.30) < top and level_height(ym, 0.55) < top
    assert level_reach_height() == highest_level_of() == top
    assert f"{top:.2f}" == "0.53" and REACH_TOL <= 0.01


def test_the_tool_from_above_holds_its_ring_up_to_the_height_found() -> None:
    """A fastener driven level is turned by the tool coming from above (`Fasten`): its ring,
    the ring's offset below the down-pointing TCP, is held up to `from_above_height` and no
    higher (about 0.15 m up: below the bench stretcher's upper screws, 0.165 m)."""
    from ikeabot.demo.panel_fasteners import ring_reachable
    from ikeabot.kinematics.ik import IkTarget, solve_ik_multi
    from ikeabot.sim.robot import TOOL_RING_CENTER
    from ikeabot.sim.skills.fasten import DOWN_REACH, RING_STAND_OFF, Fastener
    from ikeabot.sim.skills.reach import from_above_height, reach_seeds

    ym = YoubotModel.build()
    ahead = float(TOOL_RING_CENTER[2])
    top = from_above_height(ym, DOWN_REACH, ahead)
    assert 0.13 < top < 0.165
    down, roll = np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0])
    for z, held in ((top - 0.002, True), (top + 0.005, False)):
        target = IkTarget(np.array([DOWN_REACH, 0.0, z + ahead]), down, roll)
        assert solve_ik_multi(ym, reach_seeds(ym), target).converged is held
    f = Fastener("screw", "p", "p", (0.0, 0.0, 0.0), (1.0, 0.0, 0.0))
    drive = np.array([1.0, 0.0, 0.0])  # level: the ring stands off sideways, at the head's height
    assert ring_reachable(ym, f, np.array([RING_STAND_OFF, 0.0, top - 0.002]), drive)


def test_the_level_hand_rolled_a_quarter_turn_holds_a_band_of_heights() -> None:
    """A fastener driven level higher than the tool from above holds is turned with the wrist
    rolled a quarter turn (the ring's axis level, across the approach, which points
    `SIDE_TILT` down): `side_band` is where that pose holds the ring, the base free
    (whole-body IK), the roll checked (`side_ok`). A ring 0.26 m up (the cube shelf's cams) is held, one 0.6 m up not,
    and `ring_reachable` agrees (within `REACH_MARGIN`)."""
    from ikeabot.demo.panel_fasteners import ring_reachable
    from ikeabot.sim.skills.fasten import RING_STAND_OFF, Fastener
    from ikeabot.sim.skills.reach import REACH_MARGIN, side_band, side_band_of, side_ok

    ym = YoubotModel.build()
    low, high = side_band(ym)
    assert (low, high) == side_band_of()
    assert low < 0.05 and 0.36 < high < 0.44  # measured: 0.002, 0.397
    assert side_ok(ym, 0.26) and not side_ok(ym, 0.60)
    assert side_ok(ym, low + 0.003) and not side_ok(ym, high + 0.01)
    f = Fastener("cam", "p", "p", (0.0, 0.0, 0.0), (-1.0, 0.0, 0.0))
    drive = np.array([-1.0, 0.0, 0.0])
    for z, held in ((0.26, True), (0.60, False), (high - REACH_MARGIN + 0.002, False)):
        head = np.array([-RING_STAND_OFF, 0.0, z])
        assert ring_reachable(ym, f, head, drive) is held, z
