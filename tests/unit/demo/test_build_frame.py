"""The floor build's fixed build frame (`ikeabot.demo.build_frame`): the bench stands on the
cell's floor, its footprint centred on the origin, every part's target a world pose, its
stretcher's jig under the stretcher's target; the cell lays out the jigs of a layout with a
build frame only (`Layout.build`; None for every kit built on its base part)."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pybullet as pb
import pytest

from ikeabot.blueprint.lift import load_of
from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.build_frame import build_frame
from ikeabot.demo.cell import build_cell, plan_layout
from ikeabot.demo.floor_build import floor_build
from ikeabot.kit import load_kit
from ikeabot.sim.jigs import add_jigs
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import run_skills
from ikeabot.sim.skills.stand import StandPlace
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, trans

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
CREW = ("deliverer", "assembler", "assembler_2")


def _bench():
    bp = make_blueprint(load_kit(KITS / "bench" / "bench.yaml"), CREW)
    return bp, build_frame(bp, floor_build(bp))


def _box(bp, frame, part: str) -> tuple[np.ndarray, np.ndarray]:
    T = frame.target(part)
    c = bp.part_type(part).corners() @ T[:3, :3].T + T[:3, 3]
    return c.min(axis=0), c.max(axis=0)


def test_the_bench_stands_on_the_floor_about_the_origin_in_its_build_frame() -> None:
    bp, frame = _bench()
    fb = floor_build(bp)
    assert np.allclose(frame.target(bp.root), frame.place @ fb.root_pose)
    boxes = {p: _box(bp, frame, p) for p in bp.parts}
    lo = np.min([b[0] for b in boxes.values()], axis=0)
    hi = np.max([b[1] for b in boxes.values()], axis=0)
    assert np.allclose((lo[:2] + hi[:2]) / 2, 0.0, atol=1e-9) and lo[2] == pytest.approx(0.0)
    for leg in ("leg_panel[0]", "leg_panel[1]"):  # stood on their lower edges
        assert boxes[leg][0][2] == pytest.approx(0.0, abs=1e-9)
        assert frame.lowest(leg, bp.part_type(leg).corners()) == pytest.approx(0.0, abs=1e-9)
    # the seat on the leg panels' top edges, the stretcher between them 0.120 m up
    assert boxes["seat"][0][2] == pytest.approx(boxes["leg_panel[0]"][1][2])
    assert boxes["stretcher"][0][2] == pytest.approx(0.120)
    with pytest.raises(KeyError, match="`shelf` is not a part of the floor build"):
        frame.target("shelf")


def test_the_cell_lays_out_a_build_frames_jigs_and_only_then() -> None:
    bench, frame = _bench()
    (jig,) = frame.jigs
    lack = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW[:2])
    crew = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}
    layout = plan_layout(lack, crew)
    assert layout.build is None  # a kit built on its base part has no build frame
    with World() as w:
        cell = build_cell(w, lack, layout)
        assert not [s for s in w.statics if s.startswith("jig:")]
        with pytest.raises(ValueError, match="builds on the base part"):
            cell.target_in_world("leg[0]")
    with World() as w:
        build_cell(w, lack, replace(layout, build=frame))
        assert "jig:stretcher" in w.statics
        body = w.statics["jig:stretcher"]
        lo, hi = (np.asarray(v) for v in pb.getAABB(body, physicsClientId=w.client))
    s_lo, s_hi = _box(bench, frame, "stretcher")
    # under the stretcher's target, from the floor to its underside, 3 mm in a side
    assert lo[2] == pytest.approx(0.0, abs=0.002) and hi[2] == pytest.approx(s_lo[2], abs=0.002)
    assert np.allclose(lo[:2], s_lo[:2] + 0.003, atol=0.002)
    assert np.allclose(hi[:2], s_hi[:2] - 0.003, atol=0.002)


@pytest.mark.slow
def test_a_leg_panel_is_stood_at_its_build_frame_target() -> None:
    """`StandPlace` aimed at `leg_panel[0]`'s target in the bench's build frame: from a low
    rack 0.4 m out across its face (standing 10 mm up between 60 mm walls) it ends standing on
    the floor within 5 mm / 3 deg of that target, and stays there with the jig beside it."""
    bp, frame = _bench()
    leg = "leg_panel[0]"
    goal = frame.target(leg)
    lo, hi = _box(bp, frame, leg)
    start = trans(-0.4, 0.0, 0.01) @ goal  # out across its face, away from the bench's centre
    half = tuple(float(v) for v in (hi - lo) / 2)
    c = (lo + hi) / 2 + np.array([-0.4, 0.0, 0.01])
    with World() as w:
        w.add_floor()
        add_jigs(w, frame.jigs, frame.place)
        w.add_static_box("rack", (c[0], c[1], 0.005), (0.015, 0.1, 0.005))
        for k, side in enumerate((-1.0, 1.0)):
            x = c[0] + side * (half[0] + 0.011)
            w.add_static_box(f"wall_{k}", (x, c[1], 0.04), (0.01, 0.1, 0.03))
        mass = load_of(bp.part_type(leg)).mass
        p_lo, p_hi = (np.asarray(v, float) for v in bp.part_type(leg).bounds())
        p_half = tuple(float(v) for v in (p_hi - p_lo) / 2)
        centre = tuple(float(v) for v in (p_hi + p_lo) / 2)
        w.add_part(PartSpec(leg, "panel", start, p_half, mass, centre))
        r0 = add_robot(w, "r0", (c[0] - 0.6, -0.9, 0.0))
        r1 = add_robot(w, "r1", (c[0] - 0.6, 0.9, 0.0))
        w.step(20)
        stand = StandPlace((r0, r1), leg, goal, lift=0.08)
        (res,) = run_skills(w, [stand], max_time=150.0)
        assert res.ok, res.message
        w.step(round(1.0 / w.dt))
        T = w.part_pose(leg)
        mm = float(np.linalg.norm(T[:3, 3] - goal[:3, 3])) * 1000
        deg = math.degrees(angle_between(T[:3, :3], goal[:3, :3]))
        assert mm <= 5.0 and deg <= 3.0, (mm, deg)
        print(f"stood at its build-frame target: {res.duration:.1f} s, {mm:.2f} mm, {deg:.2f} deg")
