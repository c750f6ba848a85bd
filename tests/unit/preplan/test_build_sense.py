"""Builds whose holes all fit but that no furniture maker would draw: odd joins (an end butted
onto an end, a panel doubled face to face) cost a penalty, free holes that face out of the
build are tried after those that face into it, and a part fitted to holes drilled a few
degrees off is squared to the part it joins."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ikeabot.kit import load_kit
from ikeabot.kit.model import Hole, PartType, Shape
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.congruence import shape_points
from ikeabot.preplan.contact import BROAD, END, face_kinds
from ikeabot.preplan.matching import Ends
from ikeabot.preplan.ordering import _outward
from ikeabot.preplan.square import natural_axes, nearest_square
from tests.unit.preplan.families import FAMILIES, write
from tests.unit.preplan.perturb import Level, perturb, pose_errors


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


def test_a_leg_on_a_hole_drilled_3_degrees_off_stands_square(tmp_path: Path) -> None:
    """The Lack's holes each turned up to 3 degrees: fitted to its screw alone, a 40 cm leg
    would be up to 4 cm off at its foot; squared to the top, every leg is within 1 mm."""
    lack = load_kit(
        Path(__file__).resolve().parents[3] / "examples" / "kits" / "lack" / "lack.yaml"
    )
    truth = preplan(lack).assembly
    assert truth is not None
    level = Level("tilted", axis_error_deg=3.0)
    case = perturb(lack, truth, level, 3, tmp_path / "lack")
    result = preplan(load_kit(case.path))
    assert result.assembly is not None
    assert max(pose_errors(case, result)) < 1e-3


def test_the_nearest_square_turn() -> None:
    turn = Rotation.from_euler("xyz", [2.0, -1.0, 91.0], degrees=True).as_matrix()
    square, angle = nearest_square(turn)
    assert np.allclose(square, Rotation.from_euler("z", 90, degrees=True).as_matrix(), atol=1e-12)
    assert math.degrees(angle) == pytest.approx(2.45, abs=0.05)
