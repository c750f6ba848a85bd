"""Where a part two robots carry waits: on a stand beyond the base part's free end.

A carried part (`Blueprint.carried`, a panel one arm cannot lift) is staged as it will lie
on the base part, turned as it ends up, moved (along the cell's x and +y axes) beyond the
robots that work at the base part's free end and out of their lanes, and lifted a little
above its final height: the two robots take it at the edges across the way it travels, lift
it off, drive straight to the base part and lower it onto its holes
(`ikeabot.sim.skills.carry`). The stand is narrower
than the panel, so its edges overhang for the grippers.

A panel that stands as it ends up (its thin axis horizontal) is taken by its two upright
side edges, so the robots stand beyond its ends and it travels across its face: its stand is
beside its final place along its face's normal, away from the base part's centre and clear of
it, a pedestal under its lower edge (its ends overhanging) between two low walls that hold it
upright. All from the blueprint poses and the youBot's footprint and reach, no per-kit numbers.

A standing panel whose holes go in level along its length (a shelf of a bookshelf built on
its back) is slid onto them (`ikeabot.sim.skills.slide`): it waits on the platform in line
with its holes, `SLIDE_BACK` short of them, between two low walls that end short of every
other part's place; the stands of the other standing panels move beyond the robot that
pushes it.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import PartModel, box_of
from ikeabot.demo.fence import spans
from ikeabot.demo.panel import hole_pairs
from ikeabot.robot.youbot import YoubotDims
from ikeabot.sim.joins import common_axis
from ikeabot.sim.skills.slide import LEAVE, slide_axis
from ikeabot.transforms import trans

#: The panel rests this high above its final height on its stand (m).
STAND_CLEARANCE = 0.01
#: How far the panel overhangs its stand at each side across the travel (m): room for the
#: fingers; along the travel the stand is `STAND_DEPTH` deep (the robots stand beside it).
OVERHANG = 0.1
STAND_DEPTH = 0.2
#: Gaps (m) between the robots working at the base part's free end and the stand, and
#: between two stands.
STAND_GAP = 0.1
#: A standing panel's walls: this high above the pedestal, thick, and clear of its faces (m).
WALL_HEIGHT = 0.06
WALL_THICKNESS = 0.02
WALL_CLEARANCE = 0.001
#: A panel is lifted this much above its walls before it travels across them (m).
WALL_LIFT = 0.02
#: The navigation keeps this much more than its hand's reach clear around a robot holding a
#: part (`ikeabot.sim.skills.navigate.occupancy`: the hand's distance + 3 cm + 5 cm margin).
HAND_CLEARANCE = 0.08
#: A panel slid onto level holes waits this far short of them (m), this high above the
#: platform (it settles onto it); its walls end `SLIDE_CUT` short of other parts' places.
SLIDE_BACK = 0.08
SLIDE_DROP = 0.002
SLIDE_CUT = 0.02
#: A robot's navigation drives its last stretch straight in (`nav_phases`' stand-off, m).
NAV_STANDOFF = 0.15
#: Two robots' base centres at least this far apart (m): the youBot's diagonal and a margin.
ROBOT_APART = float(np.hypot(*YoubotDims().base_size[:2])) + 0.1

Box = tuple[str, tuple[float, float, float], tuple[float, float, float]]


@dataclass(frozen=True)
class Staged:
    """The carried parts' start poses (world poses of their kit frames) and their stands."""

    poses: dict[str, np.ndarray]
    stands: tuple[Box, ...]


def _corners(T: np.ndarray, half, centre) -> np.ndarray:
    """The world corners of a box (`half`, `centre` in its part frame) at pose `T`."""
    corners = np.array(
        [[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float
    ) * np.asarray(half, float) + np.asarray(centre, float)
    return corners @ T[:3, :3].T + T[:3, 3]


def _world_box(T: np.ndarray, model: PartModel) -> tuple[np.ndarray, np.ndarray]:
    """The world axis-aligned bounds (low, high) of the part's box at pose `T`."""
    pts = _corners(T, model.half_extents, model.centre)
    return pts.min(axis=0), pts.max(axis=0)


def standing_normal(T: np.ndarray, model: PartModel) -> np.ndarray | None:
    """The horizontal normal of the panel's face at pose `T` when it stands (its thin axis
    within 5 degrees of horizontal), else None."""
    n = T[:3, :3][:, int(np.argmin(model.half_extents))]
    return None if abs(float(n[2])) > np.sin(np.radians(5.0)) else n / np.linalg.norm(n)


def lift_of(T: np.ndarray, model: PartModel) -> float | None:
    """How high the team lifts a panel staged at pose `T` before it travels: over its walls
    for a standing one, None for one lying flat (the skill's default)."""
    return None if standing_normal(T, model) is None else WALL_HEIGHT + WALL_LIFT


def slide_direction(bp: Blueprint, part: str, model: PartModel, final: np.ndarray, root_pose):
    """The world direction a standing panel at `final` is slid in onto its level holes
    (`ikeabot.sim.skills.slide`), or None when it is not slid."""
    if standing_normal(final, model) is None:
        return None
    axis = common_axis(hole_pairs(bp, part))
    if axis is None:
        return None
    d = root_pose[:3, :3] @ np.asarray(axis, float)
    _k, why = slide_axis(final[:3, :3], model.half_extents, d)
    return None if why is not None else d / np.linalg.norm(d)


def _stage_slid(
    bp: Blueprint,
    part: str,
    models: Mapping[str, PartModel],
    final: np.ndarray,
    d: np.ndarray,
    root_pose: np.ndarray,
) -> tuple[np.ndarray, tuple[Box, ...], np.ndarray]:
    """A slid panel's start pose (`SLIDE_BACK` short of its place along `d`), its walls,
    and the trailing end's middle there (where the pushing robot's hand takes it)."""
    model = models[part]
    half = np.asarray(model.half_extents)
    thin = int(np.argmin(half))
    start = trans(*(-d * SLIDE_BACK)) @ trans(0.0, 0.0, SLIDE_DROP) @ final
    lo, hi = _world_box(start, model)
    c = (start @ np.array([*model.centre, 1.0]))[:3]
    across = np.array([-d[1], d[0], 0.0])
    along_x = abs(float(d[0])) >= abs(float(d[1]))
    # the wall's stretch along d: the part's box, less other parts' places (and the base's)
    a_lo, a_hi = sorted((float(lo[0]), float(hi[0])) if along_x else (float(lo[1]), float(hi[1])))
    t = float(half[thin])
    off = t + WALL_CLEARANCE + WALL_THICKNESS / 2
    z0 = float(lo[2]) - SLIDE_DROP
    others = [(root_pose, box_of(bp, bp.root))] + [
        (root_pose @ bp.parts[p][1], (models[p].half_extents, models[p].centre))
        for p in models
        if p != part
    ]
    boxes: list[Box] = []
    for k, side in enumerate((-1.0, 1.0)):
        at = c + across * side * off
        band = float(at[1] if along_x else at[0])
        cuts = []
        for T, (h, ctr) in others:
            pts = _corners(T, h, ctr)
            plo, phi = pts.min(axis=0), pts.max(axis=0)
            b_lo, b_hi = (plo[1], phi[1]) if along_x else (plo[0], phi[0])
            if b_lo < band + WALL_THICKNESS / 2 and b_hi > band - WALL_THICKNESS / 2:
                s_lo, s_hi = (plo[0], phi[0]) if along_x else (plo[1], phi[1])
                cuts.append((float(s_lo) - SLIDE_CUT, float(s_hi) + SLIDE_CUT))
        for j, (u0, u1) in enumerate(spans(a_lo, a_hi, cuts, shortest=0.05)):
            mid = (u0 + u1) / 2
            cx, cy = (mid, float(at[1])) if along_x else (float(at[0]), mid)
            hx, hy = ((u1 - u0) / 2, WALL_THICKNESS / 2)
            boxes.append(
                (
                    f"stand_{part}_wall_{k}_{j}",
                    (cx, cy, z0 + WALL_HEIGHT / 2),
                    (hx, hy, WALL_HEIGHT / 2) if along_x else (hy, hx, WALL_HEIGHT / 2),
                )
            )
    k_len = int(np.argmax([abs(float(start[:3, j] @ d)) if j != thin else -1 for j in range(3)]))
    trail = c - d * float(half[k_len])
    return start, tuple(boxes), trail


def _stand_beside(
    bp: Blueprint,
    part: str,
    model: PartModel,
    final: np.ndarray,
    root_pose: np.ndarray,
    keep_clear: tuple[np.ndarray, ...] = (),
    avoid: tuple[np.ndarray, ...] = (),
    reach: float = 0.5,
) -> tuple[np.ndarray, tuple[Box, ...]]:
    """A standing panel's start pose beside its final one and its stand (see the module's
    docstring), beyond the base part and the points `keep_clear`; moved along its width
    until the robots taking its ends (their bases `reach` beyond its edges) keep
    `ROBOT_APART` from the robot spots `avoid` (the hand-off station)."""
    n = standing_normal(final, model)
    assert n is not None
    half = np.asarray(model.half_extents)
    thin = int(np.argmin(half))
    c = (final @ np.array([*model.centre, 1.0]))[:3]
    root_half, root_centre = box_of(bp, bp.root)
    root = _corners(root_pose, root_half, root_centre)
    c_root = (root_pose @ np.array([*root_centre, 1.0]))[:3]
    away = n if float((c - c_root) @ n) >= 0.0 else -n
    pts = np.vstack([root, *[p[None] for p in keep_clear]])
    beyond = max(0.0, float(np.max((pts - c) @ away)))
    shift = away * (beyond + float(half[thin]) + WALL_CLEARANCE + WALL_THICKNESS + STAND_GAP)
    # onto level holes it is set down beside them to the height it was taken at (its hands
    # are at the edge of the level reach there): its stand is as high as its place
    axis = common_axis(hole_pairs(bp, part))
    level = axis is not None and abs(float((root_pose[:3, :3] @ np.asarray(axis))[2])) < 0.01
    shift[2] = 0.0 if level else STAND_CLEARANCE
    edge = next(k for k in range(3) if k != thin and abs(float(final[2, k])) < 0.5)
    w = final[:3, edge] / np.linalg.norm(final[:3, edge])
    shift = shift + w * _slide_clear(c + shift, w, float(half[edge]) + reach, avoid)
    start = trans(*shift) @ final
    lo, _hi = _world_box(start, model)
    top = float(lo[2])
    centre = c + shift
    length = max(float(half[edge]) - OVERHANG, 0.05)
    yaw = float(np.arctan2(w[1], w[0]))
    # the boxes are axis aligned: the panel's width runs along x or y of the cell
    along_x = abs(np.cos(yaw)) >= abs(np.sin(yaw))
    t = float(half[thin])

    def box(name: str, at: np.ndarray, across: float, h: float, z: float) -> Box:
        hx, hy = (length, across) if along_x else (across, length)
        return (name, (float(at[0]), float(at[1]), z), (hx, hy, h))

    boxes = [box(f"stand_{part}", centre, t, top / 2, top / 2)]
    off = t + WALL_CLEARANCE + WALL_THICKNESS / 2
    for k, side in enumerate((-1.0, 1.0)):
        at = centre + away * side * off
        boxes.append(
            box(
                f"stand_{part}_wall_{k}",
                at,
                WALL_THICKNESS / 2,
                WALL_HEIGHT / 2,
                top + WALL_HEIGHT / 2,
            )
        )
    return start, tuple(boxes)


def _slide_clear(c: np.ndarray, w: np.ndarray, arm: float, avoid) -> float:
    """How far along `w` (the smallest move, either way, in centimetre steps up to 2 m) a
    panel centred at `c` moves so that the stances `arm` either side of it along `w` keep
    `ROBOT_APART` from every point of `avoid`."""

    def clear(m: float) -> bool:
        return all(
            float(np.linalg.norm((c + w * (m + side * at))[:2] - np.asarray(p, float)[:2]))
            >= ROBOT_APART
            for p in avoid
            for side in (-1.0, 1.0)
            for at in (arm, arm + NAV_STANDOFF)  # the stance and where its straight drive begins
        )

    for k in range(201):
        for m in (k * 0.01, -k * 0.01):
            if clear(m):
                return m
    return 0.0


def stage_carried(
    bp: Blueprint,
    models: Mapping[str, PartModel],
    carried: Iterable[str],
    root_pose: np.ndarray,
    x_edge: float,
    side_y: float,
    robot_width: float,
    reach: float,
    avoid: tuple[np.ndarray, ...] = (),
) -> Staged:
    """Stands for the `carried` parts, the first beyond the room a robot needs to work at
    the base part's free end (its platform edge at `x_edge`; the robot stands `reach` beyond
    the holes there and, holding a part, the navigation keeps as much again clear around
    it), each part as it lies at its blueprint pose; moved towards +y until it is clear of
    the lanes of the robots working at the free end (the base part's sides at y = +-`side_y`
    and a robot's width), away from the delivery lane at -y. A standing panel's stand keeps
    the robots taking it clear of the robot spots `avoid` (the hand-off station)."""
    poses: dict[str, np.ndarray] = {}
    stands: list[Box] = []
    x = x_edge + 2 * reach + HAND_CLEARANCE + STAND_GAP
    # panels slid onto level holes wait in line with them; the pushing robot's base (its
    # hand `reach` ahead of its centre) is kept clear of the other stands
    # (it drives its last `NAV_STANDOFF` straight in: that stretch is kept clear too)
    # and the stretch it drives back out along once it lets go (`LEAVE`)
    rear = reach + max(NAV_STANDOFF, LEAVE) + YoubotDims().base_size[0] / 2 + HAND_CLEARANCE
    rear += STAND_GAP
    keep: list[np.ndarray] = []
    for part in sorted(carried):
        final = root_pose @ bp.parts[part][1]
        d = slide_direction(bp, part, models[part], final, root_pose)
        if d is not None:
            poses[part], boxes, trail = _stage_slid(bp, part, models, final, d, root_pose)
            stands.extend(boxes)
            for s in (-1.0, 1.0):  # the base's rear corners
                side = np.array([-d[1], d[0], 0.0]) * s * (robot_width / 2 + HAND_CLEARANCE)
                keep.append(trail - d * rear + side)
    for part in sorted(carried):
        final = root_pose @ bp.parts[part][1]
        if part in poses:
            continue
        if standing_normal(final, models[part]) is not None:
            poses[part], boxes = _stand_beside(
                bp, part, models[part], final, root_pose, tuple(keep), avoid, reach
            )
            stands.extend(boxes)
            continue
        lo, hi = _world_box(final, models[part])
        half = (hi - lo) / 2
        stand_half = np.array([min(STAND_DEPTH / 2, half[0]), max(half[1] - OVERHANG, 0.05)])
        cx = x + half[0]
        cy = max(float(lo[1] + half[1]), side_y + robot_width + STAND_GAP + half[1])
        top = float(lo[2]) + STAND_CLEARANCE
        shift = trans(cx - float(lo[0] + half[0]), cy - float(lo[1] + half[1]), STAND_CLEARANCE)
        poses[part] = shift @ final
        stands.append(
            (
                f"stand_{part}",
                (cx, cy, top / 2),
                (float(stand_half[0]), float(stand_half[1]), top / 2),
            )
        )
        x = cx + half[0] + STAND_GAP
    return Staged(poses, tuple(stands))
