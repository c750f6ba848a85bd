"""What decides between builds whose holes fit equally well: exact face contact, spins kept
by their faces, the base part's square box, the fastener's direction, a diverse beam."""

from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np
import pytest

from ikeabot.kit import load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.contact import Faces, contact_area
from ikeabot.preplan.matching import Ends, pair_holes
from ikeabot.preplan.rigid import rotation_about, transform
from ikeabot.preplan.search import _Search
from ikeabot.problems import ProblemSink
from tests.unit.preplan.families import FAMILIES, write
from tests.unit.preplan.perturb import LEVELS, perturb, pose_errors, recovered

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "kits"
LEVEL = {level.name: level for level in LEVELS}


def square(center: tuple[float, float, float], half: float, normal: float) -> Faces:
    """One square face of side 2 * `half` in a plane z = const, facing +z or -z."""
    return Faces(
        np.array([center]),
        np.array([[0.0, 0.0, normal]]),
        np.array([[half, 0.0, 0.0]]),
        np.array([[0.0, half, 0.0]]),
        np.array([4 * half * half]),
    )


def test_contact_is_the_exact_overlap_whatever_the_gap() -> None:
    """Two 10 cm squares facing each other, offset 3 cm and 4 cm: 7 x 6 cm overlap, at any
    gap within contact_gap; one turned 45 degrees is clipped exactly too."""
    below = square((0.0, 0.0, 0.0), 0.05, 1.0)
    for gap in (0.0, 0.005, 0.015):
        above = square((0.03, 0.04, gap), 0.05, -1.0)
        assert contact_area(below, above, 0.02) == pytest.approx(0.07 * 0.06)
    assert contact_area(below, square((0.03, 0.04, 0.025), 0.05, -1.0), 0.02) == 0.0
    turn = rotation_about(np.array([0.0, 0.0, 1.0]), math.pi / 4)
    diamond = square((0.0, 0.0, 0.0), 0.05, -1.0)
    diamond = Faces(
        diamond.centers, diamond.normals, diamond.u @ turn.T, diamond.v @ turn.T, diamond.areas
    )
    # A square turned 45 degrees over an equal square: the octagon of area 8 (sqrt(2) - 1) h^2.
    assert contact_area(below, diamond, 0.02) == pytest.approx(8 * (math.sqrt(2) - 1) * 0.05**2)


def _ends(points: list[tuple[float, ...]], directions: list[tuple[float, ...]]) -> Ends:
    n = len(points)
    return Ends(
        np.array(points, dtype=float),
        np.array(directions, dtype=float),
        np.zeros(n, dtype=np.int64),
        np.arange(n, dtype=np.int64),
        np.zeros(n, dtype=np.int64),
        np.ones(n, dtype=np.int64),
        np.full(n, 0.003),
    )


def test_holes_on_one_axis_do_not_spin_the_part() -> None:
    """A leg with a hole at each end of its axis, its partner holes a millimetre off that
    axis: the fit joins both but keeps the turn it was given (its faces chose it)."""
    leg = _ends([(0.0, 0.0, 0.0), (0.0, 0.0, 0.2)], [(0.0, 0.0, 1.0), (0.0, 0.0, -1.0)])
    anchor = _ends([(0.0, 0.0, 0.0), (0.001, -0.0005, 0.2)], [(0.0, 0.0, -1.0), (0.0, 0.0, 1.0)])
    spin = transform(rotation_about(np.array([0.0, 0.0, 1.0]), 0.3), np.zeros(3))
    pairing = pair_holes(anchor, leg, spin, 0, PreplanParams())
    assert pairing is not None and len(pairing.pairs) == 2
    np.testing.assert_allclose(pairing.pose[:3, :3], spin[:3, :3], atol=1e-12)


def test_the_box_square_to_the_base_part_finds_a_panel_turned_end_for_end(tmp_path: Path) -> None:
    """The bookshelf's side turned end for end fits every hole 82 mm lower; its box around
    the shelf, square to the first side, is taller, whatever frame the kit is drawn in."""
    kit = load_kit(EXAMPLES / "bookshelf" / "bookshelf.yaml")
    search = _Search(kit, PreplanParams())
    search.run()
    best = search.best
    assert best is not None
    k = next(i for i, inst in enumerate(best.instances) if inst == 1)  # the second side
    lowered = list(best.poses)
    flip = transform(rotation_about(np.array([1.0, 0.0, 0.0]), math.pi), np.zeros(3))
    centre = np.array([0.009, 0.14, 0.5])
    turned = transform(np.eye(3), centre) @ flip @ transform(np.eye(3), -centre)
    lowered[k] = best.poses[k] @ turned @ transform(np.eye(3), np.array([0.0, 0.0, 0.082]))
    upright = search.spread(best.instances, best.poses)
    assert search.spread(best.instances, tuple(lowered)) > 1.05 * upright


def test_screws_are_driven_along_their_holes() -> None:
    """The bench's leg panels stand below the seat, where its screws come out."""
    kit = load_kit(EXAMPLES / "bench" / "bench.yaml")
    search = _Search(kit, PreplanParams())
    search.run()
    assert search.best is not None
    assert search.against(search.best) == 2  # only the second panel's, turned to face in
    seat_joins = [j for j in search.best.joins if j.a_owner == 0]
    assert seat_joins and all(j.a_kind == 1 for j in seat_joins)  # the seat's exit ends


@pytest.mark.parametrize(("kit", "level", "seed"), [("bench", "mild", 0), ("bookshelf", "real", 2)])
def test_perturbed_symmetric_builds_are_told_apart(
    kit: str, level: str, seed: int, tmp_path: Path
) -> None:
    """Cases that went wrong before: the bench built mirrored (its legs on top of the seat),
    the bookshelf's side turned end for end."""
    original = load_kit(EXAMPLES / kit / f"{kit}.yaml")
    truth = preplan(original).assembly
    assert truth is not None
    case = perturb(original, truth, LEVEL[level], seed, tmp_path / kit)
    result = preplan(load_kit(case.path, ProblemSink()), PreplanParams(timeout=60))
    assert recovered(case, result), [round(e, 4) for e in pose_errors(case, result)]


def test_the_chair_is_recovered_in_a_random_frame(tmp_path: Path) -> None:
    """Legs held by one screw each and a back panel on two dowels, every part drawn in a
    random frame, primitives resized and cut: the shape comes back."""
    path, truth = write(FAMILIES["chair"](), tmp_path / "chair")
    case = perturb(load_kit(path), truth, LEVEL["real"], 1, tmp_path / "copy")
    result = preplan(load_kit(case.path, ProblemSink()), PreplanParams(timeout=60))
    assert recovered(case, result), [round(e, 4) for e in pose_errors(case, result)]


def test_a_turn_the_geometry_cannot_tell_is_reported_ambiguous(tmp_path: Path) -> None:
    """Lack legs 50 x 20 mm, each on one screw at a corner: turned a quarter they fit as well
    (same contact, same box), so the output says so; square legs (own symmetry) do not."""
    folder = tmp_path / "lack"
    shutil.copytree(EXAMPLES / "lack", folder)
    leg = folder / "leg.xml"
    leg.write_text(
        leg.read_text().replace(
            "<Extents>0.200 0.025 0.025</Extents>", "<Extents>0.200 0.025 0.010</Extents>"
        )
    )
    result = preplan(load_kit(folder / "lack.yaml"))
    assert result.assembly is not None
    notes = [n.message for n in result.notes if "ambiguous" in n.message]
    assert len(notes) == 4 and all("fits 2 ways equally well" in n for n in notes), notes
    square_legs = preplan(load_kit(EXAMPLES / "lack" / "lack.yaml"))
    assert not [n for n in square_legs.notes if "ambiguous" in n.message]
