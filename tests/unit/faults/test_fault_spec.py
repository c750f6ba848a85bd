"""Fault specs: parsing, bad input with the item named, seeded reproducible draws."""

from __future__ import annotations

import pytest

from ikeabot.faults import DEFAULT_FAULTS, FaultPlan, FaultSpecError, parse_faults


def test_spec_parses_rates_and_breakdowns() -> None:
    s = parse_faults("drop=0.1,jam=0.1,breakdown=assembler@120")
    assert s.rate("drop") == 0.1 and s.rate("jam") == 0.1 and s.rate("slip") == 0.0
    assert [(b.robot, b.at_s, b.p) for b in s.breakdowns] == [("assembler", 120.0, 1.0)]
    assert parse_faults(s.text()) == s
    assert parse_faults("").empty and parse_faults("none").empty


def test_default_fault_model_has_every_kind() -> None:
    s = parse_faults(DEFAULT_FAULTS)
    assert all(s.rate(k) > 0 for k in ("noise", "drop", "jam", "offhole", "slip"))
    assert s.breakdowns and 0 < s.breakdowns[0].p < 1


@pytest.mark.parametrize(
    ("text", "where", "words"),
    [
        ("bogus=0.1", "bogus=0.1", "unknown fault kind `bogus`"),
        ("drop=1.5", "drop=1.5", "outside [0, 1]"),
        ("drop=-0.1", "drop=-0.1", "outside [0, 1]"),
        ("drop=nan", "drop=nan", "outside [0, 1]"),
        ("drop=x", "drop=x", "not a probability"),
        ("drop", "drop", "KIND=VALUE"),
        ("drop=0.1,drop=0.2", "drop=0.2", "twice"),
        ("breakdown=assembler", "breakdown=assembler", "ROBOT@SECONDS"),
        ("breakdown=assembler@soon", "breakdown=assembler@soon", "not a time"),
        ("breakdown=assembler@-3", "breakdown=assembler@-3", "0 or more"),
        ("breakdown=assembler@3:2", "breakdown=assembler@3:2", "outside [0, 1]"),
    ],
)
def test_bad_specs_name_the_item(text: str, where: str, words: str) -> None:
    with pytest.raises(FaultSpecError) as e:
        parse_faults(text)
    assert e.value.where == where and words in e.value.message


def test_breakdown_must_name_a_robot_of_the_crew() -> None:
    s = parse_faults("breakdown=robby@3")
    s.check_robots(["robby", "assembler"])
    with pytest.raises(FaultSpecError, match="robot `robby`, not in the crew"):
        s.check_robots(["deliverer", "assembler"])


def test_draws_are_seeded_and_keyed_by_step_and_attempt() -> None:
    spec = parse_faults("drop=0.5,breakdown=assembler_2@60:0.5")
    a, b, c = FaultPlan(spec, 7), FaultPlan(spec, 7), FaultPlan(spec, 8)
    steps = [f"pick_up(deliverer, leg[{i}])" for i in range(40)]
    fa = [a.fires("drop", s, k) is not None for s in steps for k in (1, 2)]
    fb = [b.fires("drop", s, k) is not None for s in reversed(steps) for k in (1, 2)]
    fc = [c.fires("drop", s, k) is not None for s in steps for k in (1, 2)]
    # the same key gives the same draw whatever the order of the calls
    assert fa == [b.fires("drop", s, k) is not None for s in steps for k in (1, 2)] and sorted(
        fb
    ) == sorted(fa)
    assert fa != fc  # another seed, other faults
    assert 20 < sum(fa) < 60  # about half of 80
    assert a.fires("jam", steps[0], 1) is None  # rate 0: never
    assert {tuple(FaultPlan(spec, s).breakdowns()) for s in range(20)} == {
        (),
        (("assembler_2", 60.0),),
    }
