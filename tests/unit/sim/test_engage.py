"""Setting a panel onto its holes (`ikeabot.sim.skills.engage`, the last phase of `CarryPlace`
and `SlidePlace`): refused while a hole pair is short, rested (or seated, for dowels) once
they meet."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest
from sim_scenes import root_on_platform

from ikeabot.sim.joins import HolePair, JoinState
from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.engage import engage_on_holes, holes_meet
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import inv, trans

BOARD = (0.01, 0.15, 0.125)
SEAT = (0.2, 0.25, 0.015)
PAIRS = (
    HolePair((0.01, 0.075, 0.0), (0.35, 0.175, 0.03), (0.0, 0.0, -1.0)),
    HolePair((0.01, 0.225, 0.0), (0.35, 0.325, 0.03), (0.0, 0.0, -1.0)),
)
TARGET = trans(0.34, 0.1, 0.03)  # the board's frame in the seat's


@dataclass(frozen=True)
class _On:
    part: str = "board"
    base_part: str = "seat"
    target_in_base: np.ndarray = field(default_factory=TARGET.copy)
    pairs: tuple[HolePair, ...] = PAIRS
    seat: bool = True
    capture: float = 0.003
    axial: float = 0.004


def _scene(w: World, up: float, side: float = 0.0) -> None:
    root_on_platform(w, "seat", SEAT, 0.3, 0.18)
    T = w.part_pose("seat") @ trans(side, 0.0, up) @ TARGET
    w.add_part(PartSpec("board", "panel", T, BOARD, 0.05))


@pytest.mark.parametrize(
    ("up", "side", "message"),
    [
        (0.01, 0.0, "slide: a hole pair of board is 0.0 mm off its axis, 10.0 mm short"),
        (0.0, 0.005, "carry: a hole pair of board is 5.0 mm off its axis, 0.0 mm short"),
    ],
)
def test_a_panel_whose_holes_do_not_meet_is_refused(up: float, side: float, message: str) -> None:
    skill = message.split(":")[0]
    with World() as w:
        _scene(w, up, side)
        with pytest.raises(SkillFailure) as err:
            holes_meet(w, "board", "seat", PAIRS, 0.003, 0.004, skill)
        assert str(err.value) == message
        with pytest.raises(SkillFailure):
            engage_on_holes(w, _On(), skill)
        assert "board" not in w.threads


@pytest.mark.parametrize("seat", [True, False])
def test_a_panel_on_its_holes_rests_there_and_dowels_are_seated(seat: bool) -> None:
    with World() as w:
        _scene(w, 0.002)  # within the 4 mm the dowels' mouths take
        state = engage_on_holes(w, _On(seat=seat), "carry")
        assert isinstance(state, JoinState) and w.threads["board"] is state
        assert state.fastened is seat
        w.step(120)
        T = inv(w.part_pose("seat")) @ w.part_pose("board")
        assert np.linalg.norm(T[:3, 3] - TARGET[:3, 3]) < 0.003
