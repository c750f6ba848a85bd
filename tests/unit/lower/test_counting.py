"""The counting lowering: which groups are counted and why not, the encoding, lifting back."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from abpl.api import check_text
from abpl.cli import main
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import write_pddl
from abpl.pipeline import solve_text

ROOT = Path(__file__).resolve().parents[3]
GRIPPER = (ROOT / "examples" / "abpl" / "gripper.abpl").read_text(encoding="utf-8")

TOKENS = """type Room {}
type Token {
  property(Room) at = None;
  property(bool) done = False;
}
type Robot { property(Room) at = None; }
object r0(Room){}
object r1(Room){}
object bot(Robot){ at = r0; }
group tok(Token)[3]{ at = r0; }
action move(from(Room), to(Room)) {
  pre { bot.at == from; }
  post { bot.at = to; }
}
action carry(t(Token), from(Room), to(Room)) {
  pre { t.at == from; bot.at == from; }
  post { t.at = to; bot.at = to; }
}
EXTRA
goal g() { GOAL }
"""
ALL_AT_R1 = "tok[0].at == r1; tok[1].at == r1; tok[2].at == r1;"


def lowered(text: str, **options):
    checked = check_text(text, "t.abpl")
    assert checked.ok, [str(d) for d in checked.diagnostics]
    return lower_model(checked.model, checked.sink, LowerOptions(**options))


def tokens(extra: str = "", goal: str = ALL_AT_R1) -> str:
    return TOKENS.replace("EXTRA", extra).replace("GOAL", goal)


def test_gripper_counts_the_balls_and_not_the_grippers() -> None:
    low = lowered(GRIPPER)
    assert low.counted_groups() == ["ball"]
    (ball,) = low.counting.counted
    assert len(ball.members) == 14 and len(ball.states) == 4
    assert (
        "appears in the member states of the counted group `ball`"
        in (low.counting.ruled_out["robby.gripper"])
    )
    # the members are no PDDL objects any more; counts and states are
    assert not any(o.startswith("ball_") and o[5:].isdigit() for o in low.task.objects)
    assert sum(1 for t in low.task.objects.values() if t == "count") == 15
    names = {a.pred for a in low.task.init}
    assert {"count_ball", "next_count", "move_pick"} <= names


def test_no_counting_keeps_every_member() -> None:
    low = lowered(GRIPPER, counting=False)
    assert low.counted_groups() == []
    assert sum(1 for o in low.task.objects if o.startswith("ball_")) == 14


def test_goal_fails_in_three_of_four_ball_states() -> None:
    low = lowered(GRIPPER)
    goal = [str(g) for g in low.task.goal]
    zero = [g for g in goal if g.startswith("(count_ball") and g.endswith(" n0)")]
    assert len(zero) == 3, goal
    assert any(g.endswith(" n14)") for g in goal), goal


@pytest.mark.parametrize(
    "extra, goal, rule",
    [
        (
            "action two(a(Token), b(Token)) { pre { a.at == b.at; } post { a.done = True; } }",
            ALL_AT_R1,
            "binds 2 members of the group at once",
        ),
        (  # every member, alike, no effect on them: pinned to the members (rewrite.py)
            "action all_home() { pre { tok[0].at == r0; tok[1].at == r0; tok[2].at == r0; "
            "bot.at == r0; } post { bot.at = r1; } }",
            ALL_AT_R1,
            "names member `tok[0]` concretely",
        ),
        (
            "action two(a(Token), b(Token)) { pre { a.done == True; } post { b.done = True; } }",
            "tok[0].done == True; tok[1].done == True; tok[2].done == True;",
            "binds 2 members of the group at once",
        ),
    ],
)
def test_rules_that_rule_a_group_out(extra: str, goal: str, rule: str) -> None:
    low = lowered(tokens(extra, goal))
    assert low.counted_groups() == []
    assert rule in low.counting.ruled_out["tok"], low.counting.ruled_out


def test_a_goal_on_one_member_is_a_counted_goal_check() -> None:
    sol = solve_text(tokens(goal="tok[0].at == r1;"), "t.abpl", optimal=True)
    assert sol.lowered.counted_groups() == ["tok"]
    assert sol.status == "solved-optimally" and len(sol.steps) == 1 and sol.replayed


def test_a_goal_on_two_of_three_members_is_not_counted() -> None:
    goal = "tok[0].at == r1; tok[1].at == r1;"
    low = lowered(tokens(goal=goal))
    assert "the goal binds 2 members" in low.counting.ruled_out["tok"]
    sol = solve_text(tokens(goal=goal), "t.abpl", optimal=True)
    assert sol.status == "solved-optimally" and len(sol.steps) == 3 and sol.replayed


def test_members_referring_to_each_other_are_not_counted() -> None:
    text = """type Node { property(Node) next = None; }
group node(Node)[3]{}
action link(a(Node), b(Node)) { pre { a.next == None; } post { a.next = b; } }
goal g() { node[0].next == node[1]; }
"""
    low = lowered(text)
    assert low.counted_groups() == []
    assert "binds 2 members" in low.counting.ruled_out["node"]
    # a member referring to itself is one member: counted
    selfish = (
        text.replace("a.next = b", "a.next = a")
        .replace(", b(Node)", "")
        .replace("== node[1]", "== node[0]")
    )
    sol = solve_text(selfish, "t.abpl", optimal=True)
    assert sol.lowered.counted_groups() == ["node"]
    assert sol.status == "solved-optimally" and len(sol.steps) == 1 and sol.replayed


def test_counted_plan_lifts_to_first_members_in_index_order() -> None:
    sol = solve_text(tokens(), "t.abpl", optimal=True)
    assert sol.status == "solved-optimally" and sol.replayed
    assert sol.lowered.counted_groups() == ["tok"]
    assert [s.text() for s in sol.steps] == [
        "step carry(tok[0], r0, r1);",
        "step move(r1, r0);",
        "step carry(tok[1], r0, r1);",
        "step move(r1, r0);",
        "step carry(tok[2], r0, r1);",
    ]
    assert sol.as_json()["counted_groups"] == ["tok"]


def test_a_stay_binding_keeps_the_count() -> None:
    extra = "action polish(t(Token)) { pre { t.at == r1; bot.at == r1; } post { bot.at = r1; } }"
    low = lowered(tokens(extra))
    assert any(s.name.startswith("polish") and s.counted for s in low.task.schemas) is False
    # polish changes nothing (its effect is a no-op): left out, as before counting
    stay = "action mark(t(Token)) { pre { t.at == r1; bot.at == r0; } post { bot.at = r1; } }"
    low = lowered(tokens(stay))
    marks = [s for s in low.task.schemas if s.source == "mark"]
    assert marks and all(s.counted and not s.counted.moves for s in marks)


def test_names_json_and_explain_say_which_groups_were_counted(tmp_path, capsys) -> None:
    path = tmp_path / "g.abpl"
    path.write_text(GRIPPER, encoding="utf-8")
    assert main(["compile", str(path), "-o", str(tmp_path / "out"), "--explain"]) == 0
    err = capsys.readouterr().err
    assert "note: group `ball` counted: 14 members, 4 reachable member states" in err
    assert "note: group `robby.gripper` not counted:" in err
    names = json.loads((tmp_path / "out" / "names.json").read_text(encoding="utf-8"))
    assert names["group:ball"] == "counted (4 member states)"
    assert names["group:robby.gripper"].startswith("named, not counted:")
    assert main(["compile", str(path), "-o", str(tmp_path / "o2"), "--no-counting"]) == 0
    names = json.loads((tmp_path / "o2" / "names.json").read_text(encoding="utf-8"))
    assert "group:ball" not in names


def test_counted_pddl_is_strips_with_typing() -> None:
    text = write_pddl(lowered(GRIPPER))
    assert "(:requirements :strips :typing" in text.domain
    assert "forall" not in text.domain and "when" not in text.domain
    assert "(count_ball ball_s" in text.problem


def test_solve_json_reports_counted_groups(tmp_path, capsys) -> None:
    path = tmp_path / "t.abpl"
    path.write_text(tokens(), encoding="utf-8")
    assert main(["solve", str(path), "--optimal", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["counted_groups"] == ["tok"] and out["plan_length"] == 5
    assert main(["solve", str(path), "--optimal", "--json", "--no-counting"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["counted_groups"] == [] and out["plan_length"] == 5


LEGS = """type Spot { property(Object) attached_to = None; }
type Leg { object hole(Spot){} }
type Top { group hole(Spot)[3]{} }
type Robot { property(Object) holding = None; }
object top(Top){}
object bot(Robot){}
group leg(Leg)[3]{}
action pick(leg(Leg)) {
  pre { bot.holding == None; leg.hole.attached_to == None; }
  post { bot.holding = leg; }
}
action attach(leg(Leg)) {
  pre { bot.holding == leg; leg.hole.attached_to == None; top.hole[0].attached_to == None; }
  post {
    bot.holding = None;
    top.hole[0].attached_to = leg.hole;
    leg.hole.attached_to = top.hole[0];
  }
}
goal g() {
  top.hole[0].attached_to != None;
  top.hole[1].attached_to != None;
  top.hole[2].attached_to != None;
}
"""


def test_members_with_parts_are_counted_as_units_with_capacities() -> None:
    low = lowered(LEGS)
    assert low.counted_groups() == ["leg"]
    (leg,) = low.counting.counted
    assert dict(leg.units[1]) == {"*": "leg_1", "*.hole": "leg_1_hole"}
    assert leg.descriptions[1] == (
        "{(attached_to_none *.hole) (holding bot *) (part_leg_hole * *.hole)}"
    )
    fits = {(a.args[0], a.args[1]) for a in low.task.init if a.pred == "fits_leg"}
    held = leg.states[1]  # the robot holds one leg at a time: counts 0 and 1 only
    assert {n for s, n in fits if s == held} == {"n0", "n1"}
    assert {n for s, n in fits if s == leg.states[0]} == {"n0", "n1", "n2", "n3"}
    sol = solve_text(LEGS, "legs.abpl", optimal=True)
    assert sol.status == "solved-optimally" and len(sol.steps) == 6 and sol.replayed
    assert sol.steps[1].text() == "step attach(leg[0]) where top.hole[0] = top.hole[0];"


def test_encodings_too_large_are_ruled_out(monkeypatch) -> None:
    from abpl.lower import counting

    monkeypatch.setattr(counting, "MAX_ENCODING", 10)
    low = lowered(LEGS)
    assert low.counted_groups() == []
    assert "possible ground atoms (more than 10" in low.counting.ruled_out["leg"]


def test_a_group_too_large_to_count_keeps_symmetry_breaking() -> None:
    """A move grounds over two counts: 1,000 members would mean millions of operators."""
    big = """
type Room {}
type Ball { property(bool) carried; property(Room) at; }
object left(Room){}
object right(Room){}
group ball(Ball)[1000]{ at = left; }
action carry(b(Ball), to(Room)) { pre { !b.carried; } post { b.at = to; b.carried = True; } }
goal moved() { ball[0].at == right; }
"""
    low = lowered(big)
    assert low.counted_groups() == []
    assert "could ground" in low.counting.ruled_out["ball"]
    assert any("symmetry broken" in n for n in low.notes)
