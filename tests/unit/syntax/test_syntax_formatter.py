"""`abpl fmt`: canonical layout, idempotent, comments kept, meaning unchanged."""

from __future__ import annotations

from pathlib import Path

from hypothesis import given, settings
from hypothesis import strategies as st
from reference_material import shared_file

from abpl.api import parse, parse_recipe_text
from abpl.fmt import cond_text, format_program, format_recipe
from abpl.syntax import ast

DATA = shared_file("paper")
LISTING2 = (DATA / "listing2-lack-blueprint.abpl").read_text(encoding="utf-8")
LISTING3 = (DATA / "listing3-lack-recipe.abpl").read_text(encoding="utf-8")
CASES = sorted((Path(__file__).resolve().parents[3] / "conformance" / "frontend").glob("*.abpl"))


def fmt(text: str) -> str:
    program, sink = parse(text)
    assert program is not None, [d.message for d in sink.diagnostics]
    return format_program(program, text)


def assert_stable(text: str) -> str:
    """Format `text`; the result has the same tree and comments and is a fixed point."""
    once = fmt(text)
    before, _ = parse(text)
    after, _ = parse(once)
    assert after.items == before.items
    assert [c.text for c in after.comments] == [c.text for c in before.comments]
    assert fmt(once) == once
    return once


def test_listing2_is_a_fixed_point() -> None:
    assert fmt(LISTING2) == LISTING2


def test_listing3_is_a_fixed_point() -> None:
    recipe, _ = parse_recipe_text(LISTING3)
    assert format_recipe(recipe, LISTING3) == LISTING3


def test_canonical_layout() -> None:
    messy = (
        "type   Leg:Part{property( bool )mounted=True;object hole ( Spot ) { } }\n"
        "group leg(Leg)[4]{hole.attached_to=None;};\n"
        "action  a ( l ( Leg ) [ 2 ] ,t(Top) ){post{l[0].mounted=False;}pre{ ! l[1].mounted ;}}\n"
        "goal g(){(a||b)&&!(c==None);}"
    )
    assert fmt(messy) == (
        "type Leg : Part {\n"
        "  property(bool) mounted = True;\n"
        "  object hole(Spot){}\n"
        "}\n"
        "group leg(Leg)[4] {\n"
        "  hole.attached_to = None;\n"
        "}\n"
        "action a(l(Leg)[2], t(Top)) {\n"
        "  pre {\n"
        "    !l[1].mounted;\n"
        "  }\n"
        "  post {\n"
        "    l[0].mounted = False;\n"
        "  }\n"
        "}\n"
        "goal g() {\n"
        "  (a || b) && !(c == None);\n"
        "}\n"
    )


def test_absent_and_empty_blocks_are_kept_apart() -> None:
    text = "action a() {}\naction b() {\n  pre {}\n}\naction c() {\n  post {}\n}\n"
    assert fmt(text) == text


def test_blank_lines_between_declarations_collapse_to_one() -> None:
    assert fmt("type A {}\n\n\n\ntype B {}\ntype C {}\n") == "type A {}\n\ntype B {}\ntype C {}\n"


def test_comments_kept_in_place() -> None:
    text = (
        "// header\n"
        "type A { // after the brace\n"
        "  property(bool) b; // trailing\n"
        "  /* before the close */\n"
        "}\n"
        "object a(A){} // after an empty body\n"
        "goal g() { a.b; } // after a one-line goal\n"
        "// the end\n"
    )
    out = assert_stable(text)
    assert out == (
        "// header\n"
        "type A { // after the brace\n"
        "  property(bool) b; // trailing\n"
        "  /* before the close */\n"
        "}\n"
        "object a(A){} // after an empty body\n"
        "goal g() {\n"
        "  a.b;\n"
        "} // after a one-line goal\n"
        "// the end\n"
    )


def test_comments_inside_statements_and_empty_bodies() -> None:
    out = assert_stable(
        "type /* a */ A { /* b */ }\n"
        "object x(A){ b = /* c */ True; /* d */ }\n"
        "action f(p(A)) { pre { /* e */ ! /* f */ p.b; } }\n"
    )
    assert "/* b */" in out and "/* d */" in out


def test_parentheses_that_change_the_tree_are_kept() -> None:
    out = assert_stable("goal g() { (a || b) || c; (a && b) && c; !(a || b); !(a == b); }")
    assert "(a || b) || c;" in out and "(a && b) && c;" in out
    assert "!(a || b);" in out and "!(a == b);" in out


def test_redundant_parentheses_are_dropped() -> None:
    assert fmt("goal g() { ((a)); (a && b) || c; }") == "goal g() {\n  a;\n  a && b || c;\n}\n"


def test_recipe_with_where_bindings() -> None:
    text = (
        "step  flip_table( robot,leg , table_top )where leg[0]=leg[2] ,"
        "table_top.hole[0] = table_top.hole[3] ;  // a comment\n\n\nstep noop( );\n"
    )
    recipe, _ = parse_recipe_text(text)
    out = format_recipe(recipe, text)
    assert out == (
        "step flip_table(robot, leg, table_top) where leg[0] = leg[2], "
        "table_top.hole[0] = table_top.hole[3]; // a comment\n\nstep noop();\n"
    )
    again, _ = parse_recipe_text(out)
    assert format_recipe(again, out) == out


def test_every_conformance_case_is_stable() -> None:
    for case in CASES:
        text = case.read_text(encoding="utf-8")
        program, _ = parse(text)
        if program is not None:
            assert_stable(text)


def test_empty_program() -> None:
    assert fmt("") == ""
    assert fmt("// only a comment") == "// only a comment\n"


# ---- conditions: printing then parsing gives the same tree ----

_names = st.sampled_from(["a", "b.c", "d[0].e", "f.g[1]"]).map(
    lambda s: parse(f"goal g() {{ {s}; }}")[0].items[0].body[0].cond.value
)
_values = st.one_of(
    _names, st.sampled_from([ast.BoolLit(None, True), ast.BoolLit(None, False), ast.NoneLit(None)])
)
_atoms = st.one_of(
    st.builds(lambda v: ast.Truth(None, v), _values),
    st.builds(
        lambda a, op, b: ast.Compare(None, a, op, b),
        _values,
        st.sampled_from(["==", "!="]),
        _values,
    ),
)


def _extend(children):
    pair = st.lists(children, min_size=2, max_size=3).map(tuple)
    return st.one_of(
        st.builds(lambda c: ast.Not(None, c), children),
        st.builds(lambda cs: ast.And(None, cs), pair),
        st.builds(lambda cs: ast.Or(None, cs), pair),
    )


conditions = st.recursive(_atoms, _extend, max_leaves=8)


@settings(max_examples=300, deadline=None)
@given(conditions)
def test_cond_text_round_trips(cond: ast.Cond) -> None:
    text = cond_text(cond)
    program, sink = parse(f"goal g() {{ {text}; }}")
    assert program is not None, (text, [d.message for d in sink.diagnostics])
    assert program.items[0].body[0].cond == cond, text
