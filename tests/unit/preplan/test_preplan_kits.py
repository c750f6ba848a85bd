"""The assembled configuration of every kit: relative poses of all parts, up to swapping
identical parts (and up to each part's own symmetry, since poses are compared through the
space each part fills and where its holes end up)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.kit import load_kit
from ikeabot.preplan import Assembly, preplan
from ikeabot.preplan.rigid import invert

ROOT = Path(__file__).resolve().parents[3]
LACK = ROOT / "examples" / "kits" / "lack" / "lack.yaml"
EXAMPLES = ROOT / "examples" / "kits"
TOL = 1e-6


def placement(assembly: Assembly) -> dict[str, list[tuple[np.ndarray, np.ndarray]]]:
    """Per part type, each part's (bounding box, hole ends) in the frame of the first part."""
    kit = assembly.kit
    root = invert(assembly.part(assembly.frame).transform)
    found: dict[str, list[tuple[np.ndarray, np.ndarray]]] = {}
    for placed in assembly.parts:
        part = kit.part(placed.type)
        pose = root @ placed.transform
        corners = part.corners() @ pose[:3, :3].T + pose[:3, 3]
        box = np.array([corners.min(axis=0), corners.max(axis=0)])
        ends = []
        for hole in part.holes:
            ends.append(
                [*(pose[:3, :3] @ hole.position + pose[:3, 3]), *(pose[:3, :3] @ hole.direction)]
            )
            if hole.pass_through:
                back = -np.asarray(hole.direction)
                ends.append(
                    [*(pose[:3, :3] @ hole.exit_position + pose[:3, 3]), *(pose[:3, :3] @ back)]
                )
        found.setdefault(placed.type, []).append(
            (box, np.array(sorted(map(tuple, np.round(ends, 6)))))
        )
    return found


def assert_boxes(
    assembly: Assembly, expected: dict[str, list[list[list[float]]]], atol: float = TOL
) -> None:
    """Every part of each type fills one of the expected boxes, each box taken once."""
    found = placement(assembly)
    assert sorted(found) == sorted(expected)
    for part_type, boxes in expected.items():
        remaining = [np.asarray(b, dtype=float) for b in boxes]
        assert len(found[part_type]) == len(remaining), part_type
        for box, _ends in found[part_type]:
            match = [k for k, want in enumerate(remaining) if np.allclose(box, want, atol=atol)]
            assert match, (
                f"{part_type} fills {box.tolist()}, expected one of {[b.tolist() for b in remaining]}"
            )
            remaining.pop(match[0])


def assert_plausible(assembly: Assembly) -> None:
    """Every hole filled exactly once, fastener counts respected."""
    kit = assembly.kit
    used = [(j.a.part, j.a.hole) for j in assembly.joins] + [
        (j.b.part, j.b.hole) for j in assembly.joins
    ]
    assert len(used) == len(set(used))
    everything = {(p.name, h.index) for p in assembly.parts for h in kit.part(p.type).holes}
    assert set(used) == everything
    for fastener in kit.fasteners:
        assert sum(j.fastener == fastener.name for j in assembly.joins) <= fastener.count


def solve(path: Path) -> Assembly:
    result = preplan(load_kit(path))
    assert result.assembly is not None, result.failure
    assert_plausible(result.assembly)
    return result.assembly


def test_lack_table() -> None:
    assembly = solve(LACK)
    assert assembly.frame == "table_top"
    np.testing.assert_allclose(assembly.part("table_top").transform, np.eye(4))
    # One leg at each corner hole, standing on the face with the holes: the top's holes point
    # in along -z, so the legs rise along +z from z = 0.05 (the table is built upside down).
    corners = [(0.001, 0.001), (0.5, 0.001), (0.001, 0.5), (0.5, 0.5)]
    assert_boxes(
        assembly,
        {
            "table_top": [[[0, 0, 0], [0.551, 0.551, 0.05]]],
            "leg": [[[x, y, 0.05], [x + 0.05, y + 0.05, 0.45]] for x, y in corners],
        },
    )
    for k in range(4):
        leg = assembly.part(f"leg[{k}]").transform
        np.testing.assert_allclose(leg[:3, 0], [0, 0, 1], atol=TOL)  # the leg's long axis is +z
    assert [j.fastener for j in assembly.joins] == ["double_screw"] * 4
    assert sorted(j.a.hole for j in assembly.joins) == [0, 1, 2, 3]
    assert assembly.score == 4.0 and assembly.penalty == 0.0


def test_identical_legs_are_not_permuted() -> None:
    """One subassembly per part: the legs' permutations are never searched.

    The beam search grows the five; the exact search then only proves nothing beats it."""
    result = preplan(load_kit(LACK))
    assert result.stats.beam_states == 5 and result.stats.solutions == 1
    assert result.stats.nodes == 1


def test_two_level_table() -> None:
    """The paper's stool: two half-height Lack tables, the upper one on dowels in the lower."""
    assembly = solve(EXAMPLES / "stool" / "stool.yaml")
    upper = [(0.001, 0.001), (0.5, 0.001), (0.001, 0.5), (0.5, 0.5)]
    lower = [(-0.049, -0.049), (0.55, -0.049), (-0.049, 0.55), (0.55, 0.55)]
    assert_boxes(
        assembly,
        {
            "table_top": [[[0, 0, 0], [0.551, 0.551, 0.05]]],
            "upper_leg": [[[x, y, 0.05], [x + 0.05, y + 0.05, 0.25]] for x, y in upper],
            "lower_top": [[[-0.05, -0.05, 0.25], [0.601, 0.601, 0.30]]],
            "lower_leg": [[[x, y, 0.30], [x + 0.05, y + 0.05, 0.50]] for x, y in lower],
        },
    )
    assert sorted(j.fastener for j in assembly.joins) == ["double_screw"] * 8 + ["dowel"] * 4


def test_three_legged_stool() -> None:
    assembly = solve(EXAMPLES / "three_leg_stool" / "three_leg_stool.yaml")
    spots = [(0.0, 0.11), (-0.0952628, -0.055), (0.0952628, -0.055)]
    assert_boxes(
        assembly,
        {
            "seat": [[[-0.16, -0.16, 0], [0.16, 0.16, 0.03]]],
            "leg": [[[x - 0.018, y - 0.018, -0.42], [x + 0.018, y + 0.018, 0]] for x, y in spots],
        },
        atol=1e-5,
    )


def test_bookshelf() -> None:
    assembly = solve(EXAMPLES / "bookshelf" / "bookshelf.yaml")
    assert_boxes(
        assembly,
        {
            "side_panel": [[[0, 0, 0], [0.018, 0.28, 1.0]], [[0.582, 0, 0], [0.6, 0.28, 1.0]]],
            "shelf": [[[0.018, 0, z], [0.582, 0.28, z + 0.018]] for z in (0.05, 0.45, 0.85)],
        },
    )
    # The second side panel is the first turned about the vertical: its holes point into it, +x.
    _box, ends = next(e for e in placement(assembly)["side_panel"] if e[0][0][0] > 0.5)
    assert np.all(ends[:, 3] == 1.0)


def test_bench_with_pass_through_holes() -> None:
    assembly = solve(EXAMPLES / "bench" / "bench.yaml")
    assert_boxes(
        assembly,
        {
            "seat": [[[0, 0, 0], [1.0, 0.3, 0.03]]],
            "leg_panel": [
                [[0.085, 0, -0.42], [0.115, 0.3, 0]],
                [[0.885, 0, -0.42], [0.915, 0.3, 0]],
            ],
            "stretcher": [[[0.115, 0.13, -0.30], [0.885, 0.17, -0.24]]],
        },
    )
    # Screws go in through the seat's top: its holes are joined at their exit (bottom) ends.
    seat_joins = [j for j in assembly.joins if j.a.part == "seat"]
    assert len(seat_joins) == 4 and {j.a.end for j in seat_joins} == {"exit"}
    # Each pass-through hole is used once, at one end: the other end is consumed with it.
    used = [(j.a.part, j.a.hole) for j in assembly.joins] + [
        (j.b.part, j.b.hole) for j in assembly.joins
    ]
    assert len(used) == len(set(used)) == 16


def test_cube_shelf_with_two_fastener_types() -> None:
    assembly = solve(EXAMPLES / "cube_shelf" / "cube_shelf.yaml")
    assert_boxes(
        assembly,
        {
            "side": [[[0, 0, 0], [0.018, 0.3, 0.4]], [[0.382, 0, 0], [0.4, 0.3, 0.4]]],
            "panel": [[[0.018, 0, 0], [0.382, 0.3, 0.018]], [[0.018, 0, 0.382], [0.382, 0.3, 0.4]]],
        },
    )
    # Dowels pair dowel holes and cam bolts cam-bolt holes: front (y = 0.08) and back (y = 0.22).
    kit = assembly.kit
    for join in assembly.joins:
        side = kit.part(assembly.part(join.a.part).type).holes[join.a.hole]
        assert join.fastener == ("cam_bolt" if side.fastener == "cam_bolt" else "dowel")
    assert sorted(j.fastener for j in assembly.joins) == ["cam_bolt"] * 4 + ["dowel"] * 4


@pytest.mark.parametrize("kit", [LACK, *sorted(EXAMPLES.glob("*/*.yaml"))], ids=lambda p: p.stem)
def test_deterministic(kit: Path) -> None:
    first, second = solve(kit), solve(kit)
    assert [p.transform.tolist() for p in first.parts] == [
        p.transform.tolist() for p in second.parts
    ]
    assert first.joins == second.joins and first.score == second.score
