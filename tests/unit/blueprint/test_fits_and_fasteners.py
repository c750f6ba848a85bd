"""Place is held to the holes the blueprint joins (fits), dowels are pressed, not screwed, and
a fastener's kind comes from the kit's `attach_kinds:` or else from its name."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest

from abpl.api import check_text
from abpl.diagnostics import DiagnosticSink
from abpl.lift.reading import check_recipe
from ikeabot.blueprint.fasteners import fastener_kind
from ikeabot.blueprint.generate import generate, generate_abpl, witness_recipe
from ikeabot.kit import KitError, load_kit
from ikeabot.preplan import Assembly, preplan

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "kits"
STOOL = EXAMPLES / "stool" / "stool.yaml"
THREE_LEG = EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml"


@cache
def assemble(path: Path) -> Assembly:
    assembly = preplan(load_kit(path)).assembly
    assert assembly is not None
    return assembly


def replays(kit: Path, edit) -> tuple[bool, list[str]]:
    """Whether the witness recipe, with `edit` applied to its lines, replays to the goal."""
    assembly = assemble(kit)
    result = check_text(generate_abpl(assembly), "blueprint.abpl", ROOT)
    assert result.ok, result.diagnostics
    lines = edit(witness_recipe(assembly).splitlines())
    sink = DiagnosticSink()
    ok = check_recipe(result.model, "".join(line + "\n" for line in lines), "witness", sink)
    return bool(ok), [d.message for d in sink.diagnostics]


def test_the_witness_recipes_replay_unchanged() -> None:
    for kit in (STOOL, THREE_LEG):
        ok, messages = replays(kit, lambda lines: lines)
        assert ok, messages


def test_an_insert_is_not_placed_in_a_hole_of_another_fit() -> None:
    """The stool's lower legs take the lower top's screw holes; its dowel holes (which the
    upper legs' dowels go into) are of no fit of theirs, so `place` refuses them there."""

    def misplace(lines: list[str]) -> list[str]:
        return [
            line.replace("lower_top.lower_leg_hole[0]", "lower_top.hole_0")
            if line.startswith("step place(assembler, lower_leg[0]")
            else line
            for line in lines
        ]

    ok, messages = replays(STOOL, misplace)
    assert not ok
    assert any("place" in m for m in messages), messages


def test_dowelled_legs_are_pressed_and_cannot_be_screwed() -> None:
    text = generate_abpl(assemble(THREE_LEG))
    assert "end.press = True;" in text and "object leg_fit(Fit){}" in text
    steps = witness_recipe(assemble(THREE_LEG)).splitlines()
    assert "step press_fit(assembler, leg[0]);" in steps
    assert not any("take_tool" in s or "screw" in s for s in steps)

    def screwed(lines: list[str]) -> list[str]:
        out = []
        for line in lines:
            if line.startswith("step press_fit("):
                out += ["step take_tool(assembler);", line.replace("press_fit", "screw")]
                out.append("step dock_tool(assembler);")
            else:
                out.append(line)
        return out

    ok, _messages = replays(THREE_LEG, screwed)
    assert not ok


def test_action_kinds_name_the_skills() -> None:
    stool = generate(assemble(STOOL)).kinds
    # the lower top is carried by two robots, who push its dowels home as they set it down
    assert stool["carry_lower_top_on_upper_leg"] == "carry_place"
    assert "press_fit_lower_top" not in stool
    assert stool["press_fit"] == "press_fit" and stool["pick_up"] == "pick_up"
    cube = generate(assemble(EXAMPLES / "cube_shelf" / "cube_shelf.yaml"))
    # Dowels and cam bolts: the panels (beyond one wrist standing) are carried by two robots,
    # who seat the dowels as they set them down; then the bolts are turned.
    assert "press_fit_panel" not in cube.kinds
    assert cube.kinds["carry_panel_on_side_at_hole_0_hole_1"] == "carry_place"
    screw_panel = cube.model.action("screw_panel")
    assert "part.pressed;" in [c.text() for c in screw_panel.pre]


def _kit_with(tmp_path: Path, extra: str) -> Path:
    src = EXAMPLES / "three_leg_stool"
    for f in src.iterdir():
        (tmp_path / f.name).write_bytes(f.read_bytes())
    path = tmp_path / "three_leg_stool.yaml"
    path.write_text(path.read_text(encoding="utf-8") + extra, encoding="utf-8")
    return path


def test_the_kit_may_name_a_fasteners_kind(tmp_path: Path) -> None:
    kit = load_kit(_kit_with(tmp_path, "attach_kinds: {dowel: screw}\n"))
    assert fastener_kind(kit, "dowel") == "screw"
    assert fastener_kind(load_kit(THREE_LEG), "dowel") == "press_fit"
    assert fastener_kind(kit, "wood_screw") == "screw"  # by its name
    assert fastener_kind(kit, "cam_bolt") == "screw"
    assert fastener_kind(kit, "glue") is None


def test_a_wrong_fastener_kind_names_the_field(tmp_path: Path) -> None:
    with pytest.raises(KitError) as err:
        load_kit(_kit_with(tmp_path, "attach_kinds: {dowel: glue}\n"))
    assert "attach_kinds.dowel" in str(err.value) and "press_fit" in str(err.value)
