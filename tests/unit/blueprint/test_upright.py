"""Whether the built assembly is turned over at the end (`ikeabot.blueprint.upright`).

The Lack is built on its top, legs up, and turned over onto its legs (the paper's team
action); a shelf's bottom board with its back board standing on its rear edge would topple
turned over, so it is finished as built: no team action, the goal is every part fastened.
A base part joined on a side face (a bookshelf's side panel) lies on its back and is
finished as built too.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.blueprint.generate import generate
from ikeabot.blueprint.upright import joined_face, stands, turned_over
from ikeabot.kit import load_kit
from ikeabot.preplan import preplan

ROOT = Path(__file__).resolve().parents[3]
KITS = ROOT / "examples" / "kits"
TEST_KITS = ROOT / "tests" / "unit" / "demo" / "kits"


def _assembly(path: Path):
    result = preplan(load_kit(path))
    assert result.assembly is not None, result.failure
    return result.assembly


@pytest.mark.parametrize(
    ("kit", "face", "turned"),
    [
        (KITS / "lack" / "lack.yaml", "top", True),
        (KITS / "three_leg_stool" / "three_leg_stool.yaml", "bottom", True),
        (KITS / "bench" / "bench.yaml", "bottom", True),
        (KITS / "cube_shelf" / "cube_shelf.yaml", "+x", False),
        (KITS / "bookshelf" / "bookshelf.yaml", "+x", False),
        (TEST_KITS / "peg_board" / "peg_board.yaml", "+x", False),
        (TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml", "top", False),
        (TEST_KITS / "bookend" / "bookend.yaml", "top", False),
    ],
    ids=lambda v: v.stem if isinstance(v, Path) else str(v),
)
def test_what_is_turned_over(kit: Path, face: str | None, turned: bool) -> None:
    assembly = _assembly(kit)
    assert joined_face(assembly) == face
    assert turned_over(assembly) is turned


def test_a_shelf_is_finished_as_built() -> None:
    """No team action; the goal is every join made and every moved part fastened (not
    `upside_down`)."""
    gen = generate(_assembly(TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml"))
    assert gen.team_action == "" and "team" not in gen.kinds.values()
    (goal,) = gen.model.goals
    assert [c.text() for c in goal.conditions] == [
        "back.hole_0.attached_to == bottom.hole_0;",
        "back.hole_1.attached_to == bottom.hole_1;",
        "back.fastened;",
    ]
    lack = generate(_assembly(KITS / "lack" / "lack.yaml"))
    assert lack.team_action == "flip_table"
    assert [c.text() for c in lack.model.goals[0].conditions] == ["table_top.upside_down == False;"]


def test_standing_needs_the_centre_of_mass_over_the_footprint() -> None:
    square = np.array([[x, y, 0.0] for x in (0, 1) for y in (0, 1)] + [[0.5, 0.5, 1.0]])
    assert stands(square, np.array([0.5, 0.5, 0.3]))
    assert not stands(square, np.array([1.2, 0.5, 0.3]))
    edge = np.array([[x, 0.0, 0.0] for x in (0, 1)] + [[0.5, 0.5, 1.0]])
    assert not stands(edge, np.array([0.5, 0.0, 0.3]))  # a line has no area to stand on
