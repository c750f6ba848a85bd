"""Who can lift a part: its simulated mass, the grasp its shape allows, the arms it takes.

The blueprint decides from these numbers, not from a kit's name, whether one robot fetches a
part (`pick_up`, `hand_off`, `place`) or two carry it together (the team carry,
`carry_place` / `carry_<part>_on_<partners>`): `arms_needed` is 1 when one youBot arm lifts
the part and holds its weight's moment at the grasp, otherwise the number of arms that share
it (each takes an equal share and, holding a panel at opposite edges, the wrist holds only
its share's moment about the pads). `ikeabot.demo.capability` refuses a part that needs more
arms than a team has (exit 3).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from ikeabot.kit.model import PartType, Shape
from ikeabot.robot.youbot import YoubotDims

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
class Load:
    """What lifting one part asks of the arms: its mass, its grasp, and the arms it takes."""

    mass: float
    grasp: Grasp
    arms: int  # 1: one robot lifts it; more: that many share it

    def per_arm(self) -> float:
        """The mass each arm holds (kg)."""
        return self.mass / self.arms

    def moment(self) -> float:
        """The weight's moment about one arm's grasp (N m): the whole weight at the grasp's
        reach for one arm; a shared panel's share at the pads' inset from its edge."""
        if self.arms == 1:
            return self.mass * GRAVITY * self.grasp.reach
        return self.per_arm() * GRAVITY * min(PAD_INSET, self.grasp.reach)


def load_of(ptype: PartType) -> Load:
    """The load of one part of type `ptype` (its bounding box decides the grasp)."""
    lo, hi = ptype.bounds()
    grasp = choose_grasp((np.asarray(hi, float) - np.asarray(lo, float)) / 2)
    mass = simulated_mass(ptype.shapes)
    single = Load(mass, grasp, 1)
    if mass <= ARM_PAYLOAD and single.moment() <= WRIST_EFFORT:
        return single
    return Load(mass, grasp, max(TEAM_ARMS, math.ceil(mass / ARM_PAYLOAD - 1e-9)))


def team_carried(part_types: Sequence[PartType]) -> frozenset[str]:
    """The names of the part types one arm cannot lift (their parts take a team carry)."""
    return frozenset(t.name for t in part_types if load_of(t).arms > 1)
