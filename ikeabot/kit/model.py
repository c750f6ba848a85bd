"""A furniture kit as values: part types with geometry and holes, fasteners, counts.

Every length is in meters and every vector is in the coordinates of its part, as in
Listing 1 of the IkeaBot paper. Arrays held here are read-only.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np

ShapeKind = Literal["box", "cylinder", "sphere", "mesh"]


def frozen_array(values: object) -> np.ndarray:
    """A float copy of `values` that cannot be written to."""
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


_CORNERS = frozen_array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])


@dataclass(frozen=True, eq=False)
class Shape:
    """One solid of a part, in its own frame placed by `transform` (4x4, part frame).

    Boxes are centred on their frame with `half_extents`; cylinders run along the frame's z
    axis, `height` long; meshes carry `vertices` (n x 3) and triangle `faces` (m x 3).
    """

    kind: ShapeKind
    transform: np.ndarray
    half_extents: tuple[float, float, float] = (0.0, 0.0, 0.0)
    radius: float = 0.0
    height: float = 0.0
    vertices: np.ndarray = field(default_factory=lambda: frozen_array(np.zeros((0, 3))))
    faces: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.int64))

    def local_points(self) -> np.ndarray:
        """Points whose convex hull encloses the shape, in the shape's own frame."""
        if self.kind == "box":
            return _CORNERS * np.asarray(self.half_extents)
        if self.kind == "cylinder":
            return _CORNERS * np.array([self.radius, self.radius, self.height / 2.0])
        if self.kind == "sphere":
            return _CORNERS * self.radius
        return np.asarray(self.vertices)

    def bounds(self) -> np.ndarray:
        """Axis-aligned bounds (2 x 3) of the shape in part coordinates."""
        points = self.local_points() @ self.transform[:3, :3].T + self.transform[:3, 3]
        return np.array([points.min(axis=0), points.max(axis=0)])


@dataclass(frozen=True)
class Hole:
    """A hole of a part type: where it opens, which way it goes in, what fits it.

    `fastener` is the fastener named by the kit (None when the diameter was a number);
    `accepts` lists every fastener whose diameter fits, sorted by name.
    """

    index: int
    position: tuple[float, float, float]
    direction: tuple[float, float, float]
    diameter: float
    fastener: str | None
    accepts: tuple[str, ...]
    pass_through: float | None = None

    @property
    def exit_position(self) -> tuple[float, float, float]:
        """Where a pass-through hole comes out on the far side of the part."""
        depth = self.pass_through or 0.0
        p, d = self.position, self.direction
        return (p[0] + depth * d[0], p[1] + depth * d[1], p[2] + depth * d[2])


@dataclass(frozen=True)
class Fastener:
    """A fastener type; `kind` (`screw`, `press_fit`) when the kit's `attach_kinds:` says."""

    name: str
    count: int
    diameter: float
    kind: str | None = None


@dataclass(frozen=True)
class PartType:
    """A kind of part: its geometry file, approximate centre of mass, holes, and how many."""

    name: str
    count: int
    file: Path
    center: tuple[float, float, float]
    holes: tuple[Hole, ...]
    shapes: tuple[Shape, ...]

    def bounds(self) -> np.ndarray:
        """Axis-aligned bounds (2 x 3) of the part's geometry in part coordinates."""
        boxes = np.array([shape.bounds() for shape in self.shapes])
        return np.array([boxes[:, 0].min(axis=0), boxes[:, 1].max(axis=0)])

    def corners(self) -> np.ndarray:
        """The eight corners (8 x 3) of `bounds()`, x slowest, z fastest (low before high)."""
        low, high = self.bounds()
        return np.where(_CORNERS > 0, high, low)


@dataclass(frozen=True)
class PartInstance:
    """One physical part: `leg[2]` is the third leg; a type with one part is just `table_top`."""

    type: PartType
    index: int

    @property
    def name(self) -> str:
        return self.type.name if self.type.count == 1 else f"{self.type.name}[{self.index}]"


@dataclass(frozen=True)
class Kit:
    """A whole kit, parts in the order the kit file lists them."""

    path: Path
    parts: tuple[PartType, ...]
    fasteners: tuple[Fastener, ...]
    hole_diameters: tuple[float, ...]

    @property
    def name(self) -> str:
        return self.path.stem

    def part(self, name: str) -> PartType:
        for part in self.parts:
            if part.name == name:
                return part
        raise KeyError(name)

    def fastener(self, name: str) -> Fastener:
        for fastener in self.fasteners:
            if fastener.name == name:
                return fastener
        raise KeyError(name)

    def instances(self) -> tuple[PartInstance, ...]:
        """Every physical part, by type in kit order, then by index."""
        return tuple(PartInstance(part, i) for part in self.parts for i in range(part.count))
