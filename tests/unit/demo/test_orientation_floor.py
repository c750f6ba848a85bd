"""The floor build (`ikeabot.demo.floor_build`): the bench on its leg panels, its seat carried
on last, has every ring held and every part resting once a jig holds its stretcher; the Lack
on its legs has its top on the legs' ends and needs no jig."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.floor_build import floor_build
from ikeabot.demo.orientation import on_the_floor
from ikeabot.kit import load_kit

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
CREW = ("deliverer", "assembler", "assembler_2")


def _bp(kit: str):
    return make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), CREW)


def test_the_bench_floor_build_needs_one_jig_and_holds_every_ring() -> None:
    bp = _bp("bench")
    build = floor_build(bp)
    # the second leg panel after the stretcher, which could not go down between the two
    assert build.order == ("leg_panel[0]", "stretcher", "leg_panel[1]", "seat")
    assert build.order[-1] == bp.root and build.stuck is None and build.buildable
    # the seat's kit frame, raised onto the 0.42 m leg panels
    assert np.allclose(build.root_pose[:3, :3], np.eye(3))
    assert build.root_pose[2, 3] == pytest.approx(0.42)
    assert build.hangs is not None and build.hangs.startswith("`stretcher` would be 0.120 m")
    (jig,) = build.jigs.jigs
    assert jig.part == "stretcher" and jig.top == pytest.approx(0.12)
    assert build.jigs.left is None
    assert on_the_floor(bp) == build.describe()
    assert "would hold it; its base-last recipe has 13 steps" in build.describe()


def test_the_bench_floor_build_names_what_its_recipe_lacks() -> None:
    """The base-last recipe (`generate(..., base_last=True)`): a leg panel stood (no skill
    yet), the stretcher placed onto it (refused: a bar through several holes), the other leg
    panel carried onto the stretcher's end, the seat carried on, every screw driven."""
    build = floor_build(_bp("bench"))
    assert not isinstance(build.recipe, str)
    actions = [step.action for step in build.recipe]
    assert actions[0] == "stand_leg_panel" and actions.count("stand_leg_panel") == 1
    assert "carry_leg_panel_on_stretcher" in actions
    assert "carry_seat_on_leg_panel" in actions and actions[-1] == "dock_tool"
    assert build.unskilled == (("stand_leg_panel", "stand"),)
    ((part, why),) = build.refused
    assert part == "stretcher" and why.startswith("it is a bar placed through several holes")
    assert "`stretcher` is refused: it is a bar placed through several holes" in build.describe()


def test_the_lack_on_its_legs_needs_no_jig() -> None:
    build = floor_build(_bp("lack"))
    assert build.order[-1] == "table_top" and len(build.order) == 5
    assert build.hangs is None and build.jigs.jigs == () and build.jigs.left is None
    assert "nothing under it" not in build.describe()
    # its legs are inserts, joined by their ends: no base-last blueprint (yet)
    assert isinstance(build.recipe, str) and "`leg[0]` is joined by its end" in build.recipe
    assert "no base-last recipe" in build.describe()
