"""A threaded bar placed from an approach off its grasp's quarters: the bar is turned about
its own axis to suit (the thread takes it at any turn and seats it at its blueprint pose),
its axis and its screw end where they were."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from sim_scenes import LACK_KIT, lack_demo

from ikeabot.recovery.around import OFF_QUARTERS, spun_to
from ikeabot.sim.skills.stance import BLOCKED_FOR_GOOD
from ikeabot.transforms import inv, rot4, trans

#: A vertical bar (its axis the part's x) with its screw end at the origin.
BAR = rot4((0.0, 1.0, 0.0), -math.pi / 2) @ np.eye(4)


def _grasp(tilt: float = 0.0) -> np.ndarray:
    """The bar in the hand: across the tool's approach (z), 0.1 m up the bar; `tilt` (rad)
    leans the tool's approach off the level in the hand."""
    T_tcp = trans(0.1, 0.0, 0.0) @ rot4((1.0, 0.0, 0.0), -math.pi / 2)  # approach: the bar's y
    T_tcp = T_tcp @ rot4((1.0, 0.0, 0.0), tilt)
    return inv(T_tcp)  # T_tcp_part, the bar frame seen from the tool


def test_the_off_quarter_turns_leave_the_quarters_out() -> None:
    assert OFF_QUARTERS and all(abs(math.remainder(t, math.pi / 2)) > 1e-6 for t in OFF_QUARTERS)


@pytest.mark.parametrize("deg", [15.0, 45.0, -60.0, 150.0])
@pytest.mark.parametrize("tilt", [0.0, 0.2])
def test_the_bar_is_turned_about_its_axis_to_the_approach(deg: float, tilt: float) -> None:
    T_leg = trans(0.3, -0.2, 0.23) @ BAR
    T_tp = _grasp(tilt)
    a = np.array([math.cos(math.radians(deg)), math.sin(math.radians(deg)), 0.0])
    centre = T_leg[:3, 3]
    T, th = spun_to(T_leg, T_tp, a, centre)
    ak = (T @ inv(T_tp))[:3, 2]
    ak_h = ak[:2] / np.linalg.norm(ak[:2])
    assert np.allclose(ak_h, a[:2], atol=1e-9)  # the tool comes in along `a`
    assert np.allclose(T[:3, 0], T_leg[:3, 0])  # the bar's axis is unchanged
    assert np.allclose(T[:3, 3], centre)  # and its screw end
    assert abs(th) <= math.pi
    # turning it to the approach it already has is no turn
    assert abs(spun_to(T, T_tp, a, centre)[1]) < 1e-9


def _lack(tmp_path: Path, seed: int) -> dict:
    """Lack under the default fault model with `seed`, at the 240 Hz stepping these seeds'
    situations were found on (the schedule, and so where a breakdown finds the arm, depends on
    the stepping)."""
    from ikeabot.faults import DEFAULT_FAULTS
    from ikeabot.sim.world import DEFAULT_STEPPING

    if not LACK_KIT.is_file():
        pytest.skip("the Lack kit is not here")
    return lack_demo(tmp_path / "out", DEFAULT_FAULTS, seed=seed, stepping=DEFAULT_STEPPING)


def _assembled(r: dict) -> None:
    assert r["success"] and r["upright"]
    assert all(e["position_m"] <= 0.005 for e in r["final_pose_error"].values())
    assert all(e["rotation_deg"] <= 3.0 for e in r["final_pose_error"].values())


@pytest.mark.slow
def test_a_place_whose_every_quarter_is_taken_turns_the_bar_about_its_axis(
    tmp_path: Path,
) -> None:
    # seed 49, the default fault model: assembler_2 breaks down (130 s) on its way to place
    # leg[2], its arm out over leg[3]'s corner: both outside quarters are taken at every
    # distance and swing, the other two stand on the platform (before: "blocked for good",
    # exit 4, 223.6 s). The place goes from an approach off the quarters, the bar turned
    # about its axis in the hand's stead; the thread seats it at its blueprint pose.
    r = _lack(tmp_path, 49)
    assert r["faults"]["broken"] == ["assembler_2"]
    rec = r["faults"]["local_recoveries"]
    spun = [x for x in rec if x["kind"] == "other_spot" and "turned about its axis" in x["detail"]]
    assert spun and spun[0]["step"].startswith("step place(assembler, leg[3]"), rec
    tries = [s for s in r["steps"] if s["text"] == spun[0]["step"]]
    assert [s["ok"] for s in tries] == [True]  # at its first attempt
    assert not any(BLOCKED_FOR_GOOD in s["message"] for s in r["steps"])
    _assembled(r)


@pytest.mark.slow
def test_a_bar_hanging_below_the_top_is_raised_before_the_drive(tmp_path: Path) -> None:
    # seed 68, the default fault model: leg[2] falls as assembler_2 breaks down, is taken up
    # lying and handed over hanging 0.12 m above the floor, below the navigation's LOW (the
    # top passes under a load): the drive to the place's swung stance pushed the top 29 deg
    # round (before: "blocked for good", exit 4, 231.3 s). The bar is raised over the hole
    # first; the top stays where it was.
    r = _lack(tmp_path, 68)
    assert r["faults"]["broken"] == ["assembler_2"]
    raised = [s for s in r["steps"] if s["action"] == "place" and "raise_load" in s["phases"]]
    assert raised and raised[0]["ok"], raised  # at its first attempt, from the swung stance
    rec = r["faults"]["local_recoveries"]
    assert any(x["kind"] == "other_spot" and x["step"] == raised[0]["text"] for x in rec)
    assert not any(BLOCKED_FOR_GOOD in s["message"] for s in r["steps"] if s["action"] == "place")
    _assembled(r)
