"""What the simulated robots can build, checked before any simulation.

`part_model(bp, part)` reads a part's geometry from the kit as the skills need it: one box,
its long axis, the hole at the centre of one end pointing along that axis, its width across
the gripper and its mass. `check_buildable(bp, steps)` goes through the blueprint and the
recipe and stops a kit the robots cannot build with a `BackendError` (exit 3) that names the
part and the limit it exceeds: a part wider than the gripper opens, heavier than the arm
lifts, a join no skill performs (a dowel press-fit, a part placed on several partners at
once), or a recipe action no skill executes.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ikeabot.demo.blueprint import Blueprint
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError, Problem
from ikeabot.robot.youbot import FINGER_GAP_CLOSED, FINGER_TRAVEL
from ikeabot.sim.bodies import mass_properties

#: The youBot gripper's widest opening between the pads (m).
GRIPPER_OPENING = FINGER_GAP_CLOSED + 2 * FINGER_TRAVEL
#: The skills open the pads this much wider than the part before they close on it (m).
GRASP_CLEARANCE = 0.024
#: The youBot arm's rated payload (kg).
ARM_PAYLOAD = 0.5
#: Density of the kit's parts when the kit gives no mass (kg/m^3, particle board / pine).
DENSITY = 450.0
#: Simulated masses are the kit's times this (as in docs/robots.md: the real table exceeds
#: the two youBots' payload; the flip's hinge carries the rest, as the paper's platform did).
MASS_SCALE = 0.1
#: Fasteners the skills can drive, by the word in the kit's fastener name (the kit format
#: names fasteners but gives no kind): a screw or bolt turned by the Torq tool.
SCREW_WORDS = ("screw", "bolt")
#: Recipe action kinds a skill executes (`team` is the blueprint's flip).
SKILL_KINDS = ("pick_up", "hand_off", "place", "take_tool", "screw", "dock_tool", "team")


@dataclass(frozen=True)
class PartModel:
    """One box part as the skills see it.

    `bar_in_part` maps the skills' bar frame (x along the bar from the hole end, the box in
    [0, length] x [0, width] x [0, depth]) into the kit's part frame.
    """

    name: str
    half_extents: tuple[float, float, float]  # in the part frame
    centre: np.ndarray  # box centre in the part frame
    mass: float  # simulated (scaled) mass, kg
    bar_in_part: np.ndarray | None  # None: not a bar with a hole at an end
    length: float
    width: float  # across the gripper (the smaller cross-section side)
    depth: float


def cannot_build(message: str, where: str, *notes: str) -> BackendError:
    return BackendError(Problem(message, where, exit_code=EXIT_CANNOT_BUILD, notes=notes))


def box_of(bp: Blueprint, part: str) -> tuple[np.ndarray, np.ndarray]:
    """Half extents and centre of the part's box; for a part of other shapes (cylinders,
    spheres, meshes, several), of its bounding box (the world builds the shapes themselves,
    `ikeabot.sim.bodies`; the skills see the bounding box: a round leg as a bar)."""
    ptype = bp.part_type(part)
    if len(ptype.shapes) != 1 or ptype.shapes[0].kind != "box":
        lo, hi = ptype.bounds()
        return (hi - lo) / 2, (hi + lo) / 2
    shape = ptype.shapes[0]
    if not np.allclose(np.abs(shape.transform[:3, :3]), np.eye(3), atol=1e-6):
        raise cannot_build(
            "its box is turned in its part frame; the simulated cell needs axis-aligned boxes",
            f"part `{part}`",
        )
    half = np.abs(shape.transform[:3, :3]) @ np.asarray(shape.half_extents, float)
    return half, np.asarray(shape.transform[:3, 3], float)


def part_model(bp: Blueprint, part: str) -> PartModel:
    """The part's box, mass and, for a bar with a hole at the centre of an end, its bar frame."""
    half, centre = box_of(bp, part)
    mass = mass_properties(bp.part_type(part).shapes).volume * DENSITY * MASS_SCALE
    axis = int(np.argmax(half))
    others = sorted((k for k in range(3) if k != axis), key=lambda k: half[k])
    length = 2 * float(half[axis])
    bar = None
    for hole in bp.part_type(part).holes:
        bar = _bar_frame(hole, half, centre, axis, others)
        if bar is not None:
            break
    return PartModel(
        part,
        tuple(float(h) for h in half),
        centre,
        mass,
        bar,
        length,
        2 * float(half[others[0]]),
        2 * float(half[others[1]]),
    )


def _bar_frame(hole, half: np.ndarray, centre: np.ndarray, axis: int, others: list[int]):
    """The bar frame of a box whose `hole` opens at the centre of an end along `axis`: x
    along the bar from the hole end, y across its narrower side, the box in the positive
    octant; None when the hole is elsewhere."""
    pos, d = np.asarray(hole.position, float), np.asarray(hole.direction, float)
    if any(abs(pos[k] - centre[k]) > 1e-6 for k in others):
        return None
    for sign in (1.0, -1.0):
        end = centre[axis] - sign * half[axis]
        if abs(pos[axis] - end) < 1e-6 and d[axis] * sign > 0.999:
            x, y = np.zeros(3), np.zeros(3)
            x[axis], y[others[0]] = sign, 1.0
            R = np.column_stack([x, y, np.cross(x, y)])
            T = np.eye(4)
            T[:3, :3] = R
            T[:3, 3] = centre - R @ (np.abs(R.T) @ half)
            return T
    return None


def _joins_of(bp: Blueprint, part: str):
    return [j for j in bp.joins if part in (j.a_part, j.b_part)]


def check_part(bp: Blueprint, part: str) -> PartModel:
    """Why the robots cannot fetch, place and fasten `part` (raised), or its model."""
    where = f"part `{part}`"
    joins = _joins_of(bp, part)
    partners = sorted({j.a_part if j.b_part == part else j.b_part for j in joins})
    if len(joins) != 1 or partners != [bp.root]:
        raise cannot_build(
            f"it joins {', '.join(f'`{p}`' for p in partners)} through {len(joins)} holes; the "
            f"simulated skills place a part into one hole of the base part `{bp.root}` only",
            where,
            "placing a part on several partners at once is not simulated yet (issue 8)",
        )
    (join,) = joins
    if not any(word in join.fastener.lower() for word in SCREW_WORDS):
        raise cannot_build(
            f"it is joined to `{bp.root}` by a `{join.fastener}`; the simulated skills turn "
            f"screws and bolts, and no skill press-fits a `{join.fastener}` yet",
            where,
        )
    model = part_model(bp, part)
    if model.bar_in_part is None:
        raise cannot_build(
            "it is not a bar with its hole at the centre of one end along its length; the "
            "skills grasp a part about its long axis",
            where,
        )
    widest = GRIPPER_OPENING - GRASP_CLEARANCE
    if model.width > widest + 1e-9:
        raise cannot_build(
            f"it is {model.width * 1000:.0f} mm across, wider than the youBot gripper takes "
            f"({GRIPPER_OPENING * 1000:.0f} mm opening less {GRASP_CLEARANCE * 1000:.0f} mm "
            f"clearance = {widest * 1000:.0f} mm)",
            where,
        )
    if model.mass > ARM_PAYLOAD:
        raise cannot_build(
            f"it weighs {model.mass:.2f} kg in simulation, more than the youBot arm's "
            f"{ARM_PAYLOAD:g} kg payload",
            where,
        )
    return model


def check_buildable(bp: Blueprint, steps: Iterable) -> dict[str, PartModel]:
    """Every moved part's model, or a BackendError (exit 3) naming what cannot be built."""
    steps = list(steps)
    unknown = sorted({s.action for s in steps if bp.kinds.get(s.action) not in SKILL_KINDS})
    if unknown:
        raise cannot_build(
            f"the recipe uses actions no skill executes: {', '.join(unknown)}", "recipe"
        )
    box_of(bp, bp.root)
    return {p: check_part(bp, p) for p in bp.parts if p != bp.root}
