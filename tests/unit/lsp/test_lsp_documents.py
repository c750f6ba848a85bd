"""The server's state without the protocol: what a change re-checks, recipes and their
blueprints, imports confined to the program's folder, and the index of a broken program."""

from __future__ import annotations

import shutil

from reference_material import shared_file

from abpl.lsp.completion import complete
from abpl.lsp.documents import Documents
from abpl.syntax import parser


def lack_folder(tmp_path):
    for name in ("listing2-lack-blueprint.abpl", "listing3-lack-recipe.abpl"):
        shutil.copy(shared_file("paper", name), tmp_path / name)
    return tmp_path / "listing2-lack-blueprint.abpl", tmp_path / "listing3-lack-recipe.abpl"


def test_a_change_rechecks_only_what_depends_on_it(tmp_path) -> None:
    blueprint, recipe = lack_folder(tmp_path)
    docs = Documents()
    (first,) = docs.update(str(blueprint), blueprint.read_text())
    assert first.kind == "program" and first.model is not None
    (r,) = docs.update(str(recipe), recipe.read_text())
    assert r.kind == "recipe" and r.blueprint == str(blueprint)
    # a change to the recipe re-checks the recipe alone
    again = docs.update(str(recipe), recipe.read_text() + "\n")
    assert [a.filename for a in again] == [str(recipe)]
    # a change to the blueprint re-checks it and the recipe checked against it
    again = docs.update(str(blueprint), blueprint.read_text() + "\n")
    assert [a.filename for a in again] == [str(blueprint), str(recipe)]
    # the parse tables were built once for the process
    assert len(parser._default) == 1


def test_recipe_blueprint_named_in_a_comment(tmp_path) -> None:
    blueprint, recipe = lack_folder(tmp_path)
    other = tmp_path / "other.abpl"
    other.write_text("type A {}\n")
    docs = Documents()
    text = f"// blueprint: {blueprint.name}\n" + recipe.read_text()
    (r,) = docs.update(str(tmp_path / "mine.abpl"), text)
    assert r.blueprint == str(blueprint)
    assert [d.code for d in r.diagnostics] == ["E0704"]


def test_imports_outside_the_folder_are_reported(tmp_path) -> None:
    outside = tmp_path / "outside.abpl"
    outside.write_text("type Far {}\n")
    folder = tmp_path / "prog"
    folder.mkdir()
    program = folder / "p.abpl"
    text = 'import "../outside.abpl";\nobject f(Far){}\ngoal g() {}\n'
    docs = Documents()
    (a,) = docs.update(str(program), text)
    (diag,) = [d for d in a.diagnostics if d.code == "E0608"]
    assert "outside the folders imports may read" in diag.message and diag.span.line == 1
    assert not any(d.span.file.endswith("outside.abpl") for d in a.diagnostics)  # never read


def test_completion_uses_the_last_index_that_parsed(tmp_path) -> None:
    blueprint, _ = lack_folder(tmp_path)
    text = blueprint.read_text()
    docs = Documents()
    docs.update(str(blueprint), text)
    broken = text.replace("robot.arm.holding = leg;", "robot.arm.")
    (a,) = docs.update(str(blueprint), broken)
    assert a.index is None and any(d.code == "E0001" for d in a.diagnostics)
    line = broken[: broken.index("robot.arm.\n")].count("\n") + 1
    items = complete(docs.index_for(str(blueprint)), str(blueprint), line, "    robot.arm.", False)
    assert [i.label for i in items] == ["holding"]


def test_recipe_named_by_front_matter_or_extension(tmp_path) -> None:
    blueprint, recipe = lack_folder(tmp_path)
    (tmp_path / "other.abpl").write_text("type A {}\n")  # two programs: no guessing
    docs = Documents()
    text = f"//! program: {blueprint.name}\n" + recipe.read_text()
    (r,) = docs.update(str(tmp_path / "case.abpl"), text)
    assert r.kind == "recipe" and r.blueprint == str(blueprint)
    # an empty `.recipe` file is a recipe (that reaches no goal), not an empty program
    (e,) = docs.update(str(tmp_path / "empty.recipe"), f"//! program: {blueprint.name}\n")
    assert e.kind == "recipe" and [d.code for d in e.diagnostics] == ["E0705"]
