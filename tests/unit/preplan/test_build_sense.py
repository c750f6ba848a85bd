"""Builds whose holes all fit but that no furniture maker would draw: odd joins (an end butted
onto an end, a panel doubled face to face) cost a penalty, and free holes that face out of
the build are tried after those that face into it."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ikeabot.kit import load_kit
from ikeabot.kit.model import Hole, PartType, Shape
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.congruence import shape_points
from ikeabot.preplan.contact import BROAD, END, face_kinds
from ikeabot.preplan.matching import Ends
from ikeabot.preplan.search import _outward, natural_axes
from tests.unit.preplan.families import FAMILIES, write


def board(size: tuple[float, float, float], holes: list[tuple[tuple, tuple]]) -> PartType:
    half = tuple(v / 2 for v in size)
    pose = np.eye(4)
    pose[:3, 3] = half
    return PartType(
        "board",
        1,
        Path("board.xml"),
        half,
        tuple(
            Hole(k, position, direction, 0.008, "dowel", ("dowel",))
            for k, (position, direction) in enumerate(holes)
        ),
        (Shape("box", pose, half_extents=half),),
    )


def kinds(part: PartType) -> tuple[int, ...]:
    points = shape_points(part)
    return face_kinds(part, natural_axes(points), points, PreplanParams().end_face_fraction)


def test_holes_are_told_by_the_face_they_lie_in() -> None:
    """A board's end and its broad face; a cube has neither."""
    shelf = board((0.6, 0.3, 0.018), [((0, 0.1, 0.009), (1, 0, 0)), ((0.3, 0.1, 0), (0, 0, 1))])
    assert kinds(shelf) == (END, BROAD)
    cube = board((0.3, 0.3, 0.3), [((0, 0.1, 0.1), (1, 0, 0))])
    assert kinds(cube) == (0,)


def test_free_holes_facing_out_of_the_build_are_counted() -> None:
    bounds = np.array([[[0.0, 0.0, 0.0], [1.0, 1.0, 1.0]]])
    ends = Ends(
        np.array([[0.9, 0.5, 0.5], [0.9, 0.5, 0.5]]),
        np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]),  # into the part: facing -x, +x
        np.zeros(2, dtype=np.int64),
        np.arange(2),
        np.zeros(2, dtype=np.int64),
        np.ones(2, dtype=np.int64),
        np.full(2, 0.004),
    )
    assert _outward(ends, bounds) == 1


def test_the_wide_shelf_is_not_built_from_a_doubled_panel(tmp_path: Path) -> None:
    """Its divider's holes fit a side's face to face, and boards butted end to end then fill
    the rest: every hole fits, but that build pays for 16 odd joins; the true one for none."""
    path, truth = write(FAMILIES["wide_shelf"](), tmp_path / "wide_shelf")
    result = preplan(load_kit(path))
    assert result.assembly is not None
    assert result.assembly.penalty == 0.0
    points = shape_points(result.assembly.kit.part("divider"))

    def centre(pose: np.ndarray) -> np.ndarray:
        return (points @ pose[:3, :3].T + pose[:3, 3]).mean(axis=0)

    found = centre(result.assembly.part("divider").transform)
    assert np.allclose(found, centre(truth.part("divider").transform), atol=1e-6)
