"""Lack runs in which assembler_2 breaks down at an event where the crew used not to recover
(session 9's forced scenarios): each ends assembled, along the recovery path named.

Full simulations (minutes each here): marked slow."""

from __future__ import annotations

from pathlib import Path

import pytest
from sim_scenes import LACK_KIT, lack_demo

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not LACK_KIT.is_file(), reason="the Lack kit is not here"),
]

HAND_OFF = "step hand_off(deliverer, assembler, leg[3]);"


def _assembled(r: dict) -> None:
    assert r["success"] and r["upright"] and r["verdict"] is None, r["verdict"]
    assert r["faults"]["broken"] == ["assembler_2"]
    for part, err in r["final_pose_error"].items():
        assert err["position_m"] <= 0.005, (part, err)


@pytest.mark.parametrize(
    "event", ["place:leg[2]/tuck", "place:leg[2]/back_off+1.0"], ids=["tuck", "back_off+1"]
)
def test_a_leg_held_on_the_floor_by_a_cut_short_pick_up_is_carried_up_before_its_hand_off(
    tmp_path: Path, event: str
) -> None:
    # assembler_2 breaks down after placing leg[2]; the re-plan aborts the deliverer's pick-up
    # of leg[3] just after its grasp, the leg still on the floor. Before: the new recipe's
    # hand-off planned the taker's grasp from there ("no IK solution" 18 times, exit 4).
    r = lack_demo(tmp_path / "out", f"breakdown=assembler_2@{event}")
    assert len(r["faults"]["replans"]) == 1
    hand = [s for s in r["steps"] if s["text"] == HAND_OFF and s["plan"] == 1]
    assert hand and hand[0]["ok"], hand
    assert list(hand[0]["phases"])[:2] == ["hand_off.giver_raise", "hand_off.giver_carry"]
    _assembled(r)


def test_a_breakdown_backing_off_from_the_last_leg_is_screwed_round(tmp_path: Path) -> None:
    # assembler_2 breaks down drawing back from placing leg[3]: the assembler screws leg[3]
    # from another spot, the flip follows (lead, session 9: on the merged code of then the
    # flip failed 15 times and the run ran into the 900 s limit without a verdict)
    r = lack_demo(tmp_path / "out", "breakdown=assembler_2@place:leg[3]/back_off")
    around = [x for x in r["faults"]["local_recoveries"] if x["kind"] == "other_spot"]
    assert around and around[0]["step"] == "step screw(assembler, leg[3]);"
    flips = [s for s in r["steps"] if s["action"].startswith("flip")]
    assert flips and flips[-1]["ok"]
    _assembled(r)
