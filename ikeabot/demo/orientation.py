"""Which way up the cell builds an assembly: the base part's work frame, from geometry and reach.

The base part may lie with the face its parts join up (as the cell has always built: the
Lack's top upside down, a shelf's bottom board) or lying with that face level, on one of the
faces beside it (a bookshelf on its back: the side panels and shelves stand on their long
edges, 0.28 m tall; `ikeabot.blueprint.upright.work_frames`). For each way, `grasp_needs`
lists how high a hand must be, level, to carry, place and press each panel at its blueprint
pose with the base part on the platform: a panel two robots carry at its centre (flat or
standing, `ikeabot.sim.skills.carry`), a panel one robot places through several holes at its
grasp on an upright edge (`ikeabot.demo.panel`). `choose_orientation` takes the first way in
which every such hand is within the youBot's level reach (`ikeabot.demo.reach`, from the
kinematic model), every screw can be driven and every part passes its capability check
(`part_refusal`), so a kit that fits joined face up keeps that frame; an assembly the team
action turns over is built joined face up (the flip turns it about a hinge of that face: its
lying ways are weighed for the refusal's notes but do not fit).
A way is open only if every screw the fasten skill drives (`fastened_panels`) has its head
on a face that does not face down onto the platform (`reach_problem`): a screw driven
upwards has no robot under it; and if an arm pose holds the Torq ring on every head, the
base part on the platform (`ring_problem`, `unreachable_ring`: level, from above, or level
with the wrist rolled a quarter turn). When no way fits, exit 3 names the part and the height (or
the screw) in the first way, and what stops the others; stopped by a screw, it also says how
the screws would fare built standing on the floor with the base part on top, and which part
would have nothing to rest on there and the jigs that would hold it (`on_the_floor`: a way
the cell does not build, the base part going on last). Bars are placed into one hole each
and checked by the place skill's own reach (the executor's `level_height` at the place
reach).
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, replace

import numpy as np

from ikeabot.blueprint.upright import WorkFrame, work_frames
from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import box_of, cannot_build, check_part, fastened_panels, part_model
from ikeabot.demo.floor_build import floor_build
from ikeabot.demo.panel import MAX_GRASP_RISE
from ikeabot.demo.panel_fasteners import panel_fasteners, reach_problem, unreachable_ring
from ikeabot.demo.reach import level_reach_height
from ikeabot.problems import BackendError
from ikeabot.transforms import inv, trans

#: Why a kit with a team action is built with the base part's joined face up (a note).
TURNED = (
    "the team action turns the assembly over about a hinge of the base part's joined "
    "face, so the cell builds it with that face up"
)


@dataclass(frozen=True)
class Need:
    """A level hand the build needs: the part, the hand's height above the floor (m), how it
    holds the part there (a phrase: "two robots carry it flat ...")."""

    part: str
    height: float
    how: str


@dataclass(frozen=True)
class Orientation:
    """The way the cell lays the base part (`frame`), the hands it needs (`grasp_needs`) and
    the level reach (m) they were checked against: None when no panel is held level (the
    reach is then never computed, a few CPU seconds of IK). `stuck`: the part and why a
    screw into it cannot be driven this way up (`fastener_problem`), or None."""

    frame: WorkFrame
    reach: float | None
    needs: tuple[Need, ...]
    stuck: tuple[str, str] | None = None
    #: Built this way (lying) the team action could not right the assembly (`TURNED`).
    unturned: bool = False
    #: The first part the capability checks refuse this way up, and why (`part_refusal`).
    refused: tuple[str, str] | None = None

    @property
    def work(self) -> np.ndarray:
        """The work frame in the base part's frame (`ikeabot.demo.cell.Layout.work`)."""
        return self.frame.frame

    def over(self) -> tuple[Need, ...]:
        """The needs beyond the reach, highest first."""
        reach = self.reach
        if reach is None:
            return ()
        return tuple(sorted((n for n in self.needs if n.height > reach), key=lambda n: -n.height))

    @property
    def fits(self) -> bool:
        """Whether every hand is within the reach, every screw head can be driven and the
        team action (if any) rights the assembly built this way."""
        return self.stuck is None and not self.over() and not self.unturned

    def why_not(self) -> str:
        """What stops this way, for messages (it does not fit, or a part is refused)."""
        why = []
        if self.unturned:
            why.append(
                "the team action could not stand it up (the flip turns the assembly about a "
                "hinge of the base part's joined face, which is level this way)"
            )
        if self.stuck is not None:
            why.append(f"a screw into `{self.stuck[0]}` could not be driven ({self.stuck[1]})")
        if self.over():
            first = self.over()[0]
            why.append(f"`{first.part}` would be held {first.height:.2f} m up")
        if self.refused is not None:
            why.append(f"`{self.refused[0]}` is refused: {self.refused[1]}")
        return "; ".join(why)


def _moved_by(bp: Blueprint, part: str) -> int:
    return sum(1 for j in bp.joins if j.b_part == part)


def grasp_needs(bp: Blueprint, frame: WorkFrame, platform_height: float) -> tuple[Need, ...]:
    """How high each panel is held, level, with the base part lying as `frame` says on the
    platform (`platform_height`), in the blueprint's part order."""
    half, centre = box_of(bp, bp.root)
    R = frame.frame[:3, :3]
    z_axis = R[:, 2]  # the cell's up, in the base part's frame
    lowest = platform_height + float(np.abs(z_axis) @ half)  # the base box's centre height

    def height(points: np.ndarray) -> np.ndarray:
        return lowest + (points - centre) @ z_axis

    out = []
    for part, (_, T) in bp.parts.items():
        if part == bp.root:
            continue
        model = part_model(bp, part)
        if model.grasp.kind != "panel_edge":
            continue  # a bar: the place skill checks its reach at the hole
        h, c = np.asarray(model.half_extents), np.asarray(model.centre)
        pts = bp.part_type(part).corners() @ T[:3, :3].T + T[:3, 3]
        mid = float(height((T @ np.array([*c, 1.0]))[:3][None])[0])
        thin_up = abs(float(z_axis @ T[:3, :3][:, int(np.argmin(h))])) > 0.99
        if part in bp.carried:
            how = (
                "two robots carry it flat with their hands level and set it down"
                if thin_up
                else "two robots carry it standing, by its upright edges, their hands level"
            )
            out.append(Need(part, mid, how))
        elif _moved_by(bp, part) > 1:
            zs = height(pts)
            rise = min(float(zs.max() - zs.min()) / 2, MAX_GRASP_RISE)
            how = "one robot places it by an upright edge, its hand level"
            out.append(Need(part, float(zs.min()) + rise, how))
    return tuple(out)


def fastener_problem(bp: Blueprint, frame: WorkFrame) -> tuple[str, str] | None:
    """The first panel (`fastened_panels`) a screw or cam of which no robot can drive with the
    base part laid as `frame` says, and why (`panel_fasteners`, `reach_problem`), or None."""
    for part in fastened_panels(bp):
        fasteners = panel_fasteners(bp, part, frame.frame)
        why = fasteners if isinstance(fasteners, str) else reach_problem(bp, fasteners, frame.frame)
        if why is not None:
            return part, why
    return None


def ring_problem(bp: Blueprint, frame: WorkFrame, platform_height: float) -> tuple[str, str] | None:
    """The first panel whose Torq ring no arm pose holds with the base part laid as `frame`
    says on the platform (`platform_height`), and why (`unreachable_ring`), or None. Only
    heights matter: the base part's box sits on the platform, its centre where
    `grasp_needs` puts it."""
    panels = fastened_panels(bp)
    if not panels:
        return None
    half, centre = box_of(bp, bp.root)
    to_work = inv(frame.frame)
    z_axis = frame.frame[:3, 2]
    lowest = platform_height + float(np.abs(z_axis) @ half)
    lift = lowest - float((to_work @ np.array([*centre, 1.0]))[2])
    return unreachable_ring(bp, panels, trans(0.0, 0.0, lift) @ to_work, frame.frame)


def on_the_floor(bp: Blueprint) -> str:
    """How the assembly would fare built standing on the floor on the parts joined to the
    base part, the base part on top, its joined face down (a way the cell does not build: it
    lays the base part first; `ikeabot.demo.floor_build`): the first Torq ring no arm pose
    holds there, or that every one is held; the first part with nothing to rest on in the
    blueprint's order with the base part last, and the jigs that would hold it. For a
    refusal's notes."""
    return floor_build(bp).describe()


def part_refusals(bp: Blueprint, frame: WorkFrame) -> Iterator[tuple[str, str]]:
    """The parts, in placing order, that the capability checks (`check_part`) refuse with the
    base part laid as `frame` says, each with why."""
    for mating in bp.assembly.matings[1:]:
        try:
            check_part(bp, mating.part, frame.frame)
        except BackendError as err:
            yield mating.part, err.problem.message


def part_refusal(bp: Blueprint, frame: WorkFrame) -> tuple[str, str] | None:
    """The first of `part_refusals`, or None when every part passes."""
    return next(part_refusals(bp, frame), None)


def choose_orientation(bp: Blueprint, platform_height: float) -> Orientation:
    """The first of the base part's work frames (`work_frames`) in which every panel is held
    within the level reach, every screw can be driven (its head on a face not down, its ring
    within an arm pose, `ring_problem`), the team action can right the assembly (only built
    with its joined face up: the flip's turns are about a hinge of that face) and every part
    passes the capability checks (`part_refusal`). When the only ways that pass the first
    three fail a part's check, the first of them (`plan_layout` then names the part). A
    BackendError (exit 3) when none does, naming what stops the first way and, in notes, the
    others and the floor (`on_the_floor`), or when its parts join it on several faces (no
    frame at all)."""
    _, centre = box_of(bp, bp.root)
    frames = work_frames(bp.assembly, centre)
    if not frames:
        raise cannot_build(
            "its parts join it on several faces; the cell lays the base part with the one "
            "face its parts join facing up, or with that face level",
            f"part `{bp.root}`",
        )
    reach: float | None = None  # computed once a panel needs it (IK, a few CPU seconds)
    tried: list[Orientation] = []
    first_fit: Orientation | None = None
    for frame in frames:
        needs = grasp_needs(bp, frame, platform_height)
        if needs and reach is None:
            reach = level_reach_height()
        unturned = bool(bp.team_action) and frame.lying
        o = Orientation(frame, reach if needs else None, needs, fastener_problem(bp, frame))
        o = replace(o, unturned=unturned)
        if o.fits or (unturned and o.stuck is None and not o.over()):
            o = replace(o, stuck=ring_problem(bp, frame, platform_height))
        if o.fits:
            refused = part_refusal(bp, frame)
            if refused is None:
                return o
            first_fit = first_fit or o
            o = replace(o, refused=refused)
        tried.append(o)
    if first_fit is not None:
        return first_fit
    # no way fits: each one's part checks too, so the notes list all that stops it
    tried = [o if o.refused else replace(o, refused=part_refusal(bp, o.frame)) for o in tried]
    notes = tuple(f"built {o.frame.describe()} instead, {o.why_not()}" for o in tried[1:])
    said = tried[0].stuck[1] if tried[0].stuck is not None else None
    also = next((r for r in part_refusals(bp, tried[0].frame) if r[1] != said), None)
    if also is not None:  # what else stops the first way, beside the part the error names
        notes = (
            f"built {tried[0].frame.describe()}, `{also[0]}` is refused too: {also[1]}",
            *notes,
        )
    if bp.team_action and len(frames) > 1:
        notes = (*notes, TURNED)
    if tried[0].stuck is not None:
        part, why = tried[0].stuck
        raise cannot_build(
            f"{why} (the base part {tried[0].frame.describe()})",
            f"part `{part}`",
            *notes,
            on_the_floor(bp),
        )
    first = tried[0].over()[0]
    raise cannot_build(
        f"{first.how} {first.height:.2f} m above the floor (the base part "
        f"{tried[0].frame.describe()}, on the cell's {platform_height:.2f} m platform); the "
        f"youBot's hand reaches {reach:.2f} m up level",
        f"part `{first.part}`",
        *notes,
    )
