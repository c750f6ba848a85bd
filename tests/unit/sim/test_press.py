"""Press-fit: a robot pushes a dowelled bar home into its hole, or stops at a jammed one."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import SkillFailure, run_skills
from ikeabot.sim.skills.press import DowelFit, PressFit
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import inv, trans

BAR = BarGeometry(0.30, (0.015, 0.015), 0.03)
HEIGHT = 0.18
#: The bar's seated pose on the block: standing up (bar x = world z) on a hole at (0.1, 0.1).
SEATED = np.array(
    [[0.0, 0.0, 1.0, 0.085], [0.0, 1.0, 0.0, 0.085], [-1.0, 0.0, 0.0, 0.04], [0, 0, 0, 1.0]]
)
SEATED[:3, :3] = np.column_stack([(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0)])


def _cell(w: World, short: float, aside: float = 0.0, turn: np.ndarray | None = None) -> None:
    w.add_floor()
    w.add_static_box("platform", (0.1, 0.1, HEIGHT / 2), (0.1, 0.1, HEIGHT / 2))
    w.add_part(PartSpec("block", "root", trans(0.0, 0.0, HEIGHT), (0.1, 0.1, 0.02), 0.4))
    T = w.part_pose("block") @ SEATED @ trans(short, aside, 0.0)
    if turn is not None:
        T = T @ turn
    half = (0.15, 0.015, 0.015)
    w.add_part(PartSpec("peg", "bar", T, half, 0.03))


def _error_mm(w: World) -> float:
    T = inv(w.part_pose("block")) @ w.part_pose("peg")
    return float(np.linalg.norm(T[:3, 3] - SEATED[:3, 3])) * 1000


def test_the_fit_takes_only_a_dowel_in_the_hole_mouth() -> None:
    with World() as w:
        _cell(w, 0.008, aside=0.010)
        with pytest.raises(SkillFailure, match="10.0 mm off its axis"):
            DowelFit.engage(w, "peg", "block", SEATED)
        _cell(w, 0.030)
        with pytest.raises(SkillFailure, match="30.0 mm from seated"):
            DowelFit.engage(w, "peg", "block", SEATED)


@pytest.mark.slow
def test_a_dowelled_bar_is_pushed_home_and_held() -> None:
    with World() as w:
        _cell(w, 0.008)
        fit = DowelFit.engage(w, "peg", "block", SEATED)
        w.step(60)  # the fit holds the bar up on its own (its weight is far below 15 N)
        assert fit.depth == pytest.approx(0.008, abs=3e-4)
        r = add_robot(w, "r", (0.1 + 0.48 + 0.015, 0.1, math.pi))
        sk = PressFit(r, "peg", "block", SEATED, BAR)
        (res,) = run_skills(w, [sk], 120.0)
        assert res.ok, res.message
        assert fit.seated and _error_mm(w) < 0.5
        assert {a.kind for a in w.attachments.values() if a.child == "peg"} == {"attached"}
        push = next(ph for ph in res.phases if ph.name == "push")
        assert push.duration > 0.5  # 8 mm at 10 mm/s: a push, not a jump


@pytest.mark.slow
def test_a_jammed_dowel_stops_the_press_at_its_force_limit() -> None:
    with World() as w:
        _cell(w, 0.008)
        DowelFit.engage(w, "peg", "block", SEATED, hold=400.0)  # far beyond the arm's push
        r = add_robot(w, "r", (0.1 + 0.48 + 0.015, 0.1, math.pi))
        (res,) = run_skills(w, [PressFit(r, "peg", "block", SEATED, BAR)], 120.0)
        assert not res.ok
        assert "jammed 8.0 mm short of seated" in res.message, res.message
        assert _error_mm(w) > 5.0


def test_press_fit_is_the_skill_of_the_press_fit_action_kind() -> None:
    from ikeabot.demo.capability import SKILL_KINDS
    from ikeabot.demo.executor import SKILL_BUILDERS

    assert set(SKILL_KINDS) <= set(SKILL_BUILDERS)
    assert SKILL_BUILDERS["press_fit"].__name__ == "_press_fit"


def test_a_dowel_turned_about_its_axis_is_taken_at_that_turn() -> None:
    """A quarter-turned square bar (its frame off by the turn about the axis) is in the hole's
    mouth with the axis given, and the fit holds it at that turn; without it, it is not."""
    from ikeabot.transforms import rot4

    a = np.array([0.0, *BAR.axis_offset])
    quarter = rot4((1.0, 0.0, 0.0), math.pi / 2, a)
    with World() as w:
        _cell(w, 0.008, turn=quarter)
        with pytest.raises(SkillFailure, match="off its axis"):
            DowelFit.engage(w, "peg", "block", SEATED)
        fit = DowelFit.engage(w, "peg", "block", SEATED, axis=BAR.axis_offset)
        assert fit.depth == pytest.approx(0.008, abs=1e-6)
        assert np.allclose(fit.rel(0.0), SEATED @ quarter, atol=1e-6)
        w.step(30)
        E = fit.measured(w)
        assert math.hypot(E[1, 3], E[2, 3]) < 1e-3  # held on its axis, at its turn
