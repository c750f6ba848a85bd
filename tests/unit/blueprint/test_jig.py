"""Jigs under parts that would hang (`ikeabot.blueprint.jig`): the bench stood on the floor,
its seat on last, needs one under its stretcher (0.12 m tall, the stretcher's footprint drawn
in by the clearance) and then every part rests; built upside down a jig from the floor would
cut into the seat; a part on an edge line or with a tilted underside gets none."""

from __future__ import annotations

import math

import numpy as np
import pytest
from assemblies import assembly, on_the_floor

from ikeabot.blueprint.jig import CLEARANCE, Jig, jig_under, layout_jigs
from ikeabot.blueprint.support import first_unsupported, part_boxes
from ikeabot.transforms import rot4, trans

BENCH_ORDER = ["leg_panel[0]", "leg_panel[1]", "stretcher", "seat"]


def test_the_bench_on_its_legs_gets_one_jig_under_its_stretcher() -> None:
    bench = assembly("bench")
    pose = on_the_floor(bench)
    layout = layout_jigs(bench, BENCH_ORDER, pose)
    assert layout.left is None and layout.why == ""
    (jig,) = layout.jigs
    stretcher = part_boxes(bench, pose)["stretcher"]
    lo, hi = stretcher.min(axis=0), stretcher.max(axis=0)
    assert jig.part == "stretcher"
    assert jig.top == pytest.approx(0.12) and jig.centre[2] - jig.half[2] == pytest.approx(0.0)
    assert np.allclose(2 * np.array(jig.half[:2]), hi[:2] - lo[:2] - 2 * CLEARANCE)
    assert np.allclose(jig.centre[:2], (lo[:2] + hi[:2]) / 2)
    assert "0.764 x 0.034 m, 0.120 m tall, under `stretcher`" in jig.describe()
    # with it every part rests; without it the stretcher hangs
    assert first_unsupported(bench, BENCH_ORDER, pose, supports=[jig.corners()]) is None
    assert first_unsupported(bench, BENCH_ORDER, pose).part == "stretcher"


def test_a_jig_that_would_cut_into_a_part_is_refused() -> None:
    bench = assembly("bench")
    upside_down = on_the_floor(bench, rot4((1, 0, 0), math.pi))
    order = ["seat", "leg_panel[0]", "leg_panel[1]", "stretcher"]
    layout = layout_jigs(bench, order, upside_down)
    assert layout.jigs == () and layout.left.part == "stretcher"
    assert layout.why == "a jig under `stretcher` would cut into another part"  # the seat


def test_a_part_that_topples_or_lies_tilted_gets_no_jig() -> None:
    lack = assembly("lack")
    tilted = on_the_floor(lack, rot4((1, 0, 0), math.pi / 4))
    layout = layout_jigs(lack, ["table_top"], tilted)
    assert layout.jigs == () and layout.left.topples
    assert "an edge it does not stay up on" in layout.why
    box = np.array([[x, y, z] for x in (0, 1) for y in (0, 0.1) for z in (0, 0.1)], float)
    raised = trans(0.0, 0.0, 0.3) @ rot4((0, 1, 0), 0.2)
    corners = box @ raised[:3, :3].T + raised[:3, 3]
    assert "not a level face" in jig_under("board", corners, [])
    low = box + (0.0, 0.0, 0.004)
    assert "too low for a jig" in jig_under("board", low, [])
    level = jig_under("board", box + (0.0, 0.0, 0.2), [])
    assert isinstance(level, Jig) and level.top == pytest.approx(0.2)


def test_a_kit_built_on_its_base_part_needs_no_jig() -> None:
    lack = assembly("lack")
    upside_down = on_the_floor(lack, rot4((1, 0, 0), math.pi))
    order = [m.part for m in lack.matings]
    assert layout_jigs(lack, order, upside_down).jigs == ()
