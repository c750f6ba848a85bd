"""The fixture of an assembly built lying (`ikeabot.demo.orientation`): a platform under it
and a fence holding its base part on edge.

Built on its back, a bookshelf's base side panel stands on a long edge, 18 mm thick. The
platform then lies under the whole assembly's footprint (every part rests on an edge at the
base part's lowest level), and two low walls on it either side of the base part hold it
upright, 1 mm clear of its faces, as long as it is. A wall stays below the lowest hole on its
side of the base part, and is cut where a part comes down to the platform beside it (a
shelf's end), so the parts go on past it. All from the blueprint poses and the base part's
box in the cell (`root_pose`), no per-kit numbers.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import PartModel, box_of

Box = tuple[str, tuple[float, float, float], tuple[float, float, float]]

#: The walls: at most this high above the platform, this thick, this clear of the base part.
FENCE_HEIGHT = 0.04
FENCE_THICKNESS = 0.02
FENCE_CLEARANCE = 0.001
#: A wall's top stays this far below a hole's lowest point on its side; a cut in it leaves
#: this much either side of the part coming down there (m).
HOLE_CLEARANCE = 0.01
CUT_CLEARANCE = 0.01
#: The shortest stretch of wall worth keeping, and the platform's margin round the assembly.
MIN_WALL = 0.03
PLATFORM_MARGIN = 0.02


def _world_box(T: np.ndarray, half, centre) -> tuple[np.ndarray, np.ndarray]:
    corners = np.array(
        [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float
    ) * np.asarray(half) + np.asarray(centre)
    pts = corners @ T[:3, :3].T + T[:3, 3]
    return pts.min(axis=0), pts.max(axis=0)


def assembly_box(
    bp: Blueprint, root_pose: np.ndarray, models: Mapping[str, PartModel]
) -> tuple[np.ndarray, np.ndarray]:
    """The built assembly's world bounding box (every part at its blueprint pose)."""
    half, centre = box_of(bp, bp.root)
    lo, hi = _world_box(root_pose, half, centre)
    for part, m in models.items():
        plo, phi = _world_box(root_pose @ bp.parts[part][1], m.half_extents, m.centre)
        lo, hi = np.minimum(lo, plo), np.maximum(hi, phi)
    return lo, hi


def spans(
    lo: float, hi: float, cuts: list[tuple[float, float]], shortest: float = MIN_WALL
) -> list[tuple[float, float]]:
    """[lo, hi] less the `cuts`, stretches shorter than `shortest` (m) dropped."""
    out, at = [], lo
    for a, b in sorted(cuts):
        if a > at:
            out.append((at, min(a, hi)))
        at = max(at, b)
    if at < hi:
        out.append((at, hi))
    return [(a, b) for a, b in out if b - a >= shortest]


def fence(
    bp: Blueprint, root_pose: np.ndarray, models: Mapping[str, PartModel], platform_height: float
) -> tuple[Box, ...]:
    """The walls either side (world x) of a base part standing on edge at `root_pose`."""
    half, centre = box_of(bp, bp.root)
    lo, hi = _world_box(root_pose, half, centre)
    ptype = bp.part_type(bp.root)
    holes = [
        (root_pose @ np.array([*h.position, 1.0]))[:3] - [0.0, 0.0, h.diameter / 2]
        for h in ptype.holes
    ]
    off = FENCE_CLEARANCE + FENCE_THICKNESS / 2
    boxes: list[Box] = []
    for k, (x, side) in enumerate(((lo[0] - off, -1.0), (hi[0] + off, 1.0))):
        face_x = lo[0] if side < 0 else hi[0]
        on_side = [p for p in holes if abs(p[0] - face_x) < 1e-6]
        top = min(
            [FENCE_HEIGHT] + [float(p[2]) - platform_height - HOLE_CLEARANCE for p in on_side]
        )
        if top <= 0.005:
            continue  # a hole too near the edge: no wall on that side
        band = sorted((x - FENCE_THICKNESS / 2, x + FENCE_THICKNESS / 2))
        cuts = []
        for part, m in models.items():
            plo, phi = _world_box(root_pose @ bp.parts[part][1], m.half_extents, m.centre)
            if plo[0] < band[1] and phi[0] > band[0] and plo[2] < platform_height + top:
                cuts.append((float(plo[1]) - CUT_CLEARANCE, float(phi[1]) + CUT_CLEARANCE))
        for j, (a, b) in enumerate(spans(float(lo[1]), float(hi[1]), cuts)):
            boxes.append(
                (
                    f"fence_{k}_{j}",
                    (float(x), (a + b) / 2, platform_height + top / 2),
                    (FENCE_THICKNESS / 2, (b - a) / 2, top / 2),
                )
            )
    return tuple(boxes)


def lying_platform(
    bp: Blueprint, root_pose: np.ndarray, models: Mapping[str, PartModel], platform_height: float
) -> Box:
    """The platform under the whole assembly built lying (and under its fence)."""
    lo, hi = assembly_box(bp, root_pose, models)
    m = PLATFORM_MARGIN + FENCE_CLEARANCE + FENCE_THICKNESS
    x0, x1, y0, y1 = lo[0] - m, hi[0] + m, lo[1] - PLATFORM_MARGIN, hi[1] + PLATFORM_MARGIN
    return (
        "platform",
        ((x0 + x1) / 2, (y0 + y1) / 2, platform_height / 2),
        ((x1 - x0) / 2, (y1 - y0) / 2, platform_height / 2),
    )
