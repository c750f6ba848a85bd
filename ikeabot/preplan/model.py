"""What the preplanner takes as settings and gives back: poses, joins, score."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ikeabot.kit.model import Kit
from ikeabot.preplan.congruence import PartClass
from ikeabot.problems import Problem


@dataclass(frozen=True)
class PreplanParams:
    """Every tolerance, weight and limit of the preplanner (lengths in meters, times in seconds).

    The one place they are set; docs/preplanner.md ("Tolerances") explains each. Hand-made
    geometry is not sensitive to them; they are sized for real CAD models, whose collision
    primitives overlap or miss the holes by a few millimetres.
    """

    pair_distance: float = 0.005  # two hole centres closer than this after fitting are a join
    pair_angle_deg: float = 8.0  # ... when their directions are antiparallel within this
    capture_distance: float = 0.009  # ... or this, once the part is fitted to two pairs
    join_noise: float = 0.004  # a join's residual up to this costs nothing (CAD noise)
    angle_noise_deg: float = 6.0  # ... and so does its angle off antiparallel up to this
    square_angle_deg: float = 6.0  # a part this close to square with the part it joins is squared
    flush_margin: float = 1e-4  # overlap up to this is touching, not a collision
    max_penetration: float = 0.002  # overlap always tolerated (as a penalty) between two parts
    penetration_fraction: float = 0.25  # ... or this fraction of the thinner part's thickness
    penetration_cap: float = 0.004  # ... at most this (unless `max_penetration` is more)
    join_penetration_fraction: float = 0.45  # near a join of the two parts: this fraction
    join_penetration_cap: float = 0.008  # ... of the thinner part's thickness, at most this
    join_reach: float = 0.05  # an overlap is near a join within this of its hole, or along its axis
    near_distance: float = 0.01  # a free hole this close to another part is a penalty
    probe_gap: float = 5e-4  # the probe for a covered hole floats this far off the surface
    icp_iterations: int = 5
    congruence_distance: float = 0.003  # parts whose geometry and holes agree this well are one
    ambiguity_distance: float = 0.01  # turns or sides of a part farther apart are ambiguous
    contact_gap: float = 0.02  # faces this close and facing each other are in contact
    max_matings: int = 2_000  # budget of matings the exact search may evaluate after the beam
    tie_margin: float = 0.05  # assemblies whose penalties differ less than this tie: face
    # contact, then a smaller bounding box decide between them
    tie_fraction: float = 0.25  # ... or less than this fraction of the larger penalty
    beam_width: int = 4  # states kept per step by the beam search run before the exact search
    beam_matings: int = 6_000  # budget of matings the beam search may evaluate
    timeout: float | None = None  # seconds; then the best assembly found so far is returned
    weight_alignment: float = 1.0  # per pair, times (error / pair tolerance)
    weight_penetration: float = 1.0  # per overlapping pair of parts, times (depth / its allowance)
    weight_join_penetration: float = 0.0  # ... for an overlap at a join, along its axis
    weight_near: float = 0.25  # per free hole, times (1 - clearance / near_distance)
    weight_odd_join: float = 0.25  # per join of two end faces or of two broad faces
    end_face_fraction: float = 0.2  # a face at most this fraction of the largest is an end


End = Literal["entry", "exit"]


@dataclass(frozen=True)
class HoleRef:
    """One end of one hole of one part instance."""

    part: str
    hole: int
    end: End = "entry"


@dataclass(frozen=True)
class Join:
    """A fastener joining a hole of a part placed earlier (`a`) to one of the part placed (`b`)."""

    a: HoleRef
    b: HoleRef
    fastener: str
    error: float  # distance between the two hole centres after fitting, meters


@dataclass(frozen=True, eq=False)
class PlacedPart:
    """A part instance and its pose (4x4, part frame to the assembly frame)."""

    name: str
    type: str
    index: int
    transform: np.ndarray


@dataclass(frozen=True)
class Mating:
    """One step of the search: `part` joined the growing assembly through `joins`."""

    part: str
    joins: tuple[int, ...]
    penalty: float


@dataclass(frozen=True, eq=False)
class Assembly:
    """A plausible assembly: every part attached, every hole filled.

    The frame is that of the first part of the kit (`matings[0].part`); `parts` follow kit
    order, `matings` the order the search placed them.
    """

    kit: Kit
    parts: tuple[PlacedPart, ...]
    joins: tuple[Join, ...]
    matings: tuple[Mating, ...]
    score: float
    penalty: float

    @property
    def frame(self) -> str:
        return self.matings[0].part

    def part(self, name: str) -> PlacedPart:
        for placed in self.parts:
            if placed.name == name:
                return placed
        raise KeyError(name)


@dataclass(frozen=True)
class SearchStats:
    matings_evaluated: int
    nodes: int
    solutions: int
    budget_exhausted: bool  # the search stopped early: its budget or its time ran out
    beam_states: int = 0  # subassemblies the beam search grew (not counted in `nodes`)


@dataclass(frozen=True, eq=False)
class PreplanResult:
    """The best assembly found, or why there is none.

    - `classes`: congruent part types merged into one type (docs/preplanner.md, "Congruent
      parts"). The assembly is over the merged kit (`assembly.kit`): a class is one part type
      named after its first member, so the blueprint writes it as one ABPL group;
      `PartClass.origin(k)` tells which kit part its part `k` stands for.
    - `notes`: what the output should say besides the assembly: the merges, and
      `ambiguous: ...` where the geometry leaves a part's turn or side open (`Problem`s of
      severity "note"), and why the search stopped early.
    - `complete`: False when the search stopped (`--timeout` or the mating budget) before it
      could prove the assembly best: it is then the best found so far.
    """

    assembly: Assembly | None
    stats: SearchStats
    failure: str | None = None
    classes: tuple[PartClass, ...] = ()
    notes: tuple[Problem, ...] = ()
    complete: bool = True
