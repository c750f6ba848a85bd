"""A robot that broke down is a permanent obstacle: a step whose work spot its outline blocks
works from another approach (the smallest turn that is clear and reachable), or says it is
blocked for good."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.manipulation import UP, base_pose_for
from ikeabot.sim.skills.stance import BLOCKED_FOR_GOOD, TURNS, Blocked, clear_of, clear_stance
from ikeabot.sim.world import World

#: A point worked on horizontally (a screw's ring height is of this order).
WORK = np.array([0.0, 0.0, 0.24])
REACH = 0.6


def _base_for(a: np.ndarray) -> tuple[float, float, float]:
    return base_pose_for(WORK, a, REACH)


def _targets_for(a: np.ndarray) -> list[IkTarget]:
    return [IkTarget(WORK - a * 0.05, a, UP), IkTarget(WORK, a, UP)]


def _world() -> World:
    w = World()
    w.add_floor()
    return w


def test_with_no_robot_broken_the_usual_approach_is_kept() -> None:
    with _world() as w:
        r = add_robot(w, "worker", (-1.5, -1.5, 0.0))
        got = clear_stance(
            w, r, [], np.array([0.0, 1.0, 0.0]), _base_for, _targets_for, "x", "work"
        )
        assert got.turn == 0.0 and np.allclose(got.approach, [0.0, 1.0, 0.0])


def test_a_broken_robot_on_the_work_spot_turns_the_approach_the_least_that_clears_it() -> None:
    with _world() as w:
        a0 = np.array([0.0, 1.0, 0.0])
        spot = _base_for(a0)
        r = add_robot(w, "worker", (-1.5, -1.5, 0.0))
        b = add_robot(w, "broken", (spot[0] + 0.2, spot[1] - 0.1, 0.3))  # where it stopped
        w.step(30)
        assert not clear_of(w, r, [b], spot)  # the usual spot is taken
        got = clear_stance(w, r, [b], a0, _base_for, _targets_for, "x", "work")
        assert got.turn != 0.0 and got.back == 0.0 and got.skew == 0.0
        assert clear_of(w, r, [b], _base_for(got.approach))
        # no smaller turn is clear of it
        c, s = math.cos, math.sin
        for t in TURNS:
            if t >= abs(got.turn) - 1e-9:
                break
            for turn in (t, -t):
                a = np.array(
                    [c(turn) * a0[0] - s(turn) * a0[1], s(turn) * a0[0] + c(turn) * a0[1], 0]
                )
                assert not clear_of(w, r, [b], _base_for(a))
        # the approach is the usual one turned about the vertical
        assert abs(float(np.dot(got.approach, a0)) - math.cos(got.turn)) < 1e-9


def test_no_spot_left_is_blocked_for_good() -> None:
    with _world() as w:
        a0 = np.array([0.0, 1.0, 0.0])
        r = add_robot(w, "worker", (-1.5, -1.5, 0.0))
        # broken robots all round the work point, facing it
        ring = [
            add_robot(w, f"b{k}", (*(-REACH * np.array([math.cos(y), math.sin(y)])), y))
            for k, y in enumerate(np.linspace(0, 2 * math.pi, 7)[:-1])
        ]
        w.step(30)
        with pytest.raises(Blocked) as err:
            clear_stance(w, r, ring, a0, _base_for, _targets_for, "x", "work")
        assert BLOCKED_FOR_GOOD in str(err.value) and "b0" in str(err.value)


def test_a_navigation_given_up_on_a_broken_robot_is_blocked_for_good() -> None:
    from ikeabot.recovery.around import for_good

    msg = "navigate: assembler_2 in the way of the final approach (waited 41 s)"
    assert BLOCKED_FOR_GOOD in for_good(msg, {"assembler_2"})
    assert "assembler_2 broke down" in for_good(msg, {"assembler_2"})
    assert for_good(msg, set()) == msg  # a working robot moves on: held or retried
    assert for_good(msg, {"assembler"}) == msg
    assert for_good("place: screw tip 8.9 mm off the hole", {"assembler_2"}).endswith("hole")


def test_a_broken_robot_on_the_taker_spot_turns_the_giver_first() -> None:
    from ikeabot.recovery.around import GiverTurn
    from ikeabot.sim.skills import run_skills
    from ikeabot.sim.skills.base import ik_config
    from ikeabot.sim.skills.manipulation import carry_target

    with _world() as w:
        giver = add_robot(w, "giver", (0.0, 0.0, math.pi))
        taker = add_robot(w, "taker", (-1.0, 1.5, 0.0))
        # the giver's hand where it carries a bar upright to hand it over
        giver.command(ik_config(giver, carry_target(giver, np.array([1.0, 0.0, 0.0]))))
        w.step(240)
        spot = GiverTurn(giver, taker, []).taker_at(w, 0.0)
        broken = add_robot(w, "broken", spot)  # stopped for good where the taker stands
        w.step(30)
        assert GiverTurn(giver, taker, []).plan(w) == []  # nobody broken: nothing to do
        sk = GiverTurn(giver, taker, [broken])
        (res,) = run_skills(w, [sk], max_time=30.0)
        assert res.ok, res.message
        assert sk.turn != 0.0 and abs(sk.turn) <= math.pi / 2
        assert abs(math.remainder(giver.base_pose()[2] - (math.pi + sk.turn), 2 * math.pi)) < 0.01
        now = GiverTurn(giver, taker, [broken])
        assert clear_of(w, taker, [broken], now.taker_at(w, 0.0), 0.25)
        assert "turned" in sk.turned() and "broken" in sk.turned()


def test_a_blocked_approach_is_worked_from_further_back_the_arm_stretched_or_swung() -> None:
    # one approach only (`turns=(0,)`): the broken robot stands across the front of the usual
    # stance, so the base stands further back along the same approach, and the arm still
    # reaches both targets in turn from there (and from SLACK further back)
    from ikeabot.sim.skills.stance import SLACK, moved, reaches_in_turn

    reach = 0.46
    a0 = np.array([0.0, 1.0, 0.0])

    def base_for(a: np.ndarray) -> tuple[float, float, float]:
        return base_pose_for(WORK, a, reach)

    with _world() as w:
        spot = base_for(a0)
        r = add_robot(w, "worker", (-1.5, -1.5, 0.0))
        b = add_robot(w, "broken", (spot[0] + 0.45, spot[1] + 0.27, 0.0))  # across its front
        w.step(30)
        assert not clear_of(w, r, [b], spot)
        got = clear_stance(w, r, [b], a0, base_for, _targets_for, "x", "work", turns=(0.0,))
        assert got.turn == 0.0 and got.back > 0.0 and not got.usual
        assert clear_of(w, r, [b], got.base)
        assert reaches_in_turn(r, got.base, _targets_for(got.approach))
        assert reaches_in_turn(r, moved(got.base, got.approach, SLACK, 0.0, 0.0), _targets_for(a0))
        assert "further back" in got.describe(), got


def test_a_robot_stopped_against_a_broken_one_that_cannot_reach_is_blocked_for_good() -> None:
    # a team step's robot the navigation stopped short of its stance by a broken robot: its
    # failure to reach says so (the run's verdict comes at once, not after every re-plan)
    from ikeabot.recovery.around import for_good

    msg = "flip: worker cannot reach its grasp on top: after 3 approaches the TCP is 237 mm off"
    with _world() as w:
        r = add_robot(w, "worker", (0.0, 0.0, 0.0))
        b = add_robot(w, "broken", (0.0, 0.41, 0.0))  # side by side, 5 cm between outlines
        far = add_robot(w, "far", (2.0, 2.0, 0.0))
        w.step(30)
        got = for_good(msg, {"broken"}, w, [r])
        assert got.startswith(msg) and BLOCKED_FOR_GOOD in got and "against broken" in got
        assert for_good(msg, {"far"}, w, [r]) == msg  # a broken robot far off: not it
        assert for_good("screw: Torq ring 7.0 mm off the bar axis", {"broken"}, w, [r]) == (
            "screw: Torq ring 7.0 mm off the bar axis"
        )  # not a failure to reach
        assert for_good(msg, {"broken"}, w, [b]) == msg  # the broken robot's own step
        assert far.name == "far"
