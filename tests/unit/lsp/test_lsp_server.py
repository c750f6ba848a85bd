"""The real server in a subprocess, driven through a pygls client: every feature on Listing 2
(and Listing 3, its recipe) and on the standard library."""

from __future__ import annotations

from pathlib import Path

from lsprotocol import types

from abpl.api import check_text
from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.fmt import format_program
from abpl.syntax.grammar_file import stdlib_dir
from abpl.syntax.parser import parse_program

LISTING2 = "listing2-lack-blueprint.abpl"
LISTING3 = "listing3-lack-recipe.abpl"


def pos(text: str, needle: str, nth: int = 0, offset: int = 0) -> tuple[int, int]:
    """0-based (line, character) of the nth occurrence of `needle` (plus `offset`)."""
    at = -1
    for _ in range(nth + 1):
        at = text.index(needle, at + 1)
    at += offset
    line = text.count("\n", 0, at)
    return line, at - (text.rfind("\n", 0, at) + 1)


def hover_text(editor, uri, line, col) -> str:
    h = editor.hover(uri, line, col)
    assert h is not None
    return h.contents.value


def test_listing2_diagnostics_match_abpl_check(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    assert editor.wait_diagnostics(uri) == []
    broken = text.replace("robot.arm.holding = leg;", "robt.arm.holding = leg;")
    editor.change(uri, broken)
    diags = editor.wait_diagnostics(uri)
    expected = check_text(broken, str(path), path.parent).diagnostics
    assert [(d.code, d.message.split("\n")[0]) for d in diags] == [
        (e.code, e.message) for e in expected
    ]
    (d,) = diags
    line, col = pos(broken, "robt.arm")
    assert d.code == "E0102" and d.severity == types.DiagnosticSeverity.Error
    assert (d.range.start.line, d.range.start.character) == (line, col)
    assert (d.range.end.line, d.range.end.character) == (line, col + 4)
    assert "help: did you mean `robot`?" in d.message
    editor.change(uri, text)
    assert editor.wait_diagnostics(uri) == []


def test_warnings_are_warnings(editor, tmp_path) -> None:
    path = tmp_path / "lamp.abpl"
    path.write_text("type Lamp { property(bool) on = False; }\nobject l(Lamp){}\n")
    uri = editor.open(path)
    diags = editor.wait_diagnostics(uri)
    assert [d.code for d in diags] == ["W0003"]
    assert diags[0].severity == types.DiagnosticSeverity.Warning


def test_hover_property_group_action_and_code(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    md = hover_text(editor, uri, *pos(text, "robot.arm.holding == None", offset=11))
    assert "`robot.arm.holding`: `Object`" in md and "default `None`" in md
    assert "property of `Robot.arm`" in md
    md = hover_text(editor, uri, *pos(text, "group leg(Leg)[4]", offset=7))
    assert "group leg(Leg)[4]" in md and "group of 4 `Leg`" in md
    md = hover_text(editor, uri, *pos(text, "upside_down = True", offset=2))
    assert "property(bool) upside_down = True" in md and "type `bool`" in md
    md = hover_text(editor, uri, *pos(text, "action flip_table", offset=8))
    assert "action flip_table(robot(Robot)[2], leg(Leg)[4], table_top(TableTop))" in md
    # a diagnostic code in a comment: its explanation, from docs/diagnostics.md
    editor.change(uri, text + "// see E0102\n")
    editor.wait_diagnostics(uri)
    md = hover_text(editor, uri, text.count("\n"), 8)
    assert md.startswith("**E0102**: undefined name") and "Fix" in md
    editor.change(uri, text)
    editor.wait_diagnostics(uri)


def test_hover_on_a_diagnostic_explains_its_code(editor, tmp_path) -> None:
    path = tmp_path / "bad.abpl"
    path.write_text("type A { property(B) x; }\n")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    md = hover_text(editor, uri, 0, 19)
    assert "**error[E0101]**: undefined type `B`" in md and "**E0101**: undefined type" in md


def test_definition_and_references_in_listing2(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    # a member through a parameter, a type in a parameter list, a top-level group
    loc = editor.definition(uri, *pos(text, "leg.hole.attached_to == None", offset=10))
    assert loc.uri == uri and loc.range.start.line == pos(text, "attached_to = None")[0]
    loc = editor.definition(uri, *pos(text, "table_top(TableTop))", offset=12))
    assert (loc.range.start.line, loc.range.start.character) == pos(text, "TableTop {")
    refs = editor.references(uri, *pos(text, "type Leg", offset=6))
    assert len(refs) == 1 + text.count("(Leg)")
    held = editor.references(uri, *pos(text, "holding = None;"), declaration=False)
    assert len(held) == text.count(".holding")


def test_completion_members_types_and_actions(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    # typing `robot.arm.` in a body: the text does not parse, completion still works
    line, col = pos(text, "robot.arm.holding = leg;")
    editor.edit(uri, line, col, line, col + len("robot.arm.holding = leg;"), "robot.arm.")
    editor.wait_diagnostics(uri)
    assert [i.label for i in editor.completion(uri, line, col + len("robot.arm."))] == ["holding"]
    editor.change(uri, text)
    editor.wait_diagnostics(uri)
    line, col = pos(text, "table_top.hole[0].attached_to == None", offset=len("table_top."))
    labels = {i.label for i in editor.completion(uri, line, col)}
    assert labels == {"hole", "upside_down"}
    # a type in a parameter list
    editor.change(uri, text + "action a(r(")
    editor.wait_diagnostics(uri)
    labels = {i.label for i in editor.completion(uri, text.count("\n"), len("action a(r("))}
    assert {"Robot", "Leg", "TableTop", "AttachmentSpot", "Object"} <= labels
    editor.change(uri, text)
    editor.wait_diagnostics(uri)


def test_recipe_checked_against_its_blueprint(editor, lack) -> None:
    from abpl.api import check_file
    from abpl.lift.reading import check_recipe_file

    blueprint = editor.open(lack / LISTING2)
    editor.wait_diagnostics(blueprint)
    recipe = lack / LISTING3
    text = recipe.read_text(encoding="utf-8")
    uri = editor.open(recipe)
    diags = editor.wait_diagnostics(uri)
    checked = check_file(lack / LISTING2)
    sink = checked.sink
    check_recipe_file(checked.model, str(recipe), sink)
    expected = [d for d in sink.sorted() if d.span and d.span.file == str(recipe)]
    assert [(d.code, d.range.start.line + 1) for d in diags] == [
        (e.code, e.span.line) for e in expected
    ]
    # hover and definition of a step's action go to the blueprint
    line, col = pos(text, "step flip_table", offset=6)
    loc = editor.definition(uri, line, col)
    assert loc.uri == blueprint
    assert "action flip_table(" in hover_text(editor, uri, line, col)
    # completion of action names after `step`
    editor.change(uri, text + "step ")
    editor.wait_diagnostics(uri)
    labels = [i.label for i in editor.completion(uri, text.count("\n"), 5)]
    assert labels == ["attach_leg_to_top", "flip_table", "pick_up_leg"]
    editor.change(uri, text)
    editor.wait_diagnostics(uri)


def test_outline_formatting_and_semantic_tokens(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    symbols = editor.symbols(uri)
    names = [s.name for s in symbols]
    assert names[:4] == ["Robot", "AttachmentSpot", "TableTop", "Leg"]
    table_top = symbols[2]
    assert [c.name for c in table_top.children] == ["hole", "upside_down"]
    flip = next(s for s in symbols if s.name == "flip_table")
    assert flip.kind == types.SymbolKind.Function
    assert [c.name for c in flip.children] == ["robot", "leg", "table_top"]
    # formatting: the same text as `abpl fmt`
    messy = text.replace("group leg(Leg)[4]{}", "group   leg( Leg )[4]{  }")
    editor.change(uri, messy)
    editor.wait_diagnostics(uri)
    (edit,) = editor.formatting(uri)
    tree = parse_program(SourceFile(str(path), messy), DiagnosticSink())
    assert edit.new_text == format_program(tree, messy)
    editor.change(uri, text)
    editor.wait_diagnostics(uri)
    # semantic tokens, decoded: the declaration `type Robot` is a type, a declaration
    data = editor.semantic_tokens(uri)
    assert len(data) % 5 == 0 and data
    decoded, line, start = [], 0, 0
    for i in range(0, len(data), 5):
        dl, ds, length, kind, mods = data[i : i + 5]
        line, start = line + dl, (start + ds if dl == 0 else ds)
        decoded.append((line, start, length, kind, mods))
    lines = text.split("\n")
    by_text = {(lines[ln][s : s + n], k, m) for ln, s, n, k, m in decoded}
    from abpl.lsp.tokens import TOKEN_TYPES

    assert ("Robot", TOKEN_TYPES.index("type"), 1) in by_text
    assert ("holding", TOKEN_TYPES.index("property"), 0) in by_text
    assert ("flip_table", TOKEN_TYPES.index("function"), 1) in by_text


def test_rename_a_declaration_and_its_uses(editor, lack, tmp_path) -> None:
    path = tmp_path / LISTING2
    text = (lack / LISTING2).read_text(encoding="utf-8")
    path.write_text(text)
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    line, col = pos(text, "robot.arm.holding == None", offset=11)
    rng = editor.prepare_rename(uri, line, col)
    assert (rng.start.character, rng.end.character) == (col - 1, col - 1 + len("holding"))
    edit = editor.rename(uri, line, col, "grip")
    edits = sorted(edit.changes[uri], key=lambda e: (e.range.start.line, e.range.start.character))
    assert len(edits) == 1 + text.count(".holding")
    lines = text.split("\n")
    for e in reversed(edits):  # apply them, as the editor would
        ln = lines[e.range.start.line]
        lines[e.range.start.line] = (
            ln[: e.range.start.character] + e.new_text + ln[e.range.end.character :]
        )
    renamed = "\n".join(lines)
    assert "holding" not in renamed
    assert check_text(renamed, str(path), path.parent).ok
    for bad in ("type", "2x"):
        try:
            editor.rename(uri, line, col, bad)
        except Exception as err:  # noqa: BLE001 - the server answers an error
            assert "name" in str(err) or "reserved" in str(err)
        else:
            raise AssertionError(f"renaming to {bad!r} was accepted")


def test_standard_library_navigation(editor, tmp_path) -> None:
    program = (
        "import assembly;\n"
        "type Leg : Insert {}\n"
        "type Top : Base { group hole(Hole)[2]{} }\n"
        "object top(Top){}\n"
        "group leg(Leg)[2]{}\n"
        "object porter(DeliveryRobot){}\n"
        "goal held() { leg[0].held; leg[1].end.attached_to == top.hole[0]; }\n"
    )
    path = tmp_path / "stool.abpl"
    path.write_text(program)
    uri = editor.open(path)
    diags = editor.wait_diagnostics(uri)
    assert all(d.severity == types.DiagnosticSeverity.Warning for d in diags)
    lib = stdlib_dir() / "assembly.abpl"
    lib_text = lib.read_text(encoding="utf-8")
    lib_uri = lib.resolve().as_uri()
    # the import target
    loc = editor.definition(uri, 0, 9)
    assert Path(types_uri_path(loc.uri)).resolve() == lib.resolve()
    assert "standard library" in hover_text(editor, uri, 0, 9)
    # a member found through inheritance: Leg -> Insert.end, in the standard library
    line, col = pos(program, "leg[1].end", offset=8)
    loc = editor.definition(uri, line, col)
    assert Path(types_uri_path(loc.uri)).resolve() == lib.resolve()
    assert loc.range.start.line == pos(lib_text, "object end(Screw)")[0]
    # the doc comment of a standard-library property
    line, col = pos(program, "attached_to == top", offset=3)
    md = hover_text(editor, uri, line, col)
    assert "the spot this one is joined to" in md and "property of `AttachmentSpot`" in md
    # completion of inherited members after `.`
    editor.change(uri, program + "goal g() { porter.")
    editor.wait_diagnostics(uri)
    labels = {
        i.label for i in editor.completion(uri, program.count("\n"), len("goal g() { porter."))
    }
    assert labels == {"arm"}
    editor.change(uri, program)
    editor.wait_diagnostics(uri)
    # a standard-library declaration cannot be renamed from a program
    try:
        editor.rename(uri, line, col, "joined")
    except Exception as err:  # noqa: BLE001
        assert "standard library" in str(err)
    else:
        raise AssertionError("a standard-library member was renamed")
    # the standard library itself, opened in the editor
    lib_doc = editor.open(lib, lib_text)
    assert editor.wait_diagnostics(lib_doc) is not None
    line, col = pos(lib_text, "type Insert : Part", offset=15)
    loc = editor.definition(lib_doc, line, col)
    assert (loc.range.start.line, loc.range.start.character) == pos(lib_text, "Part {\n")
    assert lib_uri.endswith("assembly.abpl")
    names = [s.name for s in editor.symbols(lib_doc)]
    assert {"AttachmentSpot", "Insert", "pick_up", "place", "screw"} <= set(names)


def types_uri_path(uri: str) -> str:
    from pygls.uris import to_fs_path

    return to_fs_path(uri)


def test_bad_requests_are_answered_and_the_server_keeps_serving(editor, tmp_path) -> None:
    path = tmp_path / "half.abpl"
    uri = editor.open(path, "type A { property(")
    editor.wait_diagnostics(uri)
    assert editor.hover(uri, 40, 3) is None  # past the end
    assert editor.definition(uri, 0, 200) is None
    assert editor.symbols(uri) == []
    assert editor.formatting(uri) is None
    ghost = (tmp_path / "never-opened.abpl").as_uri()
    ghost_hover = editor.hover(ghost, 0, 0)  # read as an empty program: no goal
    assert ghost_hover is not None and "W0003" in ghost_hover.contents.value
    assert editor.completion(uri, 0, len("type A { property(")) != []
    assert editor.alive


def test_rename_an_action_reaches_the_recipes_on_it(editor, lack, tmp_path) -> None:
    import shutil

    for name in (LISTING2, LISTING3):
        shutil.copy(lack / name, tmp_path / name)
    text = (tmp_path / LISTING2).read_text(encoding="utf-8")
    recipe_text = (tmp_path / LISTING3).read_text(encoding="utf-8")
    blueprint = editor.open(tmp_path / LISTING2)
    editor.wait_diagnostics(blueprint)
    recipe = editor.open(tmp_path / LISTING3)
    editor.wait_diagnostics(recipe)
    edit = editor.rename(blueprint, *pos(text, "action pick_up_leg", offset=8), "fetch_leg")
    assert len(edit.changes[blueprint]) == 1
    assert len(edit.changes[recipe]) == recipe_text.count("step pick_up_leg")
    refs = editor.references(recipe, *pos(recipe_text, "step flip_table", offset=6))
    assert {r.uri for r in refs} == {blueprint, recipe}


def test_positions_are_in_utf16_code_units(editor, tmp_path) -> None:
    text = "/* 😀 é */ object x(Missing){}\n"
    uri = editor.open(tmp_path / "emoji.abpl", text)
    (d, *_) = [d for d in editor.wait_diagnostics(uri) if d.code == "E0101"]
    start = text.index("Missing")
    assert d.range.start.character == start + 1  # the emoji is two UTF-16 code units
    assert d.range.end.character == start + 1 + len("Missing")
    h = editor.hover(uri, 0, start + 1 + 2)
    assert h is not None and "undefined type `Missing`" in h.contents.value


def test_rename_refuses_a_name_already_declared(editor, lack) -> None:
    path = lack / LISTING2
    text = path.read_text(encoding="utf-8")
    uri = editor.open(path)
    editor.wait_diagnostics(uri)
    for needle, offset, taken in (
        ("type Leg", 6, "Robot"),
        ("upside_down = True", 0, "hole"),
        ("group leg(Leg)[4]", 7, "robot"),
        ("action flip_table", 8, "pick_up_leg"),
    ):
        try:
            editor.rename(uri, *pos(text, needle, offset=offset), taken)
        except Exception as err:  # noqa: BLE001 - the server answers an error
            assert "already declared" in str(err), needle
        else:
            raise AssertionError(f"renaming {needle!r} to {taken!r} was accepted")
