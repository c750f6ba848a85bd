"""Whether each part has something to rest on when it is placed (`ikeabot.blueprint.support`):
the bench stood on the floor, its seat on last, has its leg panels standing on the floor and
its seat resting on their top edges, but its stretcher, joined to the leg panels' sides, hangs
0.12 m up; a part set down on an edge line does not stand."""

from __future__ import annotations

import math

from assemblies import assembly, on_the_floor

from ikeabot.blueprint.support import first_unsupported
from ikeabot.transforms import rot4


def test_the_bench_on_its_legs_hangs_its_stretcher_between_them() -> None:
    bench = assembly("bench")
    pose = on_the_floor(bench)  # the seat's kit frame: the bench as it stands
    legs = ["leg_panel[0]", "leg_panel[1]"]
    assert first_unsupported(bench, legs, pose) is None  # each stands on its edge
    assert first_unsupported(bench, [*legs, "seat"], pose) is None  # on their top edges
    hangs = first_unsupported(bench, [*legs, "stretcher", "seat"], pose)
    assert hangs is not None and hangs.part == "stretcher" and not hangs.topples
    assert math.isclose(hangs.height, 0.12, abs_tol=1e-9)  # its holes 0.135/0.165 m up
    assert "0.120 m above the floor with nothing under it" in hangs.describe()
    # the seat first, nothing under it but the floor: it rests on the floor only if it is low
    assert first_unsupported(bench, ["seat"], pose).part == "seat"


def test_built_upside_down_every_bench_part_rests_on_the_one_before() -> None:
    bench = assembly("bench")
    upside_down = on_the_floor(bench, rot4((1, 0, 0), math.pi))
    order = ["seat", "leg_panel[0]", "leg_panel[1]", "stretcher"]
    hangs = first_unsupported(bench, order, upside_down)
    # the seat on the floor, the legs standing on it; the stretcher between them at its holes
    assert hangs is not None and hangs.part == "stretcher"
    assert math.isclose(hangs.height, 0.42 + 0.03 - 0.18, abs_tol=1e-9)


def test_a_part_set_down_on_an_edge_line_topples() -> None:
    lack = assembly("lack")
    tilted = on_the_floor(lack, rot4((1, 0, 0), math.pi / 4))  # the top on a long edge
    hangs = first_unsupported(lack, ["table_top"], tilted)
    assert hangs is not None and hangs.topples and hangs.height <= 1e-9
    assert "an edge it does not stay up on" in hangs.describe()
    assert first_unsupported(lack, ["table_top"], on_the_floor(lack)) is None
