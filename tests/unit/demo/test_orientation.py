"""The build orientation's record (`ikeabot.demo.orientation.Orientation`): the level reach
is computed only when a panel is held level, and a way is open only when every screw can be
driven."""

from __future__ import annotations

from pathlib import Path

import pytest

from ikeabot.demo import orientation
from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.orientation import Need, Orientation, choose_orientation
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
CREW = ("deliverer", "assembler", "assembler_2")


def test_a_kit_without_held_panels_never_computes_the_reach() -> None:
    bp = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW)
    chosen = choose_orientation(bp, 0.18)
    assert chosen.needs == () and chosen.reach is None
    assert chosen.over() == () and chosen.fits and chosen.stuck is None


def test_a_way_fits_only_within_the_reach_and_with_every_screw_driven() -> None:
    bp = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW)
    frame = choose_orientation(bp, 0.18).frame
    high, low = Need("a", 0.60, "held"), Need("b", 0.30, "held")
    o = Orientation(frame, 0.53, (low, high))
    assert o.over() == (high,) and not o.fits
    assert o.why_not() == "`a` would be held 0.60 m up"
    stuck = Orientation(frame, 0.53, (low,), ("b", "its screw points up"))
    assert stuck.over() == () and not stuck.fits
    assert stuck.why_not() == "a screw into `b` could not be driven (its screw points up)"
    assert Orientation(frame, 0.53, (low,)).fits


def test_a_way_the_team_action_cannot_right_does_not_fit() -> None:
    bp = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW)
    frame = choose_orientation(bp, 0.18).frame
    o = Orientation(frame, None, (), unturned=True)
    assert not o.fits
    assert o.why_not().startswith("the team action could not stand it up")
    refused = Orientation(frame, None, (), refused=("leg[0]", "it goes on sideways"))
    assert refused.fits  # the part checks rank the ways; they do not close one
    assert refused.why_not() == "`leg[0]` is refused: it goes on sideways"


def test_a_way_whose_part_is_refused_gives_way_to_the_next_that_fits(monkeypatch) -> None:
    """The bookshelf fits on either long edge (+y, -y): with a part refused on the first the
    choice takes the second; with parts refused on both it keeps the first (the layout's own
    check then names the part, as before the choice weighed the part checks)."""
    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), CREW)
    assert choose_orientation(bp, 0.18).frame.down == "+y"
    real = orientation.part_refusal

    def refuse(downs):
        def check(bp, frame):
            return ("shelf[0]", "refused for the test") if frame.down in downs else real(bp, frame)

        return check

    monkeypatch.setattr(orientation, "part_refusal", refuse({"+y"}))
    assert choose_orientation(bp, 0.18).frame.down == "-y"
    monkeypatch.setattr(orientation, "part_refusal", refuse({"+y", "-y"}))
    assert choose_orientation(bp, 0.18).frame.down == "+y"


def test_the_bench_refusal_weighs_every_way_and_the_floor() -> None:
    """Upside down its screws face the platform; lying, the flip could not stand it up (and
    its rings or carries are out of reach); on the floor with the seat on last every ring is
    held but the stretcher hangs between the leg panels with nothing under it: a jig would
    hold it."""
    bp = make_blueprint(load_kit(KITS / "bench" / "bench.yaml"), CREW)
    with pytest.raises(BackendError) as err:
        choose_orientation(bp, 0.18)
    problem = err.value.problem
    assert problem.exit_code == EXIT_CANNOT_BUILD and problem.where == "part `leg_panel[0]`"
    assert "driven upwards from the face of `seat`" in problem.message
    lying = [n for n in problem.notes if n.startswith("built on its")]
    assert len(lying) == 4  # on each face beside the joined one
    assert all("the team action could not stand it up" in n for n in lying)
    # on a long edge its seat's upper rings are out of the rolled hand's band, and the
    # stretcher (a bar screwed through several holes) has no place skill either way up
    for down in ("+y", "-y"):
        (edge,) = [n for n in lying if n.startswith(f"built on its {down} face")]
        assert "a screw into `leg_panel[0]` could not be driven" in edge
        assert "0.405 m above the floor (driven level)" in edge
        assert "`stretcher` is refused: it is a bar placed through several holes" in edge
    assert any(
        n.startswith("built lying on its top face") and "`stretcher` is refused too" in n
        for n in problem.notes
    )
    (floor,) = [n for n in problem.notes if n.startswith("built standing on the floor")]
    assert "every screw head would be within the arm's reach" in floor
    assert "`stretcher` would be 0.120 m above the floor with nothing under it" in floor
    assert "a jig 0.764 x 0.034 m, 0.120 m tall, under `stretcher` would hold it" in floor
    assert "no skill executes `stand_leg_panel` (a part stood on the floor at its pose)" in floor
    assert floor.endswith("(every target is in the base part's frame: no build frame on the floor)")
