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


def test_the_ways_to_lay_a_bookshelf_side_panel() -> None:
    """Joined face up first (resting on its outer face), then lying on each face beside the
    joined one, the lowest built assembly first: on its back or front (0.28 m tall), then
    standing on an end (1.0 m). Each frame turns about the box centre; lying, its +x is the
    joined face's normal and its +z points out of the face opposite the one it rests on."""
    from ikeabot.blueprint.upright import NORMALS, face_up, work_frames

    assembly = _assembly(KITS / "bookshelf" / "bookshelf.yaml")
    centre = np.array([0.009, 0.14, 0.5])
    frames = work_frames(assembly, centre)
    assert [(w.down, w.lying) for w in frames] == [
        ("-x", False),
        ("+y", True),
        ("-y", True),
        ("top", True),
        ("bottom", True),
    ]
    assert np.array_equal(frames[0].frame, face_up("+x", centre))
    for w in frames:
        R = w.frame[:3, :3]
        assert np.allclose(R.T @ R, np.eye(3)) and np.linalg.det(R) == pytest.approx(1.0)
        assert np.allclose(w.frame @ [*centre, 1.0], [*centre, 1.0])
        assert np.allclose(R[:, 2], -np.asarray(NORMALS[w.down]))
        if w.lying:
            assert np.allclose(R[:, 0], NORMALS["+x"])


def test_the_lack_top_has_five_ways_to_lie() -> None:
    """Its legs join its top face: up first, then on each of its four edges."""
    from ikeabot.blueprint.upright import work_frames

    assembly = _assembly(KITS / "lack" / "lack.yaml")
    frames = work_frames(assembly, np.zeros(3))
    assert [w.down for w in frames][0] == "bottom" and len(frames) == 5
    assert sorted(w.down for w in frames[1:]) == ["+x", "+y", "-x", "-y"]


def test_base_to_work_turns_base_part_directions_into_the_cells() -> None:
    """A work frame's columns are its axes in the base part's frame; a direction of the base
    part is turned into the cell by its inverse (the half turn is its own, used bit for bit)."""
    from ikeabot.blueprint.upright import base_to_work, face_up, lying_frame

    c = np.array([0.5, 0.15, 0.015])
    half = face_up("bottom", c)
    assert base_to_work(half) is half
    W = lying_frame("bottom", "-y", c)  # a quarter turn: not its own inverse
    R = base_to_work(W)[:3, :3]
    assert np.allclose(R @ W[:3, 2], [0, 0, 1])  # the work frame's z is the cell's up
    assert np.allclose(R @ [0, -1, 0], [0, 0, -1])  # it rests on its -y face
    assert np.allclose(R @ [0, 0, -1], [1, 0, 0])  # its joined (bottom) face's normal: +x
