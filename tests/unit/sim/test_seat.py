"""The seat model's two variants (a screw's thread, a press-fit) hold a part in its hole by one
fixed constraint and seat it by the same final joint at the blueprint pose."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb
import pytest
from sim_scenes import root_on_platform

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.joins import HolePair, JoinState
from ikeabot.sim.seat import DEFAULT_HOLD, RESTING_FORCE, SEATED_FORCE, PressSeat
from ikeabot.sim.skills.press import DowelFit
from ikeabot.sim.thread import ThreadState
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import inv, trans

BAR = BarGeometry(0.30, (0.015, 0.015), 0.03)
HALF = (0.15, 0.015, 0.015)
#: Standing up (bar x = world z) on the block's upper face at (0.085, 0.085).
SEATED = np.eye(4)
SEATED[:3, :3] = np.column_stack([(0.0, 0.0, 1.0), (0.0, 1.0, 0.0), (-1.0, 0.0, 0.0)])
SEATED[:3, 3] = (0.085, 0.085, 0.04)


def _cell(w: World, short: float) -> None:
    root_on_platform(w, "block", (0.1, 0.1, 0.02), 0.4, 0.18)
    T = w.part_pose("block") @ SEATED @ trans(short, 0.0, 0.0)
    w.add_part(PartSpec("peg", "bar", T, HALF, 0.03))


def _joint(w: World) -> tuple[str, int]:
    (att,) = [a for a in w.attachments.values() if a.child == "peg"]
    return att.kind, att.cid


def _push(w: World, fit: PressSeat, newtons: float, steps: int) -> None:
    """Push the peg into its hole with `newtons` for `steps` control periods, the fit
    following each physics substep (as the `Push` phase has it)."""
    body = w.parts["peg"].body

    def hook(dt: float) -> bool:
        w.wake(body)
        at = w.body_com_pose(body)[:3, 3]
        force = fit.into(w) * newtons
        pb.applyExternalForce(
            body, -1, list(force), list(at), pb.WORLD_FRAME, physicsClientId=w.client
        )
        fit.follow(w)
        return True

    w.substep_hooks.append(hook)
    w.step(steps)
    w.substep_hooks.remove(hook)


def _offset_mm(w: World) -> float:
    T = inv(w.part_pose("block")) @ w.part_pose("peg")
    return float(np.linalg.norm(T[:3, 3] - SEATED[:3, 3])) * 1000


def test_a_thread_holds_the_part_on_its_helix_and_seats_it_at_the_target() -> None:
    with World() as w:
        _cell(w, 0.005)
        th = ThreadState.engage(w, "peg", "block", SEATED, BAR)
        assert th.phi == pytest.approx(2 * math.pi * 5, abs=0.05)  # 5 mm at 1 mm a turn
        assert np.allclose(th.rel(0.0), SEATED) and np.allclose(
            th.rel(th.phi)[:3, 3], SEATED[:3, 3] + (0, 0, 0.005), atol=1e-4
        )
        assert _joint(w)[0] == "thread"
        w.step(30)
        assert _offset_mm(w) == pytest.approx(5.0, abs=0.3)  # held where it went in
        first = th.cid
        th.seat(w)
        assert th.seated and _joint(w) == ("attached", th.cid) and th.cid != first
        w.step(60)
        assert _offset_mm(w) < 0.3


def test_a_dowel_fit_sticks_below_its_holding_force_and_seats_at_the_target() -> None:
    with World() as w:
        _cell(w, 0.006)
        fit = DowelFit.engage(w, "peg", "block", SEATED)
        assert isinstance(fit, PressSeat) and fit.hold == DEFAULT_HOLD
        assert w.threads["peg"] is fit and _joint(w)[0] == "fit"
        for _ in range(60):  # its own weight (0.3 N) is far below the fit's 15 N
            w.step()
            fit.follow(w)
        assert fit.depth == pytest.approx(0.006, abs=2e-4)
        assert fit.measured_depth(w) == pytest.approx(0.006, abs=5e-4)
        _push(w, fit, 5.0, 60)  # a third of its holding force: it sticks
        assert fit.depth == pytest.approx(0.006, abs=2e-4)
        _push(w, fit, 40.0, 60)  # beyond it: it slips deeper, never past seated
        assert 0.0 <= fit.depth < 0.004
        fit.seat(w)
        assert fit.seated and fit.depth == 0.0 and _joint(w)[0] == "attached"
        w.step(60)
        assert _offset_mm(w) < 0.3


def test_a_panel_rests_where_it_came_to_rest_then_is_pressed_and_seated() -> None:
    """`JoinState`: resting (50 N) where it is, a fit on the holes' axis at the depth it still
    has to go, then seated; `fastened` is its `seated`."""
    pairs = (HolePair((0.0, 0.015, 0.015), (0.085, 0.085, 0.04), (0.0, 0.0, -1.0)),)
    with World() as w:
        _cell(w, 0.004)
        state = JoinState.rest(w, "peg", "block", SEATED, pairs)
        assert state.hold == RESTING_FORCE and _joint(w)[0] == "resting"
        w.step(30)
        assert state.measured_depth(w) == pytest.approx(0.004, abs=3e-4)
        state.begin_press(w, DEFAULT_HOLD)
        assert _joint(w)[0] == "fit" and state.depth == pytest.approx(0.004, abs=3e-4)
        assert np.allclose(state.rel(0.0), SEATED)
        assert not state.fastened
        state.seat(w, SEATED_FORCE)
        assert state.fastened and state.seated and _joint(w)[0] == "attached"
        state.fastened = False  # the flag is one: setting either sets both
        assert not state.seated
        w.step(60)
        assert _offset_mm(w) < 0.3
