"""The floor build's fixed build frame (`ikeabot.demo.build_frame`): the bench stands on the
cell's floor, its footprint centred on the origin, every part's target a world pose, its
stretcher's jig under the stretcher's target; the cell lays out the jigs of a layout with a
build frame only (`Layout.build`; None for every kit built on its base part)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.build_frame import build_frame
from ikeabot.demo.cell import build_cell, plan_layout
from ikeabot.demo.floor_build import floor_build
from ikeabot.kit import load_kit
from ikeabot.sim.world import World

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
        import pybullet as pb

        lo, hi = (np.asarray(v) for v in pb.getAABB(body, physicsClientId=w.client))
    s_lo, s_hi = _box(bench, frame, "stretcher")
    # under the stretcher's target, from the floor to its underside, 3 mm in a side
    assert lo[2] == pytest.approx(0.0, abs=0.002) and hi[2] == pytest.approx(s_lo[2], abs=0.002)
    assert np.allclose(lo[:2], s_lo[:2] + 0.003, atol=0.002)
    assert np.allclose(hi[:2], s_hi[:2] - 0.003, atol=0.002)
