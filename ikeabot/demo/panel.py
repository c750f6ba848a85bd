"""How the cell handles a panel placed through several holes at once (a shelf's back board).

A panel goes onto its holes standing as it stands in the built assembly (the holes' common
axis vertical in the base part's work frame, `Layout.work`), held by one of its two side
edges that run along that axis, the gripper level, its pads across the panel's thickness.
`panel_grasp(bp, part)` chooses them from the blueprint pose, with no per-kit numbers: the
*place* edge faces the base part's free end (+x of the work frame, away from the flip
hinge, where the assembling robot has room), the *pick* edge is the opposite one. The
delivery robot takes the panel from its rack by the pick edge and hands it to the assembly
robot, which takes the place edge face to face, places the panel and later presses it home
by the same edge. Everything here is in the part's kit frame (the world part's frame).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ikeabot.blueprint import upright
from ikeabot.blueprint.lift import EDGE_DEPTH
from ikeabot.demo.blueprint import Blueprint
from ikeabot.sim.joins import HolePair, common_axis
from ikeabot.transforms import inv

#: The grasp is at mid-height of the edge, but at most this high above the panel's lowest
#: point (the level reach of the youBot arm above a rack's pedestal and above the base part).
MAX_GRASP_RISE = 0.25
#: Height above the floor of the grasp point of a panel standing in its rack (m).
RACK_GRASP_HEIGHT = 0.35
#: The rack's walls hold the panel upright this high above the pedestal, this much clear.
WALL_HEIGHT = 0.08
WALL_THICKNESS = 0.02
WALL_CLEARANCE = 0.001
#: The walls' tops stay this far below the grasp point (the pads' half length and a margin).
PAD_CLEARANCE = 0.04


@dataclass(frozen=True)
class PanelGrasp:
    """A panel's edges and grasp (part frame): `up` is the direction out of its holes (the
    panel rises along it), `place`/`pick` the grasp points on the two side edges (at
    `EDGE_DEPTH` inside them), `place_in`/`pick_in` the directions into the panel there,
    `thickness` the pads' span, `lever` the horizontal distance from a grasp to the centre
    of mass, `rise` the grasp's height above the panel's lowest point."""

    part: str
    up: np.ndarray
    place: np.ndarray
    place_in: np.ndarray
    pick: np.ndarray
    pick_in: np.ndarray
    thickness: float
    lever: float
    rise: float
    width: float  # between the two edges


def axis_of(v: np.ndarray) -> int:
    return int(np.argmax(np.abs(v)))


def panel_grasp(
    bp: Blueprint,
    part: str,
    pairs: tuple[HolePair, ...],
    half: np.ndarray,
    centre: np.ndarray,
    work: np.ndarray,
) -> PanelGrasp | str:
    """The panel's grasp, or why the cell cannot handle it so (a sentence about the part)."""
    d = common_axis(pairs)
    if d is None:
        return "the holes it goes onto point different ways; a part goes onto several holes along one axis only"
    T = inv(work) @ bp.parts[part][1]  # the part in the base part's work frame
    d_work = work[:3, :3].T @ d
    if d_work[2] > -0.999:
        return (
            "it goes onto its holes sideways or upwards; the cell places parts onto holes "
            "from above only"
        )
    up = -(T[:3, :3].T @ d_work)
    k_up = axis_of(up)
    if abs(abs(up[k_up]) - 1.0) > 1e-6:
        return "its holes are not along a side of its box"
    k_thin = int(np.argmin(half))
    if k_thin == k_up:
        return "it goes on lying flat; the cell takes a panel standing, by an upright side edge"
    k_edge = 3 - k_up - k_thin
    best = None
    for sign in (1.0, -1.0):
        n = np.zeros(3)
        n[k_edge] = sign
        n_work = T[:3, :3] @ n
        score = float(n_work[0] - 0.5 * n_work[1])
        if best is None or score > best[0]:
            best = (score, n)
    assert best is not None
    n = best[1]
    height = 2 * float(half[k_up])
    rise = min(height / 2, MAX_GRASP_RISE)
    bottom = centre - up * half[k_up]
    mid = bottom + up * rise

    def point(normal: np.ndarray) -> np.ndarray:
        return mid + normal * (half[k_edge] - EDGE_DEPTH)

    return PanelGrasp(
        part,
        up,
        point(n),
        -n,
        point(-n),
        n.copy(),
        2 * float(half[k_thin]),
        float(half[k_edge]) - EDGE_DEPTH,
        rise,
        2 * float(half[k_edge]),
    )


def rack_pose(
    grasp: PanelGrasp, final_rotation: np.ndarray, half: np.ndarray, centre: np.ndarray
) -> tuple[np.ndarray, float]:
    """The panel's rotation in its rack (its final one turned about the vertical so that its
    pick edge faces +x of the world), and the height of its lowest point there (the
    pedestal's top: the pick grasp at `RACK_GRASP_HEIGHT`)."""
    n = final_rotation @ (-grasp.pick_in)
    yaw = math.atan2(n[1], n[0])
    c, s = math.cos(-yaw), math.sin(-yaw)
    Rz = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    R = Rz @ final_rotation
    return R, max(RACK_GRASP_HEIGHT - grasp.rise, 0.0)


def corners(half: np.ndarray, centre: np.ndarray) -> np.ndarray:
    return (
        np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float) * half
        + centre
    )


def hole_pairs(bp: Blueprint, part: str) -> tuple[HolePair, ...]:
    """The joins that place `part`, as `PlaceJoins` takes them: each hole's centre on the part
    (its kit frame), and its partner's centre and direction into the partner in the base
    part's frame, from the blueprint poses (a pass-through hole's exit end points back)."""
    out = []
    for js in bp.joins:
        if js.b_part != part:
            continue
        a, b = js.join.a, js.join.b
        pa, da = _hole_end(bp.part_type(a.part).holes[a.hole], a.end)
        pb, _ = _hole_end(bp.part_type(b.part).holes[b.hole], b.end)
        T_a = bp.parts[a.part][1]
        on_base = (T_a @ np.array([*pa, 1.0]))[:3]
        direction = T_a[:3, :3] @ np.asarray(da)
        out.append(
            HolePair(
                tuple(float(v) for v in pb),
                tuple(float(v) for v in on_base),
                tuple(float(v) for v in direction),
            )
        )
    return tuple(out)


def _hole_end(hole, end: str) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    if end == "exit":
        d = hole.direction
        return hole.exit_position, (-d[0], -d[1], -d[2])
    return hole.position, hole.direction


def work_frame(bp: Blueprint, centre: np.ndarray) -> np.ndarray | None:
    """The base part's work frame (`Layout.work`) from the face its parts join, or None when
    they join several faces (`ikeabot.blueprint.upright.work_frame`)."""
    return upright.work_frame(bp.assembly, centre)
