"""Each fault kind forced once (`KIND=1,max=1`, seed 0, or at an event of the run:
`drop=leg[0]@pick_up/carry+1.6`, `breakdown=assembler_2@place:leg[3]/tuck+1.1`) in a full
Lack run: the divergence is seen where it happens, the recovery path is the expected one, and
the table is assembled. Events, not times: a change of the schedule leaves them where they
were meant (session 6: a timing change moved two time-tied cases off what they tested).

Full simulations (minutes each here): marked slow."""

from __future__ import annotations

from pathlib import Path

import pytest
from sim_scenes import LACK_KIT, lack_demo

BLOCKED = "blocked for good"

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(not LACK_KIT.is_file(), reason="the Lack kit is not here"),
]


def _run(tmp_path: Path, spec: str, seed: int = 0, max_time: float = 900.0) -> dict:
    """The Lack demo under `spec`, pinned to the default stepping (seeded and fixed-time
    cases must not move with the demo's)."""
    from ikeabot.sim.world import DEFAULT_STEPPING

    return lack_demo(
        tmp_path / "out", spec, seed=seed, max_time=max_time, stepping=DEFAULT_STEPPING
    )


def _kinds(report: dict, key: str) -> list[str]:
    return [x["kind"] for x in report["faults"][key]]


def test_a_jammed_screw_is_backed_out_and_driven_again(tmp_path: Path) -> None:
    r = _run(tmp_path, "jam=1,max=1")
    assert _kinds(r, "injected") == ["jam"]
    assert _kinds(r, "divergences") == ["jam"]  # seen while it spins, not at the end
    assert _kinds(r, "local_recoveries") == ["back_out"]
    assert r["faults"]["replans"] == []
    screw = [s for s in r["steps"] if s["action"] == "screw" and s["attempt"] == 2]
    assert len(screw) == 1 and screw[0]["ok"]
    assert r["success"] and r["upright"]


def test_a_part_dropped_in_transport_is_picked_up_again(tmp_path: Path) -> None:
    r = _run(tmp_path, "drop=1,max=1")
    assert _kinds(r, "injected") == ["drop"]
    assert "regrasp" in _kinds(r, "local_recoveries")
    dropped = r["faults"]["injected"][0]["where"]
    tries = [s for s in r["steps"] if s["text"] == dropped]
    assert tries and not tries[0]["ok"] and tries[-1]["ok"]  # failed, then done
    assert r["success"] and r["upright"]


def test_a_part_placed_off_its_hole_is_seated_again(tmp_path: Path) -> None:
    r = _run(tmp_path, "offhole=1,max=1")
    assert _kinds(r, "injected") == ["offhole"]
    assert _kinds(r, "local_recoveries") == ["reseat"]
    where = r["faults"]["injected"][0]["where"]
    tries = [s for s in r["steps"] if s["text"] == where]
    assert [t["ok"] for t in tries] == [False, True]
    assert "off the hole" in tries[0]["message"]
    assert r["faults"]["replans"] == [] and r["success"]


def test_perception_noise_on_every_placement_is_absorbed(tmp_path: Path) -> None:
    r = _run(tmp_path, "noise=1")
    assert _kinds(r, "injected").count("noise") >= 4  # every place attempt
    assert r["success"] and r["upright"]
    assert all(e["position_m"] <= 0.005 for e in r["final_pose_error"].values())


def test_a_breakdown_re_plans_for_the_robots_still_working(tmp_path: Path) -> None:
    # assembler_2 stops while the assembler drives the last leg's screw (its own work done:
    # the crew can do without it)
    r = _run(tmp_path, "breakdown=assembler_2@screw:leg[3]/spin")
    f = r["faults"]
    assert _kinds(r, "injected") == ["breakdown"] and f["broken"] == ["assembler_2"]
    assert _kinds(r, "divergences") == ["breakdown"]
    assert len(f["replans"]) >= 1
    first = f["replans"][0]
    assert first["reason"] == "assembler_2 broke down"
    assert first["robots"] == ["deliverer", "assembler"]
    assert not any("assembler_2" in s for rp in f["replans"] for s in rp["recipe"])
    late = [s for s in r["steps"] if s["plan"] > 0]
    assert late and all("assembler_2" not in s["robots"] for s in late)
    assert r["success"] and r["upright"]


def test_a_flip_whose_grip_slips_lets_go_backs_off_and_flips(tmp_path: Path) -> None:
    r = _run(tmp_path, "slip=1,max=1")
    assert _kinds(r, "injected") == ["slip"]
    assert _kinds(r, "divergences") == ["grip"]  # seen 0.5 s after it happened
    assert _kinds(r, "local_recoveries") == ["let_go"]
    flips = [s for s in r["steps"] if s["action"] == r["team_action"]]
    assert [s["ok"] for s in flips] == [False, True]
    assert r["faults"]["replans"] == [] and r["success"] and r["upright"]


def test_a_bar_dropped_upright_is_picked_up_standing_from_the_side(tmp_path: Path) -> None:
    # the deliverer's grasp slips 1.6 s into the carry of the first leg, as it stands it
    # upright: the leg lands standing on its hole end (before: seed 12, `drop=1,max=1`, whose
    # drawn delay put the slip there until a timing change moved it)
    r = _run(tmp_path, "drop=leg[0]@pick_up/carry+1.6")
    assert _kinds(r, "injected") == ["drop"]
    kinds = _kinds(r, "local_recoveries")
    assert kinds[0] == "regrasp" and "side_grasp" in kinds
    took = next(x for x in r["faults"]["local_recoveries"] if x["kind"] == "side_grasp")
    assert "standing" in took["detail"]
    dropped = r["faults"]["injected"][0]["where"]
    tries = [s for s in r["steps"] if s["text"] == dropped]
    assert [t["ok"] for t in tries] == [False, True]  # dropped, then taken standing
    assert r["faults"]["replans"] == []
    assert r["success"] and r["upright"]
    assert all(e["position_m"] <= 0.005 for e in r["final_pose_error"].values())


def test_a_robot_broken_down_in_the_way_is_worked_around(tmp_path: Path) -> None:
    # assembler_2 stops for good as it tucks its arm after placing the last leg: it stands
    # where the screw of that leg is driven from (before, every attempt and re-plan waited
    # for it, "in the way of the final approach", until the verdict); was `@124`, then
    # `@120.9` after session 6's TcpMove change moved the schedule (at its back-off, 2 s
    # earlier, it stands where the flip then fails: the flip's stance round a broken robot)
    r = _run(tmp_path, "breakdown=assembler_2@place:leg[3]/tuck+1.1")
    f = r["faults"]
    assert f["broken"] == ["assembler_2"] and len(f["replans"]) == 1
    around = [x for x in f["local_recoveries"] if x["kind"] == "other_spot"]
    assert around and "clear of assembler_2 (broken down)" in around[0]["detail"]
    screw = [s for s in r["steps"] if s["text"] == around[0]["step"]]
    assert [s["ok"] for s in screw] == [True]  # at the first attempt, from the other spot
    assert not any("in the way" in s["message"] for s in r["steps"])
    assert r["success"] and r["upright"]
    assert all(e["position_m"] <= 0.005 for e in r["final_pose_error"].values())


def test_a_robot_broken_down_on_the_hand_off_spot_is_handed_round(tmp_path: Path) -> None:
    # assembler_2 stops for good on the taker spot for the last leg, opening its hand: the
    # re-plan hands it to the assembler, the deliverer turning first so that the taker spot
    # moves clear of the broken robot (was `@104`)
    r = _run(tmp_path, "breakdown=assembler_2@hand_off:leg[3]/open")
    f = r["faults"]
    assert f["broken"] == ["assembler_2"] and len(f["replans"]) == 1
    turned = [x for x in f["local_recoveries"] if x["kind"] == "other_spot"]
    assert turned and turned[0]["detail"].startswith("hand-off with deliverer turned")
    hand = [s for s in r["steps"] if s["text"] == turned[0]["step"]]
    assert [s["ok"] for s in hand] == [True] and "assembler" in hand[0]["robots"]
    assert not any("in the way" in s["message"] for s in r["steps"])
    assert r["success"] and r["upright"]


def test_a_screw_whose_every_turned_approach_is_taken_works_from_further_back(
    tmp_path: Path,
) -> None:
    # assembler_2 breaks down as it starts to back off from leg[2], beside the spot leg[2] is
    # screwed from; every turned approach at the usual distance is taken by it,
    # the platform or the top, so the assembler stands further back, its heading off the
    # approach, the arm stretched over the corner (before: "blocked for good", exit 4). Forced
    # by event (it was seed 20 of the default model, whose timing the aside rule moved). The
    # run is cut at 200 s: what follows (the flip next to the broken robot) is not this test's.
    r = _run(tmp_path, "breakdown=assembler_2@place:leg[2]/back_off", max_time=200.0)
    f = r["faults"]
    assert f["broken"] == ["assembler_2"]
    around = [x for x in f["local_recoveries"] if x["kind"] == "other_spot"]
    assert around and "further back" in around[0]["detail"]
    assert around[0]["step"] == "step screw(assembler, leg[2]);"
    screw = [s for s in r["steps"] if s["text"] == around[0]["step"] and s["plan"] > 0]
    assert screw and screw[0]["ok"]  # at its first attempt after the re-plan
    assert not any(BLOCKED in s["message"] for s in r["steps"])
