"""A place next to a robot that broke down: when every approach from the usual distance is
taken, the base stands further back or swings its heading, the arm reaching over the hole and
into it from there (`PLACE_STRETCH`), as a screw does; with no such stance it is blocked."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from sim_scenes import LACK_KIT, lack_demo

from ikeabot.kinematics.ik import IkTarget
from ikeabot.recovery.around import PLACE_STRETCH
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.manipulation import PLACE_REACH, PRE_LIFT, UP, base_pose_for
from ikeabot.sim.skills.stance import (
    BLOCKED_FOR_GOOD,
    SLACK,
    Blocked,
    clear_of,
    clear_stance,
    moved,
    reaches_in_turn,
)
from ikeabot.sim.world import World

#: Where the placing hand holds a bar's grasp as its tip goes into the hole.
HAND = np.array([0.0, 0.0, 0.30])


def _base_for(a: np.ndarray) -> tuple[float, float, float]:
    return base_pose_for(HAND, a, PLACE_REACH)


def _targets_for(a: np.ndarray) -> list[IkTarget]:
    # over the hole, then into it (as `PlaceAround` checks them)
    return [IkTarget(HAND + np.array([0.0, 0.0, PRE_LIFT]), a, UP), IkTarget(HAND, a, UP)]


def _world() -> World:
    w = World()
    w.add_floor()
    return w


def test_the_stretched_place_stances_are_tried_after_the_usual_distance() -> None:
    assert PLACE_STRETCH and (0.0, 0.0) not in PLACE_STRETCH
    assert all(back >= 0.0 for back, _ in PLACE_STRETCH)
    assert PLACE_STRETCH[0][0] == 0.0  # the heading swung before the base goes back


@pytest.mark.parametrize("side", [0.47, -0.47])
def test_a_place_whose_one_approach_is_taken_works_from_a_stretched_stance(side: float) -> None:
    a0 = np.array([0.0, 1.0, 0.0])
    with _world() as w:
        spot = _base_for(a0)
        r = add_robot(w, "worker", (-1.5, -1.5, 0.0))
        # broken down beside the usual stance's rear, its outline over that side's edge
        b = add_robot(w, "broken", (spot[0] + side, spot[1] - 0.15, 0.0))
        w.step(30)
        assert not clear_of(w, r, [b], spot)
        with pytest.raises(Blocked) as err:  # the usual distance only: no spot
            clear_stance(
                w, r, [b], a0, _base_for, _targets_for, "x", "place", turns=(0.0,), stretch=()
            )
        assert BLOCKED_FOR_GOOD in str(err.value)
        got = clear_stance(
            w, r, [b], a0, _base_for, _targets_for, "x", "place", turns=(0.0,),
            stretch=PLACE_STRETCH,
        )  # fmt: skip
        assert not got.usual and got.turn == 0.0
        assert got.skew * side < 0.0  # the rear swung away from it
        assert clear_of(w, r, [b], got.base)
        assert reaches_in_turn(r, got.base, _targets_for(got.approach))
        assert reaches_in_turn(r, moved(got.base, got.approach, SLACK, 0.0, 0.0), _targets_for(a0))


@pytest.mark.slow
@pytest.mark.xfail(
    strict=False,
    reason="seeded (trial seed 87): on session 10's machine and code the faults no longer fall "
    "where the test needs them (failed in the final rehearsal); to be forced by event",
)
def test_a_shifted_leg_is_taken_again_and_its_neighbour_placed_from_a_swung_stance(
    tmp_path: Path,
) -> None:
    # seed 87, the default fault model: leg[2] falls from assembler_2 as it breaks down (130 s)
    # and lies where no side takes it; it is shifted, and where the shift puts it down a side
    # must be free (the check once passed a base standing on the bar itself: 155.8 s, "no free
    # side", a repeated re-plan). Later every approach to leg[3]'s hole at the usual distance
    # is taken by assembler_2: the place goes from a stance swung off the approach.
    from ikeabot.faults import DEFAULT_FAULTS
    from ikeabot.sim.world import DEFAULT_STEPPING

    if not LACK_KIT.is_file():
        pytest.skip("the Lack kit is not here")
    # the 240 Hz schedule this seed's breakdown was found on
    r = lack_demo(tmp_path / "out", DEFAULT_FAULTS, seed=87, stepping=DEFAULT_STEPPING)
    rec = r["faults"]["local_recoveries"]
    assert r["faults"]["broken"] == ["assembler_2"]
    assert any(x["kind"] == "shift" for x in rec)
    places = [x for x in rec if x["kind"] == "other_spot" and "place of" in x["detail"]]
    assert places and "off the approach" in places[0]["detail"], places
    assert not any(BLOCKED_FOR_GOOD in s["message"] for s in r["steps"])
    assert r["success"] and r["upright"]
