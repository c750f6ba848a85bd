"""The ABPL blueprint: Listing 2 for the Lack kit, checked by `abpl`, solved by its witness."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

from ikeabot.blueprint import build_blueprint, generate_abpl, witness_recipe
from ikeabot.blueprint.structure import part_symbols
from ikeabot.kit import load_kit
from ikeabot.preplan import Assembly, preplan

ROOT = Path(__file__).resolve().parents[3]
LACK = ROOT.parent / "shared" / "kits" / "lack" / "lack.yaml"
EXAMPLES = ROOT / "examples" / "kits"
KITS = [LACK, *sorted(EXAMPLES.glob("*/*.yaml"))]
HAS_ABPL = importlib.util.find_spec("abpl") is not None
HAS_RECIPES = HAS_ABPL and importlib.util.find_spec("abpl.interp") is not None
HAS_SOLVE = HAS_ABPL and importlib.util.find_spec("abpl.solve") is not None


def assemble(path: Path) -> Assembly:
    assembly = preplan(load_kit(path)).assembly
    assert assembly is not None
    return assembly


def block(text: str, header: str) -> list[str]:
    """The lines inside the `{ ... }` block that starts with `header`."""
    lines = text.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith(header))
    end = next(k for k in range(start, len(lines)) if lines[k] == "}")
    return [line.strip() for line in lines[start + 1 : end]]


def test_lack_blueprint_is_listing_2() -> None:
    text = generate_abpl(assemble(LACK))
    assert block(text, "type Robot {") == ["object arm {", "property(Object) holding = None;", "}"]
    assert block(text, "type AttachmentSpot {") == ["property(Object) attached_to = None;"]
    assert block(text, "type TableTop {") == [
        "group hole(AttachmentSpot)[4]{}",
        "property(bool) upside_down = True;",
    ]
    assert block(text, "type Leg {") == ["object hole(AttachmentSpot){}"]
    for line in ("object table_top(TableTop){}", "group leg(Leg)[4]{}", "group robot(Robot)[2]{}"):
        assert line in text.splitlines()
    assert block(text, "action pick_up_leg(robot(Robot), leg(Leg)) {") == [
        "pre {",
        "robot.arm.holding == None;",
        "leg.hole.attached_to == None;",
        "}",
        "post {",
        "robot.arm.holding = leg;",
        "}",
    ]
    assert block(
        text, "action attach_leg_to_table_top(robot(Robot), leg(Leg), table_top(TableTop)) {"
    ) == [
        "pre {",
        "robot.arm.holding == leg;",
        "table_top.hole[0].attached_to == None;",
        "leg.hole.attached_to == None;",  # implied by the pick-up; tells the compiler
        "}",
        "post {",
        "robot.arm.holding = None;",
        "table_top.hole[0].attached_to = leg.hole;",
        "leg.hole.attached_to = table_top.hole[0];",
        "}",
    ]
    flip = block(text, "action flip_table_top(robot(Robot)[2], table_top(TableTop), leg(Leg)[4]) {")
    joins = [
        re.fullmatch(r"leg\[(\d)\]\.hole\.attached_to == table_top\.hole\[(\d)\];", line)
        for line in flip
    ]
    pairs = [(m.group(1), m.group(2)) for m in joins if m]
    # Four distinct legs on four distinct holes, as Listing 2's flip_table requires.
    assert len(pairs) == 4 and len({a for a, _ in pairs}) == 4 and len({b for _, b in pairs}) == 4
    assert "table_top.upside_down == True;" in flip and "table_top.upside_down = False;" in flip
    assert block(text, "goal assembly(table_top(TableTop)) {") == [
        "table_top.upside_down == False;"
    ]


def test_lack_witness_recipe_is_nine_steps_ending_with_the_flip() -> None:
    steps = witness_recipe(assemble(LACK)).splitlines()
    assert len(steps) == 9
    assert [s.split("(")[0] for s in steps[:2]] == [
        "step pick_up_leg",
        "step attach_leg_to_table_top",
    ]
    assert steps[-1].startswith("step flip_table_top(robot, table_top, leg)")


def test_hole_groups_only_where_members_are_interchangeable() -> None:
    """The lower top's leg holes take pendant legs and form a group; its dowel holes, each
    under a particular upper leg, and the top's holes, each on a particular leg, do not."""
    symbols = part_symbols(assemble(EXAMPLES / "stool" / "stool.yaml"))
    slots = {
        name: [(s.member, s.holes, s.grouped) for s in sym.slots] for name, sym in symbols.items()
    }
    assert slots["lower_top"] == [
        ("hole_0", (0,), False),
        ("hole_1", (1,), False),
        ("hole_2", (2,), False),
        ("hole_3", (3,), False),
        ("lower_leg_hole", (4, 5, 6, 7), True),
    ]
    assert slots["table_top"] == [(f"hole_{k}", (k,), False) for k in range(4)]
    assert slots["upper_leg"] == [("hole_0", (0,), False), ("hole_1", (1,), False)]
    assert slots["lower_leg"] == [("hole", (0,), False)]
    assert symbols["upper_leg"].type_name == "UpperLeg"


def test_prelude_can_come_from_the_standard_library() -> None:
    assembly = assemble(LACK)
    own = build_blueprint(assembly)
    imported = build_blueprint(assembly, import_assembly=True)
    assert [t.name for t in own.types][:2] == ["Robot", "AttachmentSpot"]
    assert imported.imports == ("assembly",) and [t.name for t in imported.types] == [
        "TableTop",
        "Leg",
    ]
    assert imported.actions == own.actions
    assert generate_abpl(assembly, import_assembly=True).splitlines()[2] == "import assembly;"


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_blueprint_is_deterministic(kit: Path) -> None:
    assert generate_abpl(assemble(kit)) == generate_abpl(assemble(kit))


def abpl(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "abpl", *args], capture_output=True, text=True, cwd=ROOT, timeout=120
    )


@pytest.mark.skipif(not HAS_ABPL, reason="the abpl package is not available")
@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_blueprint_passes_abpl_check(tmp_path: Path, kit: Path) -> None:
    blueprint = tmp_path / "blueprint.abpl"
    assembly = assemble(kit)
    blueprint.write_text(generate_abpl(assembly))
    args = ["check", str(blueprint)]
    if HAS_RECIPES:  # the witness recipe must replay to the goal
        recipe = tmp_path / "witness.abpl"
        recipe.write_text(witness_recipe(assembly))
        args += ["--recipe", str(recipe)]
    result = abpl(*args)
    assert result.returncode == 0, result.stderr
    assert abpl("fmt", "--check", str(blueprint)).returncode == 0


@pytest.mark.skipif(not HAS_RECIPES, reason="abpl cannot replay recipes yet")
def test_a_wrong_recipe_is_refused(tmp_path: Path) -> None:
    """Guard for the test above: the replay does check preconditions and the goal."""
    blueprint = tmp_path / "blueprint.abpl"
    assembly = assemble(LACK)
    blueprint.write_text(generate_abpl(assembly))
    recipe = tmp_path / "witness.abpl"
    recipe.write_text("".join(line + "\n" for line in witness_recipe(assembly).splitlines()[:-1]))
    result = abpl("check", str(blueprint), "--recipe", str(recipe))
    assert result.returncode == 1 and "without reaching the goals" in result.stderr


@pytest.mark.skipif(not HAS_SOLVE, reason="abpl cannot solve yet")
@pytest.mark.parametrize(
    ("kit", "length", "last"),
    [(LACK, 9, "flip_table_top"), (EXAMPLES / "stool" / "stool.yaml", 19, "flip_table_top")],
    ids=["lack", "stool"],
)
def test_blueprint_solves(tmp_path: Path, kit: Path, length: int, last: str) -> None:
    import json

    blueprint = tmp_path / "blueprint.abpl"
    blueprint.write_text(generate_abpl(assemble(kit)))
    result = abpl("solve", str(blueprint), "--json", "--timeout", "60")
    if result.returncode != 0 and "invalid choice: 'solve'" in result.stderr:
        pytest.skip("abpl has no solve command yet")
    assert result.returncode == 0, result.stderr
    answer = json.loads(result.stdout)
    # Each part picked up and attached once, then the flip: the shortest plan. (The Lack's is
    # Listing 3's 9 steps; a satisficing planner may take detours on bigger kits.)
    assert answer["status"] == "solved" and answer["plan_length"] >= length
    assert kit != LACK or answer["plan_length"] == length
    assert answer["steps"][-1]["action"] == last
