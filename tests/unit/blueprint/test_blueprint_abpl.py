"""The ABPL blueprint on the standard library: the Lack kit gives examples/abpl/lack_assembly.abpl,
every kit's blueprint passes `abpl check`, replays its witness recipe and solves."""

from __future__ import annotations

import os
import subprocess
import sys
from functools import cache
from pathlib import Path

import pytest

from abpl.api import CheckResult, check_text
from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.fmt import format_program
from abpl.lift.reading import check_recipe
from abpl.pipeline import solve_text
from abpl.syntax.parser import parse_program
from ikeabot.blueprint import build_blueprint, generate_abpl, poses_document, witness_recipe
from ikeabot.blueprint.generate import generate
from ikeabot.blueprint.robots import RobotDecl
from ikeabot.blueprint.structure import STDLIB_ACTIONS, STDLIB_TYPES, part_symbols
from ikeabot.kit import load_kit
from ikeabot.preplan import Assembly, preplan

ROOT = Path(__file__).resolve().parents[3]
LACK = ROOT / "examples" / "kits" / "lack" / "lack.yaml"
EXAMPLES = ROOT / "examples" / "kits"
STOOL = EXAMPLES / "stool" / "stool.yaml"
KITS = [LACK, *sorted(EXAMPLES.glob("*/*.yaml"))]
REFERENCE = ROOT / "examples" / "abpl" / "lack_assembly.abpl"
LIBRARY = ROOT / "stdlib" / "assembly.abpl"


@cache
def assemble(path: Path) -> Assembly:
    assembly = preplan(load_kit(path)).assembly
    assert assembly is not None
    return assembly


def code_lines(text: str) -> list[str]:
    """The lines of an ABPL text, comments left out."""
    return [line for line in text.splitlines() if not line.startswith("//")]


def checked(text: str, name: str = "blueprint.abpl") -> CheckResult:
    return check_text(text, name, ROOT)


def test_lack_blueprint_is_the_reference_blueprint() -> None:
    """examples/abpl/lack_assembly.abpl, which the demo runs, line for line."""
    text = generate_abpl(assemble(LACK))
    assert text.startswith("// Blueprint of lack.yaml")
    assert code_lines(text) == code_lines(REFERENCE.read_text())


def test_lack_witness_recipe_replays_in_19_steps_ending_with_the_flip() -> None:
    assembly = assemble(LACK)
    steps = witness_recipe(assembly).splitlines()
    assert len(steps) == 19
    assert steps[:3] == [
        "step pick_up(deliverer, leg[0]);",
        "step hand_off(deliverer, assembler, leg[0]);",
        "step place(assembler, leg[0], table_top.hole[0]);",
    ]
    assert steps[12:14] == ["step take_tool(assembler);", "step screw(assembler, leg[0]);"]
    assert steps[-2] == "step dock_tool(assembler);"
    assert steps[-1].startswith("step flip_table(robot, leg, table_top) where robot[0] = deliverer")


def test_the_library_names_are_those_of_stdlib() -> None:
    """The names the generator avoids and relies on are those stdlib/assembly.abpl declares."""
    result = checked("import assembly;\n")
    assert result.ok, result.diagnostics
    assert set(result.model.actions) == set(STDLIB_ACTIONS)
    named = {name for name, info in result.model.types.items() if not info.anonymous}
    assert named - {"Object", "bool"} == set(STDLIB_TYPES)


def test_part_kinds_and_spots_of_the_stool() -> None:
    """Legs placed by one join are Inserts (the upper legs keep a hole for the lower top's
    dowels); the lower top, placed on four legs at once, is a plain Part. Its leg holes take
    pendant legs and form a group; its dowel holes and the top's holes, each on a particular
    leg, do not."""
    symbols = part_symbols(assemble(STOOL))
    kinds = {name: (sym.type_name, sym.parent, sym.end) for name, sym in symbols.items()}
    assert kinds == {
        "table_top": ("TableTop", "Base", None),
        "lower_top": ("LowerTop", "Part", None),
        "upper_leg": ("UpperLeg", "Insert", 0),
        "lower_leg": ("LowerLeg", "Insert", 0),
    }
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
    assert slots["upper_leg"] == [("hole", (1,), False)]
    assert slots["lower_leg"] == []
    assert symbols["lower_top"].ends == (0, 1, 2, 3)


def test_a_part_on_several_joins_gets_its_own_actions() -> None:
    blueprint = build_blueprint(assemble(STOOL))
    names = [action.name for action in blueprint.actions]
    # Too heavy for one arm (0.95 kg in simulation): two robots carry it onto the upper legs
    # and push its dowels home (tests/unit/blueprint/test_team_carry.py).
    assert names == ["carry_lower_top_on_upper_leg", "flip_table"]
    place = blueprint.action("carry_lower_top_on_upper_leg")
    assert [(p.name, p.type, p.count) for p in place.params] == [
        ("robot", "Robot", 2),
        ("lower_top", "LowerTop", None),
        ("upper_leg", "UpperLeg", 4),
    ]
    flip = [c.text() for c in blueprint.action("flip_table").pre]
    assert "upper_leg[0].end.attached_to == table_top.hole_0;" in flip
    assert "lower_leg[3].end.attached_to == lower_top.lower_leg_hole[3];" in flip
    assert "lower_top.fastened;" in flip and "table_top.upside_down;" in flip


def test_robots_are_a_parameter() -> None:
    robots = (
        RobotDecl("deliverer", "DeliveryRobot"),
        RobotDecl("assembler", "AssemblyRobot"),
        RobotDecl("assembler_2", "AssemblyRobot"),
    )
    lines = generate_abpl(assemble(LACK), robots=robots).splitlines()
    assert lines.index("object assembler(AssemblyRobot){}") + 1 == lines.index(
        "object assembler_2(AssemblyRobot){}"
    )
    with pytest.raises(ValueError, match="also a part of the kit"):
        build_blueprint(assemble(LACK), robots=(*robots, RobotDecl("leg", "DeliveryRobot")))
    with pytest.raises(ValueError, match="need a DeliveryRobot"):
        build_blueprint(assemble(LACK), robots=robots[1:])


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_blueprint_is_deterministic(kit: Path) -> None:
    assert generate_abpl(assemble(kit)) == generate_abpl(assemble(kit))


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_blueprint_checks_formats_and_replays_its_witness(kit: Path) -> None:
    assembly = assemble(kit)
    text = generate_abpl(assembly)
    assert text.splitlines()[2] == "import assembly;"
    result = checked(text)
    assert result.ok, result.diagnostics
    # Only the library may warn: its `screw` is useless to a kit without Inserts.
    for diagnostic in result.diagnostics:
        assert diagnostic.code == "W0002" and diagnostic.span.file.endswith("assembly.abpl")
    sink = DiagnosticSink()
    tree = parse_program(SourceFile("blueprint.abpl", text), sink)
    assert tree is not None and format_program(tree, text) == text
    assert check_recipe(result.model, witness_recipe(assembly), "witness", sink), [
        d.message for d in sink.diagnostics
    ]


def test_a_wrong_recipe_is_refused() -> None:
    """Guard for the test above: the replay does check the goal (the flip is left out)."""
    assembly = assemble(LACK)
    result = checked(generate_abpl(assembly))
    recipe = "".join(line + "\n" for line in witness_recipe(assembly).splitlines()[:-1])
    sink = DiagnosticSink()
    assert not check_recipe(result.model, recipe, "witness", sink)
    assert any("without reaching the goals" in d.message for d in sink.diagnostics)


def test_abpl_check_accepts_the_lack_blueprint(tmp_path: Path) -> None:
    """The command line, as a user runs it, with the witness recipe."""
    assembly = assemble(LACK)
    (tmp_path / "blueprint.abpl").write_text(generate_abpl(assembly))
    (tmp_path / "witness.abpl").write_text(witness_recipe(assembly))
    result = subprocess.run(
        [sys.executable, "-m", "abpl", "check", "blueprint.abpl", "--recipe", "witness.abpl"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        env={**os.environ, "PYTHONPATH": str(ROOT)},
        timeout=120,
    )
    assert result.returncode == 0, result.stderr


def test_lack_solves_optimally_in_19_steps_with_the_flip_last() -> None:
    solution = solve_text(generate_abpl(assemble(LACK)), "blueprint.abpl", ROOT, optimal=True)
    assert solution.status == "solved-optimally" and solution.replayed
    actions = [step.action for step in solution.steps]
    assert len(actions) == 19 and actions[-1] == "flip_table"
    # Every library action but press_fit and carry_place: the Lack's legs are screwed, not
    # dowelled, and light enough for one arm.
    light = {*STDLIB_ACTIONS, "flip_table"} - {"press_fit", "carry_place"}
    assert sorted(set(actions)) == sorted(light)
    # It minimises the robots' summed time in the paper's durations: four legs fetched (20 s),
    # handed over (6 s), placed (13 s) and screwed (45 s), the flip (50 s), the tool taken and
    # docked (1 each: the paper gives them no time).
    assert solution.plan_cost == 4 * (20 + 6 + 13 + 45) + 50 + 1 + 1


def test_blueprint_actions_cost_their_kinds_duration() -> None:
    generated = generate(assemble(STOOL))
    costs = {a.name: a.cost for a in generated.model.actions}
    seconds = {"team": 50, "place_joins": 13, "screw": 45, "press_fit": 1, "carry_place": 50}
    assert costs and all(costs[name] == seconds[generated.kinds[name]] for name in costs)


# Satisficing: a plan is validated (replayed) but may take detours, so only a lower bound on
# its length: each moved part fetched, handed over, placed and fastened (a part two robots
# carry: one carry, its dowels seated as it is set down), the tool taken and docked when
# something is screwed (dowels are pressed by hand), the flip. (The stool's
# optimal plan takes seconds to prove; these take <1 s.)
@pytest.mark.parametrize(
    ("kit", "moved", "tool", "last"),
    [
        (EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml", 3, False, "flip_seat"),
        (STOOL, 9, True, "flip_table"),
        (EXAMPLES / "bench" / "bench.yaml", 3, True, "flip_seat"),
        (EXAMPLES / "bookshelf" / "bookshelf.yaml", 4, False, "carry_side_panel_on_shelf"),
        (EXAMPLES / "cube_shelf" / "cube_shelf.yaml", 3, True, "screw_side"),
    ],
    ids=lambda v: v.stem if isinstance(v, Path) else str(v),
)
def test_blueprint_solves(kit: Path, moved: int, tool: bool, last: str) -> None:
    solution = solve_text(generate_abpl(assemble(kit)), "blueprint.abpl", ROOT, timeout=60)
    assert solution.status in ("solved", "solved-optimally") and solution.replayed
    actions = [step.action for step in solution.steps]
    carried = len({a for a in actions if a.startswith("carry_")})
    flips = last.startswith("flip_")
    assert len(actions) >= 4 * (moved - carried) + carried + flips + 2 * tool
    assert ("take_tool" in actions) == tool
    assert actions[-1] == last


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_poses_name_the_blueprint_objects_and_spots(kit: Path) -> None:
    """poses.json's parts are ABPL objects; each join end names its ABPL spot, a Hole on the
    part placed earlier and the Insert's end (or a Hole) on the part it placed."""
    assembly = assemble(kit)
    model = checked(generate_abpl(assembly)).model
    types = {inst.path: inst.type for inst in model.all_instances()}
    poses = poses_document(assembly)
    assert set(poses["parts"]) <= set(types)
    spots = []
    for join in poses["joins"]:
        a, b = join["a"], join["b"]
        assert types[a["spot"]].name == "Hole" and a["spot"].startswith(f"{a['part']}.")
        assert types[b["spot"]].name in ("Hole", "Screw") and b["spot"].startswith(f"{b['part']}.")
        spots += [a["spot"], b["spot"]]
    assert len(spots) == len(set(spots))
