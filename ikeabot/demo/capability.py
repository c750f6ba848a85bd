"""What the simulated robots can build, checked before any simulation.

`part_model(bp, part)` reads a part's geometry from the kit as the skills need it: one box,
its mass, the grasp its shape allows (`choose_grasp`: a bar about its long axis, a panel at
the middle of its longer edge, pads across its thickness) and, for a bar with a hole at the
centre of one end, its bar frame. `check_buildable(bp, steps)` goes through the blueprint
and the recipe and stops a kit the robots cannot build with a `BackendError` (exit 3) that
names the part and the limit: thinner side wider than the gripper opens, heavier than one
arm lifts (or, for a part the blueprint gives a team carry, than two arms: each takes
half), a weight whose moment the wrist cannot hold with the hand's own (`level_wrist_load`),
a fastener no skill joins, a join no simulated skill performs (a bar or a screwed panel
through several holes, a panel that is not standing on parallel holes from above:
`ikeabot/demo/panel.py`), or a recipe action no skill executes.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, replace

import numpy as np

from ikeabot.blueprint.fasteners import fastener_kind
from ikeabot.blueprint.lift import (
    ARM_PAYLOAD,
    PAD_INSET,
    TEAM_ARMS,
    Grasp,
    choose_grasp,
    load_for,
    placed_axis,
    simulated_mass,
    wrist_model,
)
from ikeabot.blueprint.upright import NORMALS, base_to_work, joined_face
from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.panel import PanelGrasp, hole_pairs, panel_grasp, work_frame
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError, Problem
from ikeabot.robot.youbot import FINGER_GAP_CLOSED, FINGER_TRAVEL
from ikeabot.sim.joins import common_axis
from ikeabot.sim.skills.slide import slide_axis
from ikeabot.transforms import inv

#: The youBot gripper's widest opening between the pads (m).
GRIPPER_OPENING = FINGER_GAP_CLOSED + 2 * FINGER_TRAVEL
#: The skills open the pads this much wider than the part before they close on it (m).
GRASP_CLEARANCE = 0.024
#: A bar's hole may be drilled this far (deg) off the normal of the face it opens on.
MAX_HOLE_TILT_DEG = 1.0
#: Recipe action kinds a skill executes (`team` is the blueprint's flip; `press_fit` pushes
#: a placed dowel home; `place_joins` puts a panel onto several holes at once; `carry_place`
#: is two robots carrying a heavy panel onto its holes, `slide_place` one pushing it).
SKILL_KINDS = (
    "pick_up",
    "hand_off",
    "place",
    "place_joins",
    "take_tool",
    "screw",
    "press_fit",
    "dock_tool",
    "team",
    "carry_place",
    "slide_place",
)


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
    grasp: Grasp
    #: For a panel placed through several holes at once: its edges and grasp (`panel.py`).
    panel: PanelGrasp | None = None


def level_wrist_load() -> tuple[float, float]:
    """The gravity torque (N m) on the youBot's wrist pitch (arm_joint_4) from the hand alone
    when the gripper points level, and how far (m) ahead of that joint the TCP is then
    (`ikeabot.blueprint.lift.wrist_model`)."""
    wrist = wrist_model()
    return wrist.hand, wrist.tcp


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
    mass = simulated_mass(bp.part_type(part).shapes)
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
        choose_grasp(half),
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


def check_part(bp: Blueprint, part: str, work: np.ndarray | None = None) -> PartModel:
    """Why the robots cannot fetch, place and fasten `part` (raised), or its model.

    The limits of the arm and gripper come first (they hold whatever skills are added),
    then what the joins need of the skills. `work` is the base part's work frame in the
    cell (`ikeabot.demo.orientation`; None: its joined face up)."""
    work = _base_work_frame(bp) if work is None else work
    where = f"part `{part}`"
    joins = _joins_of(bp, part)
    for join in joins:
        if fastener_kind(bp.kit, join.fastener) is None:
            raise cannot_build(
                f"it is joined by a `{join.fastener}`, a fastener no skill joins (the skills "
                "turn screws and bolts and press dowels; a kit may say which in attach_kinds:)",
                where,
            )
    model = part_model(bp, part)
    grasp = model.grasp
    widest = GRIPPER_OPENING - GRASP_CLEARANCE
    if grasp.width > widest + 1e-9:
        shape = "across" if grasp.kind == "bar" else "thick"
        raise cannot_build(
            f"it is {grasp.width * 1000:.0f} mm {shape} at its thinnest, wider than the youBot "
            f"gripper takes ({GRIPPER_OPENING * 1000:.0f} mm opening less "
            f"{GRASP_CLEARANCE * 1000:.0f} mm clearance = {widest * 1000:.0f} mm)",
            where,
        )
    carried = part in bp.carried
    up = placed_axis(bp.part_type(part), [j.join.b.hole for j in joins if j.b_part == part])
    if carried:
        _check_carried(model, up, where)
    _check_load(bp, part, model, up, where, carried)
    moved_by = [j for j in joins if j.b_part == part]
    onto = sorted({j.a_part for j in moved_by})
    several = _placed_whole(bp, part, model)
    if not several and onto != [bp.root]:
        _check_from_above(bp, part, moved_by[0], where, work)
    if several and not carried:
        model = _panel_model(bp, part, model, where, work)
    elif carried and up is not None and up != model.grasp.axis:
        model = _standing_carried(bp, part, model, work)
    screwed = [j for j in moved_by if fastener_kind(bp.kit, j.fastener) != "press_fit"]
    if several and screwed:
        _check_fasteners(bp, part, where, work)
    pressed = [j for j in moved_by if fastener_kind(bp.kit, j.fastener) == "press_fit"]
    if pressed and "press_fit" not in SKILL_KINDS:
        raise cannot_build(
            f"it is joined to `{pressed[0].a_part}` by a `{pressed[0].fastener}`, which is "
            "pressed home; the press-fit skill is not in the simulated cell yet",
            where,
        )
    if carried or _lying(bp, work):
        _check_lowered(bp, part, where, work, carried)
    if not several and not carried and model.bar_in_part is None:
        raise cannot_build(
            "it is not a bar with its hole at the centre of one end along its length; the "
            "simulated place skill puts a bar's end into its hole",
            where,
        )
    if not several and not carried:
        _check_square_to_face(bp, moved_by[0], where)
    return model


def _check_square_to_face(bp: Blueprint, join, where: str) -> None:
    """Refuses a bar whose hole is drilled off the normal of the face it opens on (a splayed
    leg): the hand-off and the place hold a bar square to its face."""
    d = np.asarray(bp.part_type(join.a_part).holes[join.join.a.hole].direction, float)
    tilt = math.degrees(math.acos(min(1.0, float(np.abs(d).max() / np.linalg.norm(d)))))
    if tilt > MAX_HOLE_TILT_DEG:
        raise cannot_build(
            f"its hole in `{join.a_part}` is drilled {tilt:.1f} deg off the normal of the face "
            f"it opens on; the hand-off and the place skill hold a bar square to its face "
            f"(within {MAX_HOLE_TILT_DEG:.0f} deg)",
            where,
        )


def _placed_whole(bp: Blueprint, part: str, model: PartModel) -> bool:
    """Whether `part` goes onto its holes whole (PlaceJoins, a panel), not into one hole (a
    bar into a hole of the base part or of a part placed before it)."""
    moved_by = [j for j in bp.joins if j.b_part == part]
    onto = sorted({j.a_part for j in moved_by})
    return len(moved_by) != 1 or (onto != [bp.root] and model.grasp.kind == "panel_edge")


def fastened_panels(bp: Blueprint) -> tuple[str, ...]:
    """The parts the fasten skill drives home (`_check_fasteners`): placed whole onto their
    holes and screwed, in the blueprint's part order."""
    out = []
    for part in bp.parts:
        moved_by = [j for j in bp.joins if j.b_part == part]
        screwed = any(fastener_kind(bp.kit, j.fastener) != "press_fit" for j in moved_by)
        if part != bp.root and screwed and _placed_whole(bp, part, part_model(bp, part)):
            out.append(part)
    return tuple(out)


def _check_fasteners(bp: Blueprint, part: str, where: str, work: np.ndarray) -> None:
    """A panel's screws and cam bolts are driven by the fasten skill from their head side
    (`ikeabot.demo.panel_fasteners`): raised when a head has no side to drive it from or
    faces the platform as the assembly is built."""
    from ikeabot.demo.panel_fasteners import panel_fasteners, reach_problem

    fasteners = panel_fasteners(bp, part, work)
    why = fasteners if isinstance(fasteners, str) else reach_problem(bp, fasteners, work)
    if why is not None:
        raise cannot_build(why, where)


def _check_from_above(bp: Blueprint, part: str, join, where: str, work: np.ndarray) -> None:
    """A bar goes into a hole of a part placed before it upright, from above, as the
    assembly is built (the base part's work frame): the partner hole must point down
    (raised otherwise)."""
    hole = bp.part_type(join.a_part).holes[join.join.a.hole]
    T = base_to_work(work) @ bp.parts[join.a_part][1]
    d = T[:3, :3] @ np.asarray(hole.direction, float)
    if float(d[2]) > -0.999 * float(np.linalg.norm(d)):
        raise cannot_build(
            f"it goes into a hole of `{join.a_part}`, a part placed before it, that does not "
            "open upwards as the assembly is built; the cell puts a bar into a hole from above",
            where,
        )


def _base_work_frame(bp: Blueprint):
    """The base part's work frame (the face its parts join turned up), or why the cell cannot
    lay it (raised)."""
    work = work_frame(bp, box_of(bp, bp.root)[1])
    if work is None:
        raise cannot_build(
            "its parts join it on several faces; the cell lays the base part with the one "
            "face its parts join facing up",
            f"part `{bp.root}`",
        )
    return work


def _check_lowered(bp: Blueprint, part: str, where: str, work: np.ndarray, carried: bool) -> None:
    """Parts go onto their holes from above: two robots lower a carried panel (`CarryPlace`),
    one robot puts a bar in. The holes a part goes onto must point down as the assembly is
    built (raised otherwise: a bookshelf's shelf goes onto its dowels sideways with the base
    side panel lying on its back)."""
    axis = common_axis(hole_pairs(bp, part))
    if axis is None:
        return  # several ways: refused by the carry's and the panel's own checks
    d = inv(work)[:3, :3] @ np.asarray(axis, float)
    if float(d[2]) <= -0.999:
        return
    if carried and _slides_or_crosses(bp, part, work, d) is None:
        return
    way = "sideways" if abs(float(d[2])) < 0.001 else "upwards or at a slant"
    how = "two robots carry it and lower it" if carried else "the cell puts it"
    skill = "slides a carried panel" if carried else "puts a part"
    notes = (
        ()
        if not carried
        else (f"it cannot be slid onto them: {_slides_or_crosses(bp, part, work, d)}",)
    )
    raise cannot_build(
        f"{how} onto its holes from above, but it goes onto them {way} with the base part "
        f"`{bp.root}` {_laid(bp, work)}; the cell has no skill that {skill} onto level holes",
        where,
        *notes,
    )


def _slides_or_crosses(bp: Blueprint, part: str, work: np.ndarray, d: np.ndarray) -> str | None:
    """Why a carried panel cannot go onto level holes (world direction `d` as the assembly is
    built), or None: standing on an edge, it is pushed along the platform onto holes along
    its length (`ikeabot.sim.skills.slide`), or carried by its upright side edges onto holes
    across its face (`ikeabot.sim.skills.carry.across_face`)."""
    half, _centre = box_of(bp, part)
    R = inv(work)[:3, :3] @ bp.parts[part][1][:3, :3]  # the part in the cell's axes
    n = R[:, int(np.argmin(half))]
    if abs(float(n[2])) < 0.087 and abs(float(n @ d)) > 0.996:
        return None
    _k, why = slide_axis(R, half, d)
    return why


def _laid(bp: Blueprint, work: np.ndarray) -> str:
    """How the base part lies in `work`, for messages."""
    face = joined_face(bp.assembly)
    if not _lying(bp, work):
        return f"lying with its joined {face} face up"
    return (
        f"on its side, its joined {face} face level (the way up in which every panel is "
        "within the youBot's level reach, `ikeabot.demo.orientation`)"
    )


def _lying(bp: Blueprint, work: np.ndarray) -> bool:
    """Whether the base part's joined face is level in `work` (built on its back or side)."""
    face = joined_face(bp.assembly)
    if face is None:
        return False
    n = inv(work)[:3, :3] @ np.asarray(NORMALS[face], float)
    return abs(float(n[2])) < 0.999


def _panel_model(
    bp: Blueprint, part: str, model: PartModel, where: str, work: np.ndarray
) -> PartModel:
    """The model of a part placed through several holes at once, with its panel grasp, or
    why the cell cannot place it (raised)."""
    half, centre = box_of(bp, part)
    if model.grasp.kind != "panel_edge":
        raise cannot_build(
            "it is a bar placed through several holes at once; the cell places a bar into "
            "one hole and takes a panel by its edge to place it onto several",
            where,
        )
    grasp = panel_grasp(bp, part, hole_pairs(bp, part), half, centre, work)
    if isinstance(grasp, str):
        raise cannot_build(grasp, where)
    return replace(model, panel=grasp)


def _standing_carried(bp: Blueprint, part: str, model: PartModel, work: np.ndarray) -> PartModel:
    """A standing panel two robots carry, with its panel grasp (its edges, by which it is
    pressed or screwed once it is on its holes), or why the cell cannot stand it on the base
    part (raised); as it is when the cell takes it by no side edge."""
    half, centre = box_of(bp, part)
    grasp = panel_grasp(bp, part, hole_pairs(bp, part), half, centre, work)
    return model if isinstance(grasp, str) else replace(model, panel=grasp)


def _check_carried(model: PartModel, up: int | None, where: str) -> None:
    """A team carry holds a panel at two opposite edges, lying flat or standing as it stands
    built, and lowers it along the holes it is placed by: those must be parallel and along a
    side of its box (raised otherwise)."""
    if model.grasp.kind != "panel_edge" or up is None:
        raise cannot_build(
            f"one arm cannot lift it ({model.mass:.2f} kg in simulation), and two robots carry "
            "only a panel, held at two opposite edges and lowered onto holes that run along one "
            "side of its box",
            where,
        )


def _check_load(
    bp: Blueprint, part: str, model: PartModel, up: int | None, where: str, carried: bool
) -> None:
    """Why the arms cannot lift the part (raised): one arm, or for a part the blueprint gives
    a team carry (`Blueprint.carried`) two arms at opposite edges of a panel, each taking half
    its weight. The rule is the blueprint's (`ikeabot.blueprint.lift.Load.fits`): the share
    within the arm's payload, the hand's and the share's torque within the wrist's effort."""
    arms = TEAM_ARMS if carried else 1
    wrist = wrist_model()
    load = load_for(bp.part_type(part), up, arms, wrist)
    team = load_for(bp.part_type(part), up, TEAM_ARMS, wrist)
    notes = ()
    if not carried and team.fits():
        notes = ("two youBots could carry it together; the blueprint gives it no team carry",)
    if load.over_payload():
        limit = (
            f"{TEAM_ARMS} youBot arms' {TEAM_ARMS * ARM_PAYLOAD:g} kg payload "
            f"({ARM_PAYLOAD:g} kg each)"
            if carried
            else f"the youBot arm's {ARM_PAYLOAD:g} kg payload"
        )
        raise cannot_build(
            f"it weighs {model.mass:.2f} kg in simulation, more than {limit}", where, *notes
        )
    if load.over_wrist():
        if carried:
            held = (
                f"shared by {arms} arms at opposite edges, each share pulls "
                f"{load.moment():.2f} N m about its pads ({PAD_INSET * 1000:.0f} mm in)"
            )
        else:
            held = (
                f"held {'at an edge' if model.grasp.kind == 'panel_edge' else 'level'}, "
                f"{load.lever * 1000:.0f} mm from its centre of mass, its weight pulls "
                f"{load.wrist_torque() - wrist.hand:.2f} N m about the wrist pitch "
                f"({wrist.tcp * 1000:.0f} mm behind the gripper)"
            )
        raise cannot_build(
            f"{held}; with the hand's own {wrist.hand:.2f} N m when level that is "
            f"{load.wrist_torque():.2f} N m, more than the youBot wrist's "
            f"{wrist.effort:g} N m (arm_joint_4)",
            where,
            *notes,
        )


def check_buildable(
    bp: Blueprint, steps: Iterable, work: np.ndarray | None = None
) -> dict[str, PartModel]:
    """Every moved part's model, or a BackendError (exit 3) naming what cannot be built:
    first any part beyond the robots (in placement order), then any recipe action no
    skill executes. `work`: the base part's work frame (as `check_part`)."""
    steps = list(steps)
    box_of(bp, bp.root)
    order = [m.part for m in bp.assembly.matings[1:]]
    models = {p: check_part(bp, p, work) for p in order}
    unknown = sorted({s.action for s in steps if bp.kinds.get(s.action) not in SKILL_KINDS})
    if unknown:
        raise cannot_build(
            f"the recipe uses actions no skill executes: {', '.join(unknown)}", "recipe"
        )
    return models
