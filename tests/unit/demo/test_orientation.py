"""The build orientation's record (`ikeabot.demo.orientation.Orientation`): the level reach
is computed only when a panel is held level, and a way is open only when every screw can be
driven."""

from __future__ import annotations

from pathlib import Path

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.orientation import Need, Orientation, choose_orientation
from ikeabot.kit import load_kit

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
    assert stuck.why_not() == "a screw into `b` could not be driven"
    assert Orientation(frame, 0.53, (low,)).fits
