"""Collision and clearance queries between placed parts, answered by coal.

Boxes, cylinders and spheres are coal primitives; mesh pieces become their convex hulls, so
penetration depth is meaningful (coal only finds surface crossings for raw meshes). Faces
that merely touch are not a collision: a small negative security margin clears flush contact.
"""

from __future__ import annotations

from dataclasses import dataclass

import coal
import numpy as np

from ikeabot.kit.model import Kit, PartType, Shape


def _coal_geometry(shape: Shape) -> coal.CollisionGeometry:
    if shape.kind == "box":
        hx, hy, hz = shape.half_extents
        return coal.Box(2 * hx, 2 * hy, 2 * hz)
    if shape.kind == "cylinder":
        return coal.Cylinder(shape.radius, shape.height)
    if shape.kind == "sphere":
        return coal.Sphere(shape.radius)
    model = coal.BVHModelOBBRSS()
    model.beginModel(len(shape.faces), len(shape.vertices))
    model.addVertices(np.ascontiguousarray(shape.vertices, dtype=float))
    model.addTriangles(np.ascontiguousarray(shape.faces, dtype=np.int64))
    model.endModel()
    try:
        model.buildConvexHull(True, "Qt")
    except Exception:  # noqa: BLE001 - a flat piece has no hull; its surface still collides
        return model
    return model.convex if model.convex is not None else model


@dataclass(frozen=True, eq=False)
class Overlap:
    """The deepest overlap of two placed parts: how deep, where, and along which normal."""

    depth: float
    point: np.ndarray
    normal: np.ndarray


NO_OVERLAP = Overlap(0.0, np.zeros(3), np.zeros(3))


@dataclass(frozen=True, eq=False)
class _PartGeometry:
    geometries: tuple[coal.CollisionGeometry, ...]
    poses: tuple[np.ndarray, ...]  # each shape's pose in the part frame
    corners: np.ndarray  # 8 corners of the part-frame bounding box
    thickness: float  # the smallest extent of the part-frame bounding box


def _transform3s(matrix: np.ndarray) -> coal.Transform3s:
    return coal.Transform3s(
        np.ascontiguousarray(matrix[:3, :3]), np.ascontiguousarray(matrix[:3, 3])
    )


class Collider:
    """Geometric queries on parts of one kit; owns the coal objects built for it."""

    def __init__(self, kit: Kit, flush_margin: float) -> None:
        self._parts: dict[str, _PartGeometry] = {part.name: self._build(part) for part in kit.parts}
        self._collide_request = coal.CollisionRequest()
        self._collide_request.security_margin = -flush_margin
        self._collide_request.enable_contact = True
        self._collide_request.num_max_contacts = 1
        self._distance_request = coal.DistanceRequest()

    @staticmethod
    def _build(part: PartType) -> _PartGeometry:
        low, high = part.bounds()
        corners = part.corners()
        return _PartGeometry(
            tuple(_coal_geometry(shape) for shape in part.shapes),
            tuple(np.asarray(shape.transform) for shape in part.shapes),
            corners,
            float(np.min(high - low)),
        )

    def bounds(self, part: str, pose: np.ndarray) -> np.ndarray:
        """A conservative axis-aligned box (2 x 3) around `part` placed at `pose`."""
        corners = self._parts[part].corners @ pose[:3, :3].T + pose[:3, 3]
        return np.array([corners.min(axis=0), corners.max(axis=0)])

    def thickness(self, part: str) -> float:
        """The part's smallest extent (of its bounding box in its own frame)."""
        return self._parts[part].thickness

    def penetration(
        self, part_a: str, pose_a: np.ndarray, part_b: str, pose_b: np.ndarray
    ) -> Overlap:
        """How deep two placed parts overlap (depth 0 when apart or merely touching)."""
        a, b = self._parts[part_a], self._parts[part_b]
        deepest = NO_OVERLAP
        for geom_a, local_a in zip(a.geometries, a.poses, strict=True):
            tf_a = _transform3s(pose_a @ local_a)
            for geom_b, local_b in zip(b.geometries, b.poses, strict=True):
                result = coal.CollisionResult()
                if coal.collide(
                    geom_a,
                    tf_a,
                    geom_b,
                    _transform3s(pose_b @ local_b),
                    self._collide_request,
                    result,
                ):
                    contacts = result.getContacts()
                    if contacts:
                        contact = contacts[0]
                        depth = max(-contact.penetration_depth, 1e-9)
                        point, normal = np.array(contact.pos), np.array(contact.normal)
                    else:
                        depth, point, normal = 1e-9, np.zeros(3), np.zeros(3)
                    if depth > deepest.depth:
                        deepest = Overlap(depth, point, normal)
        return deepest

    def clearance(self, part: str, pose: np.ndarray, center: np.ndarray, radius: float) -> float:
        """Distance from a sphere at `center` to the placed part; zero or less when they overlap."""
        probe = coal.Sphere(radius)
        probe_tf = coal.Transform3s(np.eye(3), np.ascontiguousarray(center, dtype=float))
        geometry = self._parts[part]
        nearest = np.inf
        for geom, local in zip(geometry.geometries, geometry.poses, strict=True):
            result = coal.DistanceResult()
            distance = coal.distance(
                probe, probe_tf, geom, _transform3s(pose @ local), self._distance_request, result
            )
            nearest = min(nearest, float(distance))
        return nearest
