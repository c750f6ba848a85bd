"""The parser: AST shapes, 1-based spans at token starts, comments, recipes, syntax errors."""

from __future__ import annotations

from pathlib import Path

import pytest
from reference_material import shared_file

from abpl.api import parse, parse_recipe_text
from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.syntax import ast
from abpl.syntax.parser import RESERVED, Parser, first_word

DATA = shared_file("paper")
LISTING2 = (DATA / "listing2-lack-blueprint.abpl").read_text(encoding="utf-8")
LISTING3 = (DATA / "listing3-lack-recipe.abpl").read_text(encoding="utf-8")


def ok(text: str) -> ast.Program:
    program, sink = parse(text, "t.abpl")
    assert program is not None, [d.message for d in sink.diagnostics]
    assert not sink.diagnostics
    return program


def errors(text: str) -> list[tuple[str, int, int]]:
    program, sink = parse(text, "t.abpl")
    assert program is None
    return [(d.code, d.span.line, d.span.column) for d in sink.sorted()]


def cond_of(text: str) -> ast.Cond:
    goal = ok(f"goal g() {{ {text}; }}").items[0]
    return goal.body[0].cond


def path(text: str) -> ast.Path:
    return cond_of(text).value


# ---- Listing 2 ----


def test_listing2_items() -> None:
    program = ok(LISTING2)
    kinds = [type(i).__name__ for i in program.items]
    assert kinds == ["TypeDecl"] * 4 + ["ObjectDecl", "GroupDecl", "GroupDecl"] + [
        "ActionDecl"
    ] * 3 + ["GoalDecl"]
    names = [i.name for i in program.items]
    assert names == [
        "Robot",
        "AttachmentSpot",
        "TableTop",
        "Leg",
        "table_top",
        "leg",
        "robot",
        "pick_up_leg",
        "attach_leg_to_top",
        "flip_table",
        "assembly",
    ]


def test_listing2_types_and_members() -> None:
    robot, spot, top, leg = ok(LISTING2).items[:4]
    arm = robot.members[0]
    assert isinstance(arm, ast.ObjectDecl) and arm.type_name is None and arm.name == "arm"
    (holding,) = arm.members
    assert holding == ast.PropertyDecl(None, "holding", "Object", None, ast.NoneLit(None))
    hole, upside = top.members
    assert (
        isinstance(hole, ast.GroupDecl)
        and (hole.name, hole.type_name, hole.size) == ("hole", "AttachmentSpot", 4)
        and hole.inits == ()
    )
    assert upside.default == ast.BoolLit(None, True)
    (leg_hole,) = leg.members
    assert (leg_hole.name, leg_hole.type_name, leg_hole.members) == ("hole", "AttachmentSpot", None)
    assert spot.parent is None and spot.members[0].name == "attached_to"


def test_listing2_actions() -> None:
    items = ok(LISTING2).items
    pick, attach, flip, goal = items[7:]
    assert [(p.name, p.type_name, p.count) for p in flip.params] == [
        ("robot", "Robot", 2),
        ("leg", "Leg", 4),
        ("table_top", "TableTop", None),
    ]
    assert (len(pick.pre), len(pick.post)) == (2, 1)
    assert (len(attach.pre), len(attach.post)) == (2, 3)
    assert (len(flip.pre), len(flip.post)) == (5, 1)
    assert pick.has_pre and pick.has_post
    effect = attach.post[1]
    assert isinstance(effect, ast.Assign)
    assert str(effect.target) == "table_top.hole[0].attached_to"
    assert str(effect.value) == "leg.hole"
    first = flip.pre[0].cond
    assert isinstance(first, ast.Compare) and first.op == "=="
    assert first.left.selectors == (
        ast.Index(None, 2),
        ast.Field(None, "hole"),
        ast.Field(None, "attached_to"),
    )
    assert [(p.name, p.type_name) for p in goal.params] == [("table_top", "TableTop")]


def test_listing2_spans_are_1_based_at_token_start() -> None:
    items = ok(LISTING2).items
    robot = items[0]
    assert (robot.span.file, robot.span.line, robot.span.column) == ("t.abpl", 3, 1)
    arm = robot.members[0]
    assert (arm.span.line, arm.span.column) == (4, 3)
    holding = arm.members[0]
    assert (holding.span.line, holding.span.column) == (5, 5)
    assert (holding.type_span.line, holding.type_span.column) == (5, 14)  # `Object`
    top = items[2]
    hole = top.members[0]
    assert (hole.size_span.line, hole.size_span.column) == (12, 30)  # the `4`
    flip = items[9]
    assert (flip.span.line, flip.span.column) == (42, 1)
    robot_param, leg_param, _ = flip.params
    assert (robot_param.span.line, robot_param.span.column) == (42, 19)
    assert (leg_param.count_span.line, leg_param.count_span.column) == (42, 45)
    stmt = flip.pre[0]
    assert (stmt.span.line, stmt.span.column) == (44, 5)
    left = stmt.cond.left
    assert (left.span.line, left.span.column) == (44, 5)
    index, hole_field, _ = left.selectors
    assert (index.span.line, index.span.column) == (44, 8)  # `[`
    assert (hole_field.span.line, hole_field.span.column) == (44, 12)  # `hole`, not the dot
    assert (left.root_span.column, left.root_span.end_column) == (5, 8)


def test_spans_end_exclusive() -> None:
    program = ok("type Room {}\nobject rooma(Room){}\n")
    obj = program.items[1]
    assert (obj.type_span.line, obj.type_span.column, obj.type_span.end_column) == (2, 14, 18)


# ---- declarations ----


def test_inheritance_and_empty_bodies() -> None:
    a, b = ok("type Place {}\ntype Room : Place {}").items
    assert a.parent is None and a.members == ()
    assert b.parent == "Place" and (b.parent_span.line, b.parent_span.column) == (2, 13)


def test_object_and_group_inits() -> None:
    obj, grp = ok(
        "object robby(Robot){ at = rooma; arm.holding = None; }\n"
        "group ball(Ball)[4]{ at = rooma; hole[1].x = True; };"
    ).items
    assert [str(i.target) for i in obj.inits] == ["at", "arm.holding"]
    assert [str(i.value) for i in obj.inits] == ["rooma", "None"]
    assert grp.size == 4 and str(grp.inits[1].target) == "hole[1].x"
    assert grp.inits[1].value == ast.BoolLit(None, True)


def test_top_level_inline_object() -> None:
    (lamp,) = ok("object lamp { property(bool) on; object switch {} };").items
    assert lamp.type_name is None and [m.name for m in lamp.members] == ["on", "switch"]


def test_imports() -> None:
    std, file_ = ok('import assembly;\nimport "parts/legs.abpl";').items
    assert (std.target, std.is_file) == ("assembly", False)
    assert (file_.target, file_.is_file) == ("parts/legs.abpl", True)


def test_actions_without_params_or_blocks() -> None:
    a, b, c = ok("action a() {}\naction b() { pre {} }\naction c(x(T)) { post {} pre {} }").items
    assert a.params == () and not a.has_pre and not a.has_post
    assert b.has_pre and not b.has_post and b.pre == ()
    assert c.has_pre and c.has_post and c.params[0].count is None


def test_goal_params() -> None:
    (goal,) = ok("goal g(l(Leg)[2], t(Top)) { l[0].x; }").items
    assert [(p.name, p.count) for p in goal.params] == [("l", 2), ("t", None)]


# ---- conditions ----


def truth(name: str) -> ast.Truth:
    return ast.Truth(None, ast.Path(None, name))


def test_precedence_or_and_not() -> None:
    c = cond_of("a || b && !c")
    assert c == ast.Or(None, (truth("a"), ast.And(None, (truth("b"), ast.Not(None, truth("c"))))))


def test_parentheses_group() -> None:
    c = cond_of("(a || b) && c")
    assert c == ast.And(None, (ast.Or(None, (truth("a"), truth("b"))), truth("c")))


def test_chains_are_flat() -> None:
    assert cond_of("a && b && c") == ast.And(None, (truth("a"), truth("b"), truth("c")))
    assert cond_of("a || b || c") == ast.Or(None, (truth("a"), truth("b"), truth("c")))


def test_compare_and_literals() -> None:
    c = cond_of("None != x.y")
    assert c == ast.Compare(
        None, ast.NoneLit(None), "!=", ast.Path(None, "x", (ast.Field(None, "y"),))
    )
    assert cond_of("True") == ast.Truth(None, ast.BoolLit(None, True))
    assert cond_of("!!a") == ast.Not(None, ast.Not(None, truth("a")))
    assert cond_of("((a == False))") == ast.Compare(
        None, ast.Path(None, "a"), "==", ast.BoolLit(None, False)
    )


def test_path_str_and_selectors() -> None:
    p = path("table_top.hole[1].attached_to")
    assert str(p) == "table_top.hole[1].attached_to"
    assert p.selectors == (
        ast.Field(None, "hole"),
        ast.Index(None, 1),
        ast.Field(None, "attached_to"),
    )


def test_statement_forms_in_bodies() -> None:
    (action,) = ok("action a() { pre { x = True; } post { x == True; } }").items
    assert isinstance(action.pre[0], ast.Assign)  # the checker reports E0402 with a fix
    assert isinstance(action.post[0], ast.CondStmt)  # and E0403


# ---- comments ----


def test_comments_captured_in_order_with_spans() -> None:
    text = "// one\ntype A { /* two\n three */ }\nobject a(A){} // four\n"
    program = ok(text)
    assert [c.text for c in program.comments] == ["// one", "/* two\n three */", "// four"]
    assert [(c.span.line, c.span.column) for c in program.comments] == [(1, 1), (2, 10), (4, 15)]


def test_comments_do_not_leak_between_parses() -> None:
    ok("// a comment\ntype A {}")
    assert ok("type B {}").comments == ()


def test_comment_only_and_empty_programs() -> None:
    assert ok("").items == ()
    assert ok("// nothing\n/* at all */").items == ()


def test_crlf_lines_and_comments() -> None:
    program = ok("type A {\r\n  property(bool) b; // c\r\n}\r\n/* x\r\ny */\r\nobject a(A){}\r\n")
    assert [c.text for c in program.comments] == ["// c", "/* x\ny */"]
    assert (program.items[1].span.line, program.items[1].span.column) == (6, 1)
    assert program.items[0].members[0].span.line == 2


# ---- reserved words and syntax errors ----


def test_reserved_words_are_not_names() -> None:
    assert errors("type pre {}") == [("E0001", 1, 6)]
    assert errors("object x(A){ where = True; }") == [("E0001", 1, 14)]
    for word in sorted(RESERVED):
        program, sink = parse(f"type A {{ property(bool) {word}; }}")
        assert program is None and sink.diagnostics[0].code == "E0001", word


def test_keyword_prefixed_names_are_names() -> None:
    (t,) = ok("type preheat { property(bool) posts; property(bool) Truest; }").items
    assert t.name == "preheat" and [m.name for m in t.members] == ["posts", "Truest"]


@pytest.mark.parametrize(
    "text, expected",
    [
        ("type A { property(bool) b }", [("E0001", 1, 27)]),
        ("type A {}\n}", [("E0001", 2, 1)]),
        ("object a(A){ b = 1; }", [("E0001", 1, 18)]),
        ("type A {", [("E0002", 1, 9)]),
        ("type A {\n  property(bool) b;\n\n  // trailing\n", [("E0002", 2, 20)]),
        ("type", [("E0002", 1, 5)]),
        ("type A {} @", [("E0003", 1, 11)]),
        ('import "x.abpl;\n', [("E0003", 1, 8)]),
        ("type A {}\n  /* open", [("E0004", 2, 3)]),
        ("group g(A)[100001]{}", [("E0005", 1, 12)]),
        ("group g(A)[100000]{}", []),
    ],
)
def test_syntax_errors_located(text: str, expected) -> None:
    program, sink = parse(text, "t.abpl")
    got = [(d.code, d.span.line, d.span.column) for d in sink.sorted()]
    assert got == expected
    assert (program is None) == bool(expected)


def test_syntax_error_help_lists_expected_tokens() -> None:
    _, sink = parse("type A { property(bool) b }")
    assert sink.diagnostics[0].help == "expected `;` or `=`"


def test_duplicate_pre_block_reported_by_parser() -> None:
    program, sink = parse("action a() { pre {} pre {} post {} }")
    assert program is not None
    assert [(d.code, d.span.column) for d in sink.diagnostics] == [("E0404", 21)]


# ---- recipes ----


def test_listing3_recipe() -> None:
    recipe, sink = parse_recipe_text(LISTING3, "r.abpl")
    assert recipe is not None and not sink.diagnostics
    assert len(recipe.steps) == 9
    first = recipe.steps[0]
    assert first.action == "pick_up_leg" and [str(a) for a in first.args] == ["robot[0]", "leg[1]"]
    assert (first.span.line, first.span.column) == (5, 1)
    last = recipe.steps[-1]
    assert [str(a) for a in last.args] == ["robot", "leg", "table_top"] and last.bindings == ()
    assert len(recipe.comments) == 4


def test_recipe_where_bindings() -> None:
    text = (
        "step flip_table(robot, leg, table_top) where leg[0] = leg[2], "
        "table_top.hole[0] = table_top.hole[3];\nstep noop();\n"
    )
    recipe, sink = parse_recipe_text(text)
    assert recipe is not None and not sink.diagnostics
    step, noop = recipe.steps
    assert [(str(b.symbol), str(b.member)) for b in step.bindings] == [
        ("leg[0]", "leg[2]"),
        ("table_top.hole[0]", "table_top.hole[3]"),
    ]
    assert step.bindings[1].span.column == 63
    assert noop.args == () and noop.bindings == ()


def test_recipe_and_program_entry_points_are_separate() -> None:
    recipe, sink = parse_recipe_text("type A {}")
    assert recipe is None and sink.diagnostics[0].code == "E0001"
    program, sink = parse("step a();")
    assert program is None and sink.diagnostics[0].code == "E0001"


def test_first_word_skips_comments() -> None:
    assert first_word(LISTING3) == "step"
    assert first_word(LISTING2) == "type"
    assert first_word("/* step */ // step\n") is None


# ---- the compiled-table cache ----


def test_parser_cache_round_trip(tmp_path: Path) -> None:
    first = Parser(cache_dir=tmp_path)
    cached = list(tmp_path.iterdir())
    assert len(cached) == 1 and cached[0].stat().st_size > 0
    second = Parser(cache_dir=tmp_path)  # loads the tables from the file
    for parser in (first, second):
        sink = DiagnosticSink()
        program = parser.parse_program(SourceFile("t.abpl", LISTING2), sink)
        assert program == ok(LISTING2) and len(program.comments) == 2


def test_parser_survives_a_damaged_cache(tmp_path: Path) -> None:
    Parser(cache_dir=tmp_path)
    (cache_file,) = tmp_path.iterdir()
    cache_file.write_bytes(b"not a pickle")
    parser = Parser(cache_dir=tmp_path)
    sink = DiagnosticSink()
    assert parser.parse_program(SourceFile("t.abpl", "type A {}"), sink) is not None


def test_parser_without_cache(monkeypatch) -> None:
    monkeypatch.setenv("ABPL_CACHE_DIR", "")
    sink = DiagnosticSink()
    assert Parser().parse_recipe(SourceFile("r", LISTING3), sink) is not None
