"""Relations, static properties, init blocks, costs, quantifiers and named members in the
checked model; their lowering and the interpreter's view of them."""

from __future__ import annotations

import re

from abpl.api import action_costs, check_text
from abpl.diagnostics import DiagnosticSink
from abpl.interp.interpreter import Interpreter
from abpl.interp.state import State, holds
from abpl.lower import LowerOptions, lower_model
from abpl.sema.model import RelValue, TAnd, TExists
from abpl.solve.pddl_text import task_pddl

WORLD = """
type Place { property(bool) visited; }
static relation connected(Place, Place);
relation marked(Place);
type Robot { property(Place) at; static property(bool) fast; }
group cell(Cell)[3]{}
type Cell : Place {}
object robot(Robot){ at = cell[0]; }
init {
  connected(cell[0], cell[1]);
  connected(cell[1], cell[2]);
  cell[0].visited = True;
}
action move(r(Robot), a(Place), b(Place)) cost 7 {
  pre { r.at == a; connected(a, b); }
  post { r.at = b; b.visited = True; marked(b) = True; }
}
goal all() {
  forall p(Place) { p.visited; }
  exists q(Place) { marked(q); }
}
"""


def _check(text: str):
    result = check_text(text, "<t>")
    return result


def test_relations_facts_and_static_inference() -> None:
    model = _check(WORLD).model
    assert model is not None
    assert set(model.relations) == {"connected", "marked"}
    connected = model.relations["connected"]
    assert connected.static
    assert [r.name for r in model.static_relations()] == ["connected"]
    cells = model.groups["cell"]
    assert model.holds_initially(connected, (cells[0], cells[1]))
    assert not model.holds_initially(connected, (cells[1], cells[0]))
    # a value from `init` wins over the group body, and names the member
    assert cells[0].values["visited"] is True and cells[1].values["visited"] is False
    assert "cell[0]" in model.distinguished and "cell[1]" in model.distinguished


def test_costs_and_quantifiers_in_the_model() -> None:
    model = _check(WORLD).model
    assert action_costs(model) == {"move": 7}
    goal = model.goals["all"]
    forall, exists = goal.conds
    assert isinstance(forall, TAnd) and len(forall.operands) == 3  # one per place
    assert isinstance(exists, TExists)
    effect = model.actions["move"].post[2]
    assert isinstance(effect.target, RelValue) and effect.target.rel.name == "marked"


def test_lowering_writes_predicates_costs_and_static_facts() -> None:
    model = _check(WORLD).model
    lowered = lower_model(model, DiagnosticSink(), LowerOptions())
    text = task_pddl(lowered.task)
    assert "(connected " in text.domain and "(marked " in text.domain
    assert ":action-costs" in text.domain and "(increase (total-cost) 7)" in text.domain
    assert "connected" in lowered.task.static
    assert "marked" not in lowered.task.static


def test_interpreter_reads_relations_and_exists() -> None:
    model = _check(WORLD).model
    interp = Interpreter(model)
    state = State.initial(model)
    goal = model.goals["all"]
    assert not holds(goal.conds[1], state, {}, model)
    from abpl.lift.recipe import RecipeStep

    result = interp.replay(
        [
            RecipeStep("move", ("robot", "cell[0]", "cell[1]"), ()),
            RecipeStep("move", ("robot", "cell[1]", "cell[2]"), ()),
        ]
    )
    assert result.ok, result.failures
    assert holds(goal.conds[1], result.final, {}, model)


def test_a_relation_that_does_not_hold_stops_a_step() -> None:
    model = _check(WORLD).model
    from abpl.lift.recipe import RecipeStep

    result = Interpreter(model).replay([RecipeStep("move", ("robot", "cell[0]", "cell[2]"), ())])
    assert not result.ok


def test_errors_have_locations() -> None:
    bad = WORLD.replace("marked(b) = True;", "connected(a, b) = False; r.fast = True;")
    result = _check(bad)
    codes = [(d.code, d.span.line) for d in result.diagnostics]
    assert codes.count(("E0408", 16)) == 2  # the `post` line of `move`


def test_concrete_index_names_a_member() -> None:
    text = """
type Room {}
type Ball { property(Room) at; }
object a(Room){}
object b(Room){}
group ball(Ball)[3]{ at = a; }
action carry(x(Ball)) { pre { x.at == a; } post { x.at = b; } }
goal g() { ball[#2].at == b; }
"""
    model = _check(text).model
    assert model.distinguished == frozenset({"ball[2]"})
    lowered = lower_model(model, DiagnosticSink(), LowerOptions())
    assert any("ball[0] ... ball[1]" in n or "2 interchangeable" in n for n in lowered.notes)


def test_formatting_keeps_the_new_forms() -> None:
    from abpl.api import parse
    from abpl.fmt import format_program

    program, sink = parse(WORLD, "<t>")
    assert program is not None
    once = format_program(program, WORLD)
    again, _ = parse(once, "<t>")
    assert format_program(again, once) == once
    for piece in ("static relation connected(Place, Place);", "cost 7", "forall p(Place) {"):
        assert piece in once


def test_summary_reports_static_and_costs() -> None:
    from abpl.sema.summary import summary

    lines = summary(_check(WORLD).model)
    assert "relation `connected`: declared static" in lines
    assert "relation `marked`: changed by actions" in lines
    assert "property `Robot.fast`: declared static" in lines
    assert "action `move` costs 7" in lines
    assert any(line.startswith("named group members") for line in lines)


NUMBERS = """
type Floor {}
type Lift { property(Floor) at; }
group floor(Floor)[3]{}
object lift(Lift){ at = floor[0]; }
static number travel(Floor, Floor);
init {
  travel(floor[0], floor[1]) = 4;
  travel(floor[1], floor[2]) = 4;
  travel(floor[0], floor[2]) = 9;
}
action go(l(Lift), a(Floor), b(Floor)) cost travel(a, b) {
  pre { l.at == a; }
  post { l.at = b; }
}
goal top() { lift.at == floor[#2]; }
"""


def test_costs_read_from_a_static_number_lower_to_a_numeric_cost() -> None:
    model = _check(NUMBERS).model
    assert model.actions["go"].cost_number[1] == ("a", "b")
    assert sorted(model.number_values.values()) == [4, 4, 9]
    lowered = lower_model(model, DiagnosticSink(), LowerOptions())
    (go,) = [s for s in lowered.task.schemas if s.source == "go"]  # one schema, IPC style
    assert str(go.cost) == "(travel ?a ?b)"
    text = task_pddl(lowered.task)
    assert "(increase (total-cost) (travel ?a ?b))" in text.domain
    values = re.findall(r"\(= \(travel [^)]*\) (\d+)\)", text.problem)
    assert sorted(int(v) for v in values) == [4, 4, 9]


def test_a_cost_must_read_parameters() -> None:
    bad = NUMBERS.replace("cost travel(a, b)", "cost travel(a, floor[1])")
    result = _check(bad)
    assert [d.code for d in result.diagnostics] == ["E0310"]


def test_an_effect_through_a_reference_needs_it_set() -> None:
    from abpl.lift.recipe import RecipeStep

    text = """
type Place { property(bool) visited; }
type Edge { property(Place) to; }
object a(Place){}
object e(Edge){ to = a; }
object f(Edge){}
action visit(x(Edge)) { post { x.to.visited = True; } }
goal g() { a.visited; }
"""
    model = _check(text).model
    interp = Interpreter(model)
    assert interp.replay([RecipeStep("visit", ("e",), ())]).ok
    assert not interp.replay([RecipeStep("visit", ("f",), ())]).ok
    lowered = lower_model(model, DiagnosticSink(), LowerOptions())
    (schema,) = [s for s in lowered.task.schemas if s.source == "visit"]
    assert any(lit.atom.pred == "to" for lit in schema.pre)
