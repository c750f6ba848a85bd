"""A bar that fell is picked up as it lies: the grasp is chosen from its observed stance,
from a side where the base is free (another robot, broken down or not, is an obstacle)."""

from __future__ import annotations

import numpy as np
import pytest

from ikeabot.monitor.stance import stance_of
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import run_skills
from ikeabot.sim.skills.recover import PickUpAsItLies, base_clear
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import rot4, trans

LEG = (0.2, 0.025, 0.025)  # half extents of a 0.4 m bar, 50 mm square


def _world(pose: np.ndarray) -> World:
    w = World()
    w.add_floor()
    w.add_part(PartSpec("bar", "Leg", pose, LEG, 0.045))
    return w


def _standing(end_up: bool) -> np.ndarray:
    """A bar on one end: its x axis up (its x = 0 end on the floor) or down."""
    return trans(1.2, -1.6, 0.4 if end_up else 0.0) @ rot4(
        [0, 1, 0], np.pi / 2 * (1 if end_up else -1)
    )


def _carried_upright(w: World, r, res) -> None:
    assert res.ok, res.message
    assert r.holding == "bar"
    T = w.part_pose("bar")
    assert T[2, 0] > 0.99  # its x axis up: carried end 0 down, as every pick-up leaves it
    assert T[2, 3] > 0.15  # off the floor


def test_stance_is_read_from_the_pose() -> None:
    with World() as w:
        w.add_floor()
        w.add_part(PartSpec("lying", "Leg", trans(0, 0, 0), LEG, 0.045))
        w.add_part(PartSpec("up", "Leg", _standing(False) @ trans(0, 0, 0), LEG, 0.045))
        tilt = trans(3.0, 0, 0.02) @ rot4([0, 1, 0], -np.radians(45))
        w.add_part(PartSpec("lean", "Leg", tilt, LEG, 0.045))
        assert stance_of(w, "lying").kind == "lying"
        st = stance_of(w, "up")
        assert st.kind == "standing" and not st.end_up and st.elevation_deg > 89
        assert stance_of(w, "lean").kind == "leaning"


def test_a_standing_bar_is_grasped_from_the_side() -> None:
    with _world(_standing(end_up=False)) as w:
        r = add_robot(w, "r0", (0.5, -1.2, np.pi / 2))
        w.step(30)
        sk = PickUpAsItLies(r, "bar")
        (res,) = run_skills(w, [sk], max_time=60.0)
        assert sk.stance is not None and sk.stance.kind == "standing"
        assert sk.how == "side"
        assert [p.name for p in res.phases][-3:] == ["close", "lift", "carry"]
        _carried_upright(w, r, res)


@pytest.mark.slow
def test_a_bar_standing_on_its_far_end_is_laid_down_then_picked_up() -> None:
    with _world(_standing(end_up=True)) as w:
        r = add_robot(w, "r0", (0.5, -1.2, np.pi / 2))
        w.step(30)
        sk = PickUpAsItLies(r, "bar")
        (res,) = run_skills(w, [sk], max_time=90.0)
        assert sk.stance is not None and sk.stance.end_up
        assert sk.how == "lay_down"
        names = [p.name for p in res.phases]
        assert names.index("lay") < names.index("let_go") < names.index("pick_up_again")
        _carried_upright(w, r, res)


def test_a_lying_bar_whose_usual_side_is_taken_is_grasped_from_another() -> None:
    with _world(trans(1.2, -1.6, 0.0)) as w:  # lying along +x, end 0 at x = 1.2
        r = add_robot(w, "r0", (0.4, -2.6, np.pi / 2))
        # a robot stands (broken down, arm away) where the usual top-down grasp puts the base
        other = add_robot(w, "broken", (0.75, -1.575, np.pi))
        w.step(30)
        usual = (1.32 - 0.42, -1.575, 0.0)
        assert not base_clear(w, r, usual, skip=tuple(w.parts))
        sk = PickUpAsItLies(r, "bar")
        (res,) = run_skills(w, [sk], max_time=60.0)
        assert sk.how == "top_down_side"
        _carried_upright(w, r, res)
        x, y, _ = r.base_pose()
        ox, oy, _ = other.base_pose()
        assert np.hypot(x - ox, y - oy) > 0.5  # it did not drive into the broken robot


def test_a_broken_down_robot_lets_what_it_holds_fall_where_it_falls() -> None:
    from ikeabot.faults import FaultPlan, parse_faults
    from ikeabot.faults.inject import Injector
    from ikeabot.sim.skills import PickUp

    with _world(trans(1.2, -1.6, 0.0)) as w:
        r = add_robot(w, "r0", (0.5, -1.2, np.pi / 2))
        (res,) = run_skills(w, [PickUp(r, "bar")], max_time=60.0)
        assert res.ok and r.holding == "bar"
        inj = Injector(FaultPlan(parse_faults("breakdown=r0@0"), 0), {"r0": r})
        assert inj.let_fall(r, w) == "bar"
        r.hold_current()  # what the executor does next: the motors hold still
        w.step(240)
        assert r.holding is None
        assert r.finger_q() > 0.02  # the fingers fell open: friction holds nothing up
        assert w.part_pose("bar")[2, 3] < 0.06  # on the floor, however it landed
