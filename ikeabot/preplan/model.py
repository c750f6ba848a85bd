"""What the preplanner takes as settings and gives back: poses, joins, score."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from ikeabot.kit.model import Kit


@dataclass(frozen=True)
class PreplanParams:
    """Tunable parameters of hole matching, validation and scoring (lengths in meters).

    As the paper notes, hand-made geometry files are not sensitive to these values.
    """

    pair_distance: float = 0.003  # two hole centres closer than this can be paired
    pair_angle_deg: float = 5.0  # ... when their directions are antiparallel within this
    flush_margin: float = 1e-4  # overlap up to this is touching, not a collision
    max_penetration: float = 0.002  # overlap up to this is a penalty, beyond it a rejection
    near_distance: float = 0.01  # a free hole this close to another part is a penalty
    probe_gap: float = 5e-4  # the probe for a covered hole floats this far off the surface
    icp_iterations: int = 5
    max_matings: int = 50_000  # budget of candidate matings the search may evaluate
    weight_alignment: float = 1.0  # per pair, times (error / pair tolerance)
    weight_penetration: float = 1.0  # per colliding pair of parts, times (depth / max_penetration)
    weight_near: float = 0.25  # per free hole, times (1 - clearance / near_distance)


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
    budget_exhausted: bool


@dataclass(frozen=True, eq=False)
class PreplanResult:
    """The best assembly found, or why there is none."""

    assembly: Assembly | None
    stats: SearchStats
    failure: str | None = None
