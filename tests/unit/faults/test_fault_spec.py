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
        ("breakdown=assembler@3x", "breakdown=assembler@3x", "not a time"),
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


@pytest.mark.parametrize(
    ("text", "kind", "action", "part", "phase", "delay"),
    [
        ("drop=leg[2]@hand_off", "drop", "hand_off", "leg[2]", "", 0.0),
        ("drop=leg[0]@pick_up/carry+0.5", "drop", "pick_up", "leg[0]", "carry", 0.5),
        ("jam=leg[1]@screw", "jam", "screw", "leg[1]", "", 0.0),
        ("slip=*@team+1", "slip", "team", "", "", 1.0),
    ],
)
def test_a_fault_can_be_forced_at_an_event(text, kind, action, part, phase, delay) -> None:
    s = parse_faults(text)
    assert not s.empty and s.rates == () and len(s.forced) == 1
    f = s.forced[0]
    assert (f.kind, f.on.action, f.on.part, f.on.phase, f.on.delay) == (
        kind,
        action,
        part,
        phase,
        delay,
    )
    assert parse_faults(s.text()) == s


def test_a_breakdown_can_be_tied_to_an_event() -> None:
    s = parse_faults("breakdown=assembler_2@place:leg[3]/back_off+0.2,breakdown=assembler@team")
    a, b = s.breakdowns
    assert a.robot == "assembler_2" and a.on is not None
    assert (a.on.action, a.on.part, a.on.phase, a.on.delay) == ("place", "leg[3]", "back_off", 0.2)
    assert b.on is not None and (b.on.action, b.on.part) == ("team", "")
    assert parse_faults(s.text()) == s
    plan = FaultPlan(s, 0)
    assert plan.breakdowns() == []  # none at a time
    assert [r for r, _ in plan.triggered_breakdowns()] == ["assembler_2", "assembler"]


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("drop=@hand_off", "PART@ACTION"),
        ("drop=leg[1]@1x", "not an action name"),
        ("drop=leg[1]@pick_up/+1", "not a phase name"),
        ("drop=leg[1]@pick_up+-1", "0 or more seconds"),
        ("jam=leg[1]@screw/spin", "acts as its step starts"),
        ("noise=leg[1]@place+2", "acts as its step starts"),
        ("breakdown=assembler@screw:", "names no part"),
        ("breakdown=assembler@screw:leg[0]/", "not a phase name"),
    ],
)
def test_bad_events_name_the_item(text: str, words: str) -> None:
    with pytest.raises(FaultSpecError) as e:
        parse_faults(text)
    assert e.value.where == text and words in e.value.message


def test_an_event_must_name_a_part_and_an_action_of_the_build() -> None:
    parts, actions = ["table_top", "leg[0]"], ["pick_up", "hand_off", "screw", "team"]
    parse_faults("drop=leg[0]@hand_off,breakdown=a@screw:leg[0]").check_events(parts, actions)
    with pytest.raises(FaultSpecError, match=r"part `leg\[7\]`, not in the kit") as e:
        parse_faults("drop=leg[7]@hand_off").check_events(parts, actions)
    assert e.value.where == "drop=leg[7]@hand_off"
    with pytest.raises(FaultSpecError, match="action `soon`, not one of the recipe's") as e:
        parse_faults("breakdown=a@soon").check_events(parts, actions)
    assert e.value.where == "breakdown=a@soon"


def test_a_forced_fault_is_given_once_at_the_step_it_names() -> None:
    plan = FaultPlan(parse_faults("drop=leg[2]@hand_off"), 3)
    assert plan.forced("drop", "pick_up", "pick_up", "leg[2]") is None  # another action
    assert plan.forced("drop", "hand_off", "hand_off", "leg[1]") is None  # another part
    assert plan.forced("jam", "hand_off", "hand_off", "leg[2]") is None  # another kind
    on = plan.forced("drop", "hand_off", "hand_off", "leg[2]")
    assert on is not None and on.part == "leg[2]"
    assert plan.forced("drop", "hand_off", "hand_off", "leg[2]") is None  # once
    # the library skill kind names it as well as the recipe's action
    plan = FaultPlan(parse_faults("slip=*@team"), 3)
    assert plan.forced("slip", "flip_table", "team", "") is not None


@pytest.mark.parametrize(
    "text",
    [
        "breakdown=a@screw:leg[0]+1.5",
        "breakdown=a@screw:leg[0]/spin+1",
        "breakdown=a@screw/spin",
        "breakdown=a@team+2",
        "breakdown=a@team",
        "breakdown=a@130:0.2",
        "drop=leg[0]@pick_up/carry+1.6",
        "drop=*@hand_off",
    ],
)
def test_an_event_is_written_back_as_it_was_given(text: str) -> None:
    assert parse_faults(text).text() == text


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("breakdown=a@1x", "`1x` is not a time in seconds"),
        ("breakdown=a@-1", "breakdown time -1 must be 0 or more seconds"),
        ("breakdown=a@1e999", "breakdown time 1e999 must be 0 or more seconds"),
        ("breakdown=a@1.5.2", "`1.5.2` is not a time in seconds"),
        ("drop=leg[1]@pick_up+soon", "`soon` is not a delay in seconds"),
        ("drop=leg[1]@pick_up+nan", "delay nan must be 0 or more seconds"),
        ("breakdown=a@team+-1", "delay -1 must be 0 or more seconds"),
    ],
)
def test_times_and_delays_are_checked_alike(text: str, message: str) -> None:
    with pytest.raises(FaultSpecError) as e:
        parse_faults(text)
    assert (e.value.where, e.value.message) == (text, message)
