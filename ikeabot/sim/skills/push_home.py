"""Push home: a carried panel whose grasps sit where its partners will be is let go short of
its holes and pushed the rest of the way from its far face.

A standing panel is carried by its upright side edges, a finger on each face. When the
parts it goes onto meet it at those very edges (a cube shelf's last side, carried across its
face onto the free ends of two panels standing at its ends), the finger on its leading face
lies where a partner's end will be: set down with the hands on, the panel stops a finger's
thickness short and the push jams the fingers against the partners, shoving them round on
their seats. `pads_blocked` finds such grasps before the carry begins; `CarryPlace` then sets
the panel down `CLEAR` short of home (standing on its lower edge, its holes in line), lets
go, and each hand, fingers closed, comes round behind the panel's far face and pushes it
along the holes' axis (`push_phases`), closed loop on the panel's measured pose, until the
hole pairs meet.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import Fingers, Phase, TcpMove
from ikeabot.sim.skills.grasp import EdgeGrasp
from ikeabot.transforms import inv

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: How far short of home the panel is let go when its grasps are blocked (m): a finger's
#: thickness (~8 mm) and a margin.
CLEAR = 0.014
#: Margin round another part's box within which a finger counts as in its way (m).
MARGIN = 0.002
#: The closed fingers stop this far behind the far face before the push (m).
GAP = 0.004


def _inside(world: World, name: str, point: np.ndarray, margin: float) -> bool:
    spec = world.parts[name]
    local = (inv(world.part_pose(name)) @ np.array([*point, 1.0]))[:3]
    half = np.asarray(spec.spec.half_extents, float) + margin
    return bool(np.all(np.abs(local - np.asarray(spec.center_in_part, float)) <= half))


def pads_blocked(
    world: World,
    part: str,
    T_goal: np.ndarray,
    local_points: list[np.ndarray],
    grasps: tuple[EdgeGrasp, ...],
    d: np.ndarray,
    half_thin: float,
    depth: float,
) -> bool:
    """Whether, with `part` at its goal `T_goal`, the finger on its leading face (the one
    facing `d`, the holes' direction) of any grasp (`local_points` in the part's frame) would
    be inside another part: sampled along the finger from the panel's edge in (`depth`)."""
    others = [n for n in world.parts if n != part]
    for local, g in zip(local_points, grasps):
        p = (T_goal @ local)[:3] + d * (half_thin + 0.004)
        for s in np.linspace(0.0, depth + 0.01, 7):
            probe = p - np.asarray(g.approach, float) * s
            if any(_inside(world, n, probe, MARGIN) for n in others):
                return True
    return False


def finger_lead(world: World, r: SimRobot, d: np.ndarray) -> float:
    """How far (m) `r`'s fingers reach past its TCP along `d` (their bounding boxes: a bound
    from above, so a push planned on it never starts in contact)."""
    tcp = r.tcp_pose()[:3, 3]
    lead = 0.0
    for link in r.finger_links:
        lo, hi = (np.asarray(v) for v in pb.getAABB(r.body, link, physicsClientId=world.client))
        for corner in np.array(np.meshgrid(*zip(lo, hi))).T.reshape(-1, 3):
            lead = max(lead, float((corner - tcp) @ d))
    return lead


def push_phases(
    r: SimRobot,
    part: str,
    local: np.ndarray,
    g: EdgeGrasp,
    d: np.ndarray,
    half_thin: float,
    remaining: Callable[[World], float],
) -> list[Callable[[World], Phase]]:
    """`r`'s hand, let go and backed off, closes its fingers, comes round behind `part`'s far
    face at the grasp (`local`, its frame) and pushes along `d` until `remaining(w)` (how far
    the part still is from home along `d`) is taken up: three pushes, each re-measured."""
    seen: dict[str, float] = {}

    def behind(back: float) -> Callable[[World], Phase]:
        def make(w: World) -> Phase:
            if "lead" not in seen:
                seen["lead"] = finger_lead(w, r, d)
            p = (w.part_pose(part) @ local)[:3] - d * (half_thin + seen["lead"] + GAP)
            p = p - np.asarray(g.approach, float) * back
            tgt = IkTarget(p, g.approach, g.roll, roll_weight=1.0)
            return TcpMove(r, tgt, speed=0.1, whole_body=True, pos_tol=0.001, name="behind")

        return make

    def push(extra: float, name: str) -> Callable[[World], Phase]:
        def make(w: World) -> Phase:
            T = r.fk(r.q_cmd)
            step = max(remaining(w), 0.0) + extra
            tgt = IkTarget(T[:3, 3] + d * step, T[:3, 2], T[:3, 0], roll_symmetric=False)
            return TcpMove(r, tgt, speed=0.02, whole_body=True, pos_tol=0.0005, name=name)

        return make

    return [
        lambda w: Fingers(r, 0.0),
        behind(0.08),
        behind(0.0),
        push(GAP, "push"),
        push(0.0, "push_fine"),
        push(0.0, "push_finer"),
    ]
