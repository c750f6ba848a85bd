"""A panel placed through two holes at once: taken level from a rack by a side edge, carried
to its blueprint pose on the base part (resting on a platform), lowered until both hole pairs
meet (about 15 s of simulation, 13 s wall), and refused when the pairs cannot all meet."""

from __future__ import annotations

import numpy as np
import pytest

from ikeabot.sim.joins import HolePair, JoinState, pair_errors
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import run_skills
from ikeabot.sim.skills.manipulation import PickUpEdge, PlaceJoins
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import trans

BOARD = (0.01, 0.15, 0.125)  # half extents: 20 mm thick, 0.3 m wide, 0.25 m high
SEAT = (0.2, 0.25, 0.015)
#: The board's two holes at its lower edge, the seat's two holes on its upper face.
PAIRS = (
    HolePair((0.01, 0.075, 0.0), (0.35, 0.175, 0.03), (0.0, 0.0, -1.0)),
    HolePair((0.01, 0.225, 0.0), (0.35, 0.325, 0.03), (0.0, 0.0, -1.0)),
)
TARGET = trans(0.34, 0.1, 0.03)  # the board's frame in the seat's (the blueprint pose)


def _cell(w: World):
    w.add_floor()
    # the rack: a pedestal and two low walls holding the board on its edge
    w.add_static_box("pedestal", (0.46, 0.0, 0.1), (0.05, 0.16, 0.1))
    for x in (0.439, 0.481):
        w.add_static_box(f"wall_{x}", (x, 0.0, 0.24), (0.01, 0.15, 0.04))
    w.add_static_box("platform", (-0.9, 0.0, 0.09), (0.2, 0.2, 0.09))
    w.add_part(PartSpec("seat", "root", trans(-1.1, -0.25, 0.18), SEAT, 0.3))
    w.add_part(PartSpec("board", "panel", trans(0.45, -0.15, 0.2005), BOARD, 0.05))
    return add_robot(w, "r0", (0.0, 0.0, 0.0))


def test_a_panel_goes_onto_two_holes_at_once() -> None:
    with World() as w:
        r = _cell(w)
        w.step(20)
        # by its side edge (y = 0 of the board), half-way up
        pick = PickUpEdge(r, "board", (0.01, 0.0, 0.15), (0.0, 1.0, 0.0), 0.02)
        (res,) = run_skills(w, [pick], max_time=90.0)
        assert res.ok, res.message
        assert r.holding == "board"
        place = PlaceJoins(r, "board", "seat", TARGET, PAIRS)
        (res,) = run_skills(w, [place], max_time=120.0)
        assert res.ok, res.message
        state = w.threads["board"]
        assert isinstance(state, JoinState) and r.holding is None
        w.step(60)  # a second after letting go
        errors = pair_errors(w, "board", "seat", PAIRS)
        assert max(e[0] for e in errors) <= 0.003 and max(e[1] for e in errors) <= 0.004
        T = np.linalg.inv(w.part_pose("seat")) @ w.part_pose("board")
        assert np.linalg.norm(T[:3, 3] - TARGET[:3, 3]) <= 0.005


def test_place_joins_refuses_holes_that_are_not_parallel() -> None:
    with World() as w:
        r = _cell(w)
        skew = (PAIRS[0], HolePair(PAIRS[1].on_part, PAIRS[1].on_base, (0.0, 0.2, -0.98)))
        with pytest.raises(Exception, match="not parallel"):
            PlaceJoins(r, "board", "seat", TARGET, skew).axis_in_base()


@pytest.mark.slow
def test_holes_that_cannot_all_meet_fail_the_place() -> None:
    """The seat's second hole 10 mm off where the board's is: the closed loop centres the
    board between them, 5 mm off each, beyond the 3 mm capture."""
    off = (PAIRS[0], HolePair(PAIRS[1].on_part, (0.36, 0.325, 0.03), PAIRS[1].direction))
    with World() as w:
        r = _cell(w)
        w.step(20)
        pick = PickUpEdge(r, "board", (0.01, 0.0, 0.15), (0.0, 1.0, 0.0), 0.02)
        (res,) = run_skills(w, [pick], max_time=90.0)
        assert res.ok, res.message
        (res,) = run_skills(w, [PlaceJoins(r, "board", "seat", TARGET, off)], max_time=120.0)
        assert not res.ok and "mm off its axis" in res.message
        assert "board" not in w.threads and r.holding == "board"


@pytest.mark.slow
@pytest.mark.parametrize(("hold", "seated"), [(15.0, True), (400.0, False)])
def test_a_panel_resting_on_its_dowels_is_pressed_home(hold: float, seated: bool) -> None:
    """Placed with its dowels 3 mm into their holes' mouths, the board is taken again by its
    edge and pushed down the axis: home against a 15 N fit; against a 400 N one (more than the
    youBot arm pushes) the press fails short of seated and the board stays where it rests."""
    from ikeabot.sim.skills.press import PressJoins

    with World() as w:
        r = _cell(w)
        w.step(20)
        edge, inward = (0.01, 0.0, 0.15), (0.0, 1.0, 0.0)
        (res,) = run_skills(w, [PickUpEdge(r, "board", edge, inward, 0.02)], max_time=90.0)
        assert res.ok, res.message
        place = PlaceJoins(r, "board", "seat", TARGET, PAIRS, short=0.003)
        (res,) = run_skills(w, [place], max_time=120.0)
        assert res.ok, res.message
        state = w.threads["board"]
        assert isinstance(state, JoinState) and state.measured_depth(w) > 0.002
        press = PressJoins(r, "board", edge, inward, 0.02, hold=hold)
        (res,) = run_skills(w, [press], max_time=120.0)
        assert res.ok is seated, res.message
        if seated:
            assert (
                state.fastened and max(e[1] for e in pair_errors(w, "board", "seat", PAIRS)) < 5e-4
            )
        else:
            assert "short of seated" in res.message and not state.fastened
            assert state.measured_depth(w) > 0.002
