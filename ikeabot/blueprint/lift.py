"""Who can lift a part: its simulated mass, the grasp its shape allows, the arms it takes.

One rule, used by the blueprint (whether one robot fetches a part, `pick_up` / `hand_off` /
`place`, or two carry it together, `carry_place` / `carry_<part>_on_<partners>`) and by the
demo's capability check (`ikeabot.demo.capability`, exit 3 when even the team cannot): an arm
lifts its share of the part when the share is within the arm's payload and the wrist pitch
(arm_joint_4) holds the hand's own gravity torque plus the share's (`Load.wrist_torque`). The
hand's torque and the TCP's distance ahead of the joint with the gripper level come from the
kinematic model (`wrist_model`, pinocchio), not a typed-in constant. One arm holds the whole
weight at the TCP and the grasp's lever (a standing panel by a side edge: half its width less
the pads' depth; a flat one at the middle of its longer edge); two arms at opposite edges form
a closed chain through the part, so each wrist holds its share only about the pads' inset.
The decision comes from geometry and mass, never from a kit's name.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ikeabot.kit.model import PartType, Shape
from ikeabot.robot.youbot import YoubotDims

if TYPE_CHECKING:
    from ikeabot.preplan.model import Assembly

#: The youBot arm's rated payload (kg).
ARM_PAYLOAD = 0.5
#: The wrist's pitch joint (arm_joint_4) holds at most this torque (N m, published effort):
#: a part's weight about the grasp point must stay below it.
WRIST_EFFORT = next(j.effort for j in YoubotDims().arm_joints if j.name == "arm_joint_4")
GRAVITY = 9.81
#: Density of the kit's parts when the kit gives no mass (kg/m^3, particle board / pine).
DENSITY = 450.0
#: Simulated masses are the kit's times this (as in docs/robots.md: the real table exceeds
#: the two youBots' payload; the flip's hinge carries the rest, as the paper's platform did).
MASS_SCALE = 0.1
#: A part is a panel when its thickness is at most this fraction of its face's smaller side,
#: otherwise a bar (or a block), taken about its long axis.
PANEL_RATIO = 0.5
#: How far the pads reach in from a panel's edge (m): the lever of a shared load's weight.
PAD_INSET = 0.026
#: How far inside its side edge the pads take a standing panel (m; PickUpEdge's default).
EDGE_DEPTH = 0.02
#: The robots of a team carry (two youBots).
TEAM_ARMS = 2

GraspKind = Literal["bar", "panel_edge"]


@dataclass(frozen=True)
class Grasp:
    """How a gripper takes a part: `bar` about its long axis, `panel_edge` at the middle of
    its longer edge; the pads close across `width`; `reach` is how far the part's centre of
    mass lies from the pads (its weight's lever arm when carried flat)."""

    kind: GraspKind
    width: float
    axis: int  # the part-frame axis the pads close along
    reach: float


def choose_grasp(half: np.ndarray) -> Grasp:
    """The grasp a box of half extents `half` allows (its shape decides, not its name)."""
    order = [int(k) for k in np.argsort(half)]  # thinnest, middle, longest
    thin, mid, _long = (2 * float(half[k]) for k in order)
    if thin > PANEL_RATIO * mid:  # a bar (or a block): pads across its thinner side
        return Grasp("bar", thin, order[0], 0.0)
    return Grasp("panel_edge", thin, order[0], mid / 2)


def simulated_mass(shapes: Sequence[Shape]) -> float:
    """The part's mass in simulation (kg): its shapes' volume at `DENSITY`, times `MASS_SCALE`."""
    from ikeabot.sim.bodies import mass_properties

    return mass_properties(shapes).volume * DENSITY * MASS_SCALE


@dataclass(frozen=True)
class Wrist:
    """The youBot wrist pitch with the gripper level: the hand's own gravity torque (N m), how
    far ahead of the joint the TCP is (m), and the joint's published effort (N m)."""

    hand: float
    tcp: float
    effort: float = WRIST_EFFORT


def wrist_model() -> Wrist:
    """The wrist pitch's load from the hand alone with the gripper level (pinocchio, from the
    youBot model's published masses; the sim measures the same, docs/robots.md)."""
    import pinocchio as pin
    from scipy.optimize import brentq

    from ikeabot.kinematics.model import YoubotModel, frame_pose, joint_index

    ym = YoubotModel.build()
    data = ym.new_data()
    j4 = joint_index("arm_joint_4")
    q = ym.neutral()

    def tilt(x: float) -> float:  # the approach axis's z: 0 when level
        q[j4] = x
        return float(frame_pose(ym, data, q)[2, 2])

    xs = np.linspace(ym.lower[j4], ym.upper[j4], 50)
    zs = [tilt(float(x)) for x in xs]
    k = next(i for i in range(len(xs) - 1) if zs[i] * zs[i + 1] <= 0.0)
    tilt(brentq(tilt, float(xs[k]), float(xs[k + 1])))
    tau = pin.computeGeneralizedGravity(ym.model, data, q)
    reach = frame_pose(ym, data, q)[:3, 3] - frame_pose(ym, data, q, "arm_link_4")[:3, 3]
    return Wrist(abs(float(tau[j4])), float(np.linalg.norm(reach[:2])))


@dataclass(frozen=True)
class Load:
    """What lifting one part asks of each arm: its mass, its grasp, the arms sharing it, the
    single-arm lever (horizontal distance from the pads to the centre of mass) and the wrist."""

    mass: float
    grasp: Grasp
    arms: int  # 1: one robot lifts it; more: that many share it
    lever: float
    wrist: Wrist

    def per_arm(self) -> float:
        """The mass each arm holds (kg)."""
        return self.mass / self.arms

    def moment(self) -> float:
        """The share's moment about one arm's pads (N m): the whole weight at the lever for
        one arm; a shared panel's share at the pads' inset from its edge."""
        if self.arms == 1:
            return self.mass * GRAVITY * self.lever
        return self.per_arm() * GRAVITY * min(PAD_INSET, self.lever)

    def wrist_torque(self) -> float:
        """The wrist pitch's gravity torque holding the share level (N m): the hand's own,
        plus for one arm the weight at the TCP's distance and the lever, for a team the
        share's moment about the pads."""
        ahead = self.wrist.tcp if self.arms == 1 else 0.0
        return self.wrist.hand + self.per_arm() * GRAVITY * ahead + self.moment()

    def over_payload(self) -> bool:
        return self.per_arm() > ARM_PAYLOAD + 1e-9

    def over_wrist(self) -> bool:
        return self.wrist_torque() > self.wrist.effort + 1e-9

    def fits(self) -> bool:
        """Whether each arm lifts its share (payload) and holds it level (wrist)."""
        return not self.over_payload() and not self.over_wrist()


def placed_axis(ptype: PartType, holes: Iterable[int]) -> int | None:
    """The part-frame axis the part's `holes` (those it is placed by) run along, when they
    are parallel and along a side of its box; None otherwise."""
    dirs = [np.asarray(ptype.holes[h].direction, float) for h in holes]
    if not dirs:
        return None
    k = int(np.argmax(np.abs(dirs[0])))
    for d in dirs:
        if abs(abs(d[k]) - 1.0) > 1e-6 * max(1.0, float(np.linalg.norm(d))):
            return None
    return k


def grasp_lever(grasp: Grasp, half: np.ndarray, up: int | None) -> float:
    """One arm's lever: a panel standing on holes along part axis `up` (not its thickness) is
    held by an edge along `up`, half its width less `EDGE_DEPTH` from its centre of mass;
    otherwise the grasp's reach."""
    if grasp.kind == "panel_edge" and up is not None and up != grasp.axis:
        edge = 3 - up - grasp.axis
        return float(half[edge]) - EDGE_DEPTH
    return grasp.reach


def load_for(ptype: PartType, up: int | None, arms: int, wrist: Wrist) -> Load:
    """The load of one part of type `ptype`, placed along part axis `up`, shared by `arms`."""
    lo, hi = ptype.bounds()
    half = (np.asarray(hi, float) - np.asarray(lo, float)) / 2
    grasp = choose_grasp(half)
    mass = simulated_mass(ptype.shapes)
    return Load(mass, grasp, arms, grasp_lever(grasp, half, up), wrist)


def load_of(ptype: PartType, up: int | None = None, wrist: Wrist | None = None) -> Load:
    """The load of one part of type `ptype` (placed along part axis `up`): one arm when it
    fits, otherwise the team's arms (at least `TEAM_ARMS`, enough for the payload)."""
    wrist = wrist_model() if wrist is None else wrist
    single = load_for(ptype, up, 1, wrist)
    if single.fits():
        return single
    arms = max(TEAM_ARMS, math.ceil(single.mass / ARM_PAYLOAD - 1e-9))
    return load_for(ptype, up, arms, wrist)


def team_carried(assembly: Assembly, wrist: Wrist | None = None) -> frozenset[str]:
    """The names of the moved part types one arm cannot lift (their parts take a team carry),
    each placed along the holes of its first part's mating."""
    wrist = wrist_model() if wrist is None else wrist
    types = {p.name: p.type for p in assembly.parts}
    seen: dict[str, int | None] = {}
    for mating in assembly.matings[1:]:
        ptype = assembly.kit.part(types[mating.part])
        if ptype.name not in seen:
            holes = [assembly.joins[k].b.hole for k in mating.joins]
            seen[ptype.name] = placed_axis(ptype, holes)
    return frozenset(
        name for name, up in seen.items() if load_of(assembly.kit.part(name), up, wrist).arms > 1
    )
