"""The team flip round a robot that broke down: where its outline blocks a flipping robot's
stance (at a grasp, or as the base follows the grasp round the hinge), the flip turns the
assembly the other way (about the base part's opposite bottom edge) or grasps the rims
elsewhere along the edge, the stances and the reach checked before it starts; with no way
left it is blocked for good. The wreck stands where seeds 8, 20, 51 and 95 of the default
fault model left assembler_2 (`ikeabot trials lack --runs 100 --seed 0`): 10 cm off the
Lack top's side, by its hinge end."""

from __future__ import annotations

import math
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import numpy as np
import pytest
from sim_scenes import LACK_KIT, every_bar_screwed, lack_demo

KIT = LACK_KIT
#: Where assembler_2 stopped for good in those seeds (x, y, yaw; the Lack cell's frame).
WRECK = (0.03, 0.67, -1.575)
CREW = ("assembler", "deliverer")

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the Lack kit is not here")


@contextmanager
def _assembled(wrecks: list[tuple[float, float, float]]) -> Iterator[tuple]:
    """The Lack cell with its legs screwed home (upside down, as the flip finds it) and
    broken robots standing at `wrecks`; yields (world, cell, executor, wreck robots)."""

    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.sim.robot import add_robot
    from ikeabot.sim.world import World

    bp = make_blueprint(load_kit(KIT), DEFAULT_ROBOTS)
    with World() as w:
        cell = build_cell(w, bp, plan_layout(bp, {r.name: r.type for r in bp.robots}))
        every_bar_screwed(w, cell, bp)
        down = [add_robot(w, f"wreck{k}", at) for k, at in enumerate(wrecks)]
        w.step(10)
        ex = SimExecutor(cell)
        for r in down:
            cell.robots[r.name] = r
            ex.broken.add(r.name)
        yield w, cell, ex, down


def test_the_usual_flip_is_kept_when_the_broken_robot_is_out_of_its_way() -> None:
    from ikeabot.recovery.around import FlipAround

    with _assembled([(-1.5, 1.6, 0.0)]) as (w, cell, ex, down):
        flip = ex.flip(CREW)
        assert isinstance(flip, FlipAround)
        way = flip.choose(w)
        assert way.usual and way.turns is flip.turns and flip.turned() == ""


def test_a_robot_broken_beside_the_flip_stance_is_flipped_round_from_the_other_side() -> None:
    from ikeabot.recovery.around import RIM_AT, flip_blocked, flip_turns_about

    with _assembled([WRECK]) as (w, cell, ex, down):
        flip = ex.flip(CREW)
        usual = flip.turns
        # the usual flip's stance (and every rim grasp along the usual edge) is taken
        assert "is taken" in flip_blocked(w, flip.robots, cell.root, usual, down)
        for rim in RIM_AT:
            assert flip_blocked(w, flip.robots, cell.root, flip_turns_about(cell, False, rim), down)
        # the usual layout again, built the way the alternatives are (the same turns)
        again = flip_turns_about(cell, False, RIM_AT[0])
        for a, b in zip(usual, again, strict=True):
            assert np.allclose(a.p0, b.p0) and np.allclose(a.p1, b.p1)
            for ga, gb in zip(a.grasps, b.grasps, strict=True):
                assert ga.part == gb.part and np.allclose(ga.T_part_tcp, gb.T_part_tcp)
        way = flip.choose(w)
        assert way.half and not way.usual
        assert flip_blocked(w, flip.robots, cell.root, way.turns, down) == ""
        assert "turned the other way" in flip.turned() and "wreck0 (broken down)" in flip.turned()
        # the other way's first hinge is the opposite bottom edge of the top (in the world)
        T = w.part_pose(cell.root)
        x_usual = float((T @ np.append(usual[0].p0, 1.0))[0])
        x_other = float((T @ np.append(way.turns[0].p0, 1.0))[0])
        assert x_other - x_usual == pytest.approx(cell.top_size[0], abs=0.002)


def test_with_no_way_left_the_flip_is_blocked_for_good() -> None:
    from ikeabot.recovery.around import BLOCKED_FOR_GOOD, Blocked

    # broken robots beside both ends of the top's side: neither edge's stance is free
    with _assembled([WRECK, (0.55, 0.67, -1.575)]) as (w, cell, ex, down):
        flip = ex.flip(CREW)
        with pytest.raises(Blocked, match=BLOCKED_FOR_GOOD) as err:
            flip.choose(w)
        assert "no way to flip table_top clear of wreck0, wreck1" in str(err.value)


@pytest.mark.slow
def test_the_flip_turned_the_other_way_rights_the_table_clear_of_the_wreck() -> None:
    from ikeabot.demo.run import pose_errors
    from ikeabot.sim.skills import run_skills

    with _assembled([WRECK]) as (w, cell, ex, down):
        flip = ex.flip(CREW)
        (result,) = run_skills(w, [flip], 300.0)
        w.step(int(round(1.0 / w.dt)))
        assert result.ok, result.message
        assert flip.way is not None and flip.way.half
        assert cell.work_pose()[2, 2] < -0.99  # upright
        x, y, yaw = down[0].base_pose()  # never touched
        assert math.hypot(x - WRECK[0], y - WRECK[1]) < 0.005 and abs(yaw - WRECK[2]) < 0.01
        for part, err in pose_errors(cell).items():
            assert err["position_m"] < 0.001 and err["rotation_deg"] < 1.0, (part, err)


@pytest.mark.slow
def test_a_breakdown_beside_the_flip_stance_is_flipped_round_end_to_end(tmp_path: Path) -> None:
    # assembler_2 breaks down as it starts to back off from leg[2] (forced by event; it was
    # seed 20 of the default fault model, whose timing the aside rule moved), 10 cm off the
    # top's side by the hinge end, where the flip's stance is. Before, the assembler drove into
    # it, pushed it about and ended 200-270 mm short of its grasp three times: "blocked for
    # good", exit 4. The re-plan gives the team step to the two robots still working; the flip
    # turns the table the other way, about the top's opposite edge, at its first attempt.
    from ikeabot.sim.world import DEFAULT_STEPPING

    r = lack_demo(
        tmp_path / "out",
        "breakdown=assembler_2@place:leg[2]/back_off",
        stepping=DEFAULT_STEPPING,
    )
    f = r["faults"]
    assert f["broken"] == ["assembler_2"]
    flips = [s for s in r["steps"] if s["text"].startswith("step flip_table") and s["plan"] > 0]
    assert [s["ok"] for s in flips] == [True]
    assert "assembler_2" not in flips[0]["robots"]
    around = [x for x in f["local_recoveries"] if x["step"] == flips[0]["text"]]
    assert [x["kind"] for x in around] == ["other_spot"]
    assert "turned the other way" in around[0]["detail"]
    assert "clear of assembler_2 (broken down)" in around[0]["detail"]
    assert not any("blocked for good" in s["message"] for s in r["steps"])
    assert r["success"] and r["upright"]
    assert all(e["position_m"] <= 0.005 for e in r["final_pose_error"].values())
