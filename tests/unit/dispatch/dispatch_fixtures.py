"""The Lack blueprint on the standard library and its 19-step recipe (no planner needed)."""

from __future__ import annotations

from pathlib import Path

from abpl.api import check_text
from abpl.diagnostics import DiagnosticSink
from abpl.lift.reading import read_recipe

ROOT = Path(__file__).resolve().parents[3]
LACK = ROOT / "examples" / "abpl" / "lack_assembly.abpl"

LACK_RECIPE = """\
step pick_up(deliverer, leg[0]);
step hand_off(deliverer, assembler, leg[0]);
step pick_up(deliverer, leg[1]);
step place(assembler, leg[0], table_top.hole[0]);
step hand_off(deliverer, assembler, leg[1]);
step pick_up(deliverer, leg[2]);
step place(assembler, leg[1], table_top.hole[1]);
step hand_off(deliverer, assembler, leg[2]);
step pick_up(deliverer, leg[3]);
step place(assembler, leg[2], table_top.hole[2]);
step hand_off(deliverer, assembler, leg[3]);
step place(assembler, leg[3], table_top.hole[3]);
step take_tool(assembler);
step screw(assembler, leg[0]);
step screw(assembler, leg[1]);
step screw(assembler, leg[2]);
step screw(assembler, leg[3]);
step dock_tool(assembler);
step flip_table(robot, leg, table_top) where robot[0] = assembler, robot[1] = deliverer;
"""

#: The paper's task times (s), with guesses for the tool steps.
PAPER = {
    "pick_up": 20.0,
    "hand_off": 6.0,
    "place": 13.0,
    "take_tool": 8.0,
    "screw": 30.0,
    "dock_tool": 8.0,
    "flip_table": 50.0,
}


def steps(text: str):
    out = read_recipe(text, "<recipe>", DiagnosticSink())
    assert out is not None
    return out


def model_of(text: str | None = None, extra: str = ""):
    if text is None:
        text = LACK.read_text(encoding="utf-8")
    text = text.replace(
        "object assembler(AssemblyRobot){}", "object assembler(AssemblyRobot){}\n" + extra
    )
    checked = check_text(text, "lack.abpl", LACK.parent)
    assert checked.ok, [d.message for d in checked.diagnostics]
    return checked.model
