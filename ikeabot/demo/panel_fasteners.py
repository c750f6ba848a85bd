"""A panel's screwed joins as the fasten skill drives them, from the kit's hole geometry.

A wood screw goes in through its pass-through hole from the end away from the partner (its
head on that face, driven through the hole into the partner); a cam bolt's cam sits in the
panel, `CAM_INSET` in from the hole's mouth on the bolt's axis, turned from the panel's face
that is more nearly up as the assembly is built (when both are upright, the one facing away
from the assembly, where a tool can come from). `reach_problem` names why no robot reaches a
head: the head side facing down, onto the platform, until the assembly is turned.
"""

from __future__ import annotations

import numpy as np

from ikeabot.blueprint.fasteners import fastener_kind
from ikeabot.blueprint.upright import base_to_work
from ikeabot.demo.blueprint import Blueprint
from ikeabot.sim.skills.fasten import (
    CAM_INSET,
    DOWN_REACH,
    RING_STAND_OFF,
    SCREW_BITE,
    Fastener,
)
from ikeabot.sim.skills.reach import REACH_MARGIN

#: A panel's broad faces count as upright (neither more nearly up) when the normal's vertical
#: component is below this; the cam is then turned from the face away from the assembly.
UPRIGHT_FACES = 0.3


def _outwards(bp: Blueprint, part: str) -> np.ndarray:
    """From the middle of the assembly (its parts' box centres) to `part`'s, in the base
    part's frame."""

    def centre(p: str) -> np.ndarray:
        lo, hi = bp.part_type(p).bounds()
        return (bp.parts[p][1] @ np.array([*((lo + hi) / 2), 1.0]))[:3]

    return centre(part) - np.mean([centre(p) for p in bp.parts], axis=0)


def _cam(bp: Blueprint, part: str, hole, work: np.ndarray) -> Fastener:
    lo, hi = bp.part_type(part).bounds()
    k = int(np.argmin(hi - lo))  # the panel's thickness: its broad faces' normal
    R = (base_to_work(work) @ bp.parts[part][1])[:3, :3]
    up = 1.0 if float(R[2, k]) >= 0.0 else -1.0
    if abs(float(R[2, k])) < UPRIGHT_FACES:  # both faces upright: the one facing out
        up = 1.0 if float(np.dot(bp.parts[part][1][:3, k], _outwards(bp, part))) >= 0.0 else -1.0
    at = np.asarray(hole.position, float) + CAM_INSET * np.asarray(hole.direction, float)
    at[k] = hi[k] if up > 0 else lo[k]
    axis = np.zeros(3)
    axis[k] = -up
    return Fastener("cam", part, part, tuple(float(v) for v in at), tuple(axis))


def _screw(bp: Blueprint, part: str, head_part: str, hole, partner: str, partner_hole) -> Fastener:
    """A wood screw through `hole` of `head_part`: a pass-through hole is open at both ends,
    and the head is at the end away from the partner (where its hole opens)."""
    at = bp.parts[partner][1] @ np.array([*partner_hole.position, 1.0])
    T = bp.parts[head_part][1]
    mouth, exit_ = (T @ np.array([*q, 1.0]) for q in (hole.position, hole.exit_position))
    free = float(hole.pass_through) + SCREW_BITE
    d = tuple(float(v) for v in hole.direction)
    if np.linalg.norm(mouth - at) < np.linalg.norm(exit_ - at):  # entered from its far end
        return Fastener(
            "screw", part, head_part, tuple(hole.exit_position), tuple(-v for v in d), free
        )
    return Fastener("screw", part, head_part, tuple(hole.position), d, free)


def panel_fasteners(bp: Blueprint, part: str, work: np.ndarray) -> tuple[Fastener, ...] | str:
    """The fasteners of the screwed joins that place `part`, or why one cannot be driven
    (`work`: the base part's work frame as built, `ikeabot.demo.orientation`)."""
    out: list[Fastener] = []
    for j in bp.joins:
        if j.b_part != part or fastener_kind(bp.kit, j.fastener) != "screw":
            continue
        a = bp.part_type(j.a_part).holes[j.join.a.hole]
        b = bp.part_type(part).holes[j.join.b.hole]
        if "cam" in j.fastener.lower():
            out.append(_cam(bp, part, b, work))
            continue
        head = next(((p, h) for p, h in ((j.a_part, a), (part, b)) if h.pass_through), None)
        if head is None:
            return (
                f"its `{j.fastener}` to `{j.a_part}` goes through no pass-through hole: "
                "a screw's head bears on the face of the part it passes through"
            )
        p, h = head
        partner, ph = (part, b) if p == j.a_part else (j.a_part, a)
        out.append(_screw(bp, part, p, h, partner, ph))
    return tuple(out)


def reach_problem(bp: Blueprint, fasteners: tuple[Fastener, ...], work: np.ndarray) -> str | None:
    """Why no robot reaches a head as the assembly is built (`work`: the base part's work
    frame), or None: a head whose drive points up lies on a face turned down, onto the
    platform."""
    for f in fasteners:
        d = (base_to_work(work) @ bp.parts[f.head_part][1])[:3, :3] @ np.asarray(f.axis, float)
        if float(d[2]) > 0.7:
            return (
                f"a {'screw' if f.kind == 'screw' else 'cam'} into it is driven upwards from "
                f"the face of `{f.head_part}` that faces down as the assembly is built (onto "
                "the platform): no robot reaches its head until the assembly is turned"
            )
    return None


def ring_reachable(ym, f: Fastener, head: np.ndarray, drive: np.ndarray) -> bool:
    """Whether an arm pose holds the Torq ring on `f` (its head and drive axis in the world):
    level for a fastener driven down, `Fasten.reach` ahead of the base; for one driven level,
    from above (the TCP `DOWN_REACH` ahead) or level with the wrist rolled a quarter turn
    (within `side_band`, the base free). The kinematic model's IK; the base turns freely, so
    only the ring's height matters."""
    from ikeabot.kinematics.ik import IkTarget, solve_ik_multi
    from ikeabot.sim.robot import TOOL_RING_CENTER
    from ikeabot.sim.skills.reach import reach_seeds

    z = float((head - drive * RING_STAND_OFF)[2])
    ahead = float(TOOL_RING_CENTER[2])
    if abs(float(drive[2])) > 0.7:
        target = IkTarget(np.array([0.48, 0.0, z]), np.array([1.0, 0, 0]), np.array([0, 0, 1.0]))
        return solve_ik_multi(ym, reach_seeds(ym), target).converged
    low, high = _side_band(ym)
    if low + REACH_MARGIN <= z <= high - REACH_MARGIN:
        return True
    target = IkTarget(
        np.array([DOWN_REACH, 0.0, z + ahead]), np.array([0, 0, -1.0]), np.array([1.0, 0, 0])
    )
    return solve_ik_multi(ym, reach_seeds(ym), target).converged


def _side_band(ym) -> tuple[float, float]:
    """The band of ring heights (m) a level hand with its wrist rolled a quarter turn holds
    (`side_band`: computed once a process for the default youBot, else for `ym`)."""
    from ikeabot.robot.youbot import YoubotDims
    from ikeabot.sim.skills.reach import side_band, side_band_of

    return side_band_of() if ym.dims == YoubotDims() else side_band(ym)


def _from_above_top(ym) -> float:
    """The highest Torq ring a tool coming from above holds, `DOWN_REACH` ahead of the base
    (as `ring_reachable` tries it), from the kinematic model."""
    from ikeabot.sim.robot import TOOL_RING_CENTER
    from ikeabot.sim.skills.reach import from_above_height

    return from_above_height(ym, DOWN_REACH, float(TOOL_RING_CENTER[2]))


def unreachable_ring(
    bp: Blueprint, parts, root_pose: np.ndarray, work: np.ndarray
) -> tuple[str, str] | None:
    """The first panel of `parts` (placed through several holes, screwed) whose fastener
    head, with the base part at `root_pose`, is where no arm pose holds the Torq ring on it
    (`ring_reachable`), and why; None when every ring is held."""
    from ikeabot.kinematics.model import YoubotModel

    ym = None
    for part in sorted(parts):
        fasteners = panel_fasteners(bp, part, work)
        if isinstance(fasteners, str) or reach_problem(bp, fasteners, work) is not None:
            continue  # refused by check_part, naming why
        for f in fasteners:
            T = root_pose @ bp.parts[f.head_part][1]
            head = (T @ np.array([*f.head, 1.0]))[:3]
            drive = T[:3, :3] @ np.asarray(f.axis, float)
            ym = ym or YoubotModel.build()
            if not ring_reachable(ym, f, head, drive):
                level = abs(drive[2]) > 0.7
                how = "driven down, the tool level" if level else "driven level"
                if level:
                    top = ""
                else:
                    low, high = _side_band(ym)
                    top = (
                        f" (from above it holds one {_from_above_top(ym):.3f} m up at most; "
                        f"the wrist rolled a quarter turn, {low + REACH_MARGIN:.3f}-"
                        f"{high - REACH_MARGIN:.3f} m up)"
                    )
                return part, (
                    f"the Torq ring on its {'cam' if f.kind == 'cam' else 'screw'} head would be "
                    f"{float((head - drive * RING_STAND_OFF)[2]):.3f} m above the floor ({how}), "
                    f"where the youBot arm cannot hold it{top}"
                )
    return None


def check_fastener_heights(bp: Blueprint, parts, root_pose: np.ndarray, work: np.ndarray) -> None:
    """A BackendError (exit 3) naming the first panel of `parts` whose Torq ring no arm pose
    holds, the base part lying at `root_pose` (`unreachable_ring`)."""
    from ikeabot.demo.capability import cannot_build

    stuck = unreachable_ring(bp, parts, root_pose, work)
    if stuck is not None:
        raise cannot_build(stuck[1], f"part `{stuck[0]}`")
