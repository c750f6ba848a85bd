"""A part's pybullet body from its kit geometry: boxes, cylinders, spheres, meshes, or several.

`mass_properties(shapes)` gives the volume, centre of mass and inertia (per unit density) of a
part's shapes, in its part frame: exact formulas for the primitives, trimesh's for a closed
mesh (a mesh that is not closed counts as its convex hull). Overlapping shapes count twice.
`create_body` makes the pybullet body: one collision and one visual shape per kit shape (a
mesh collides as the convex hull of its piece, which is how pybullet treats a moving mesh),
the body's inertial frame at the centre of mass with the part frame's axes, and the inertia's
diagonal in those axes (the products of inertia are dropped: kit parts are symmetric about
their axes). A part given only as half extents is one box, as before.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pybullet as p

from ikeabot.kit.model import PartType, Shape, frozen_array
from ikeabot.transforms import pose_to_pq


@dataclass(frozen=True)
class MassProperties:
    """Volume (m^3), centre of mass (part frame) and inertia about it per unit density."""

    volume: float
    com: np.ndarray
    inertia: np.ndarray  # 3 x 3, part axes, for density 1 (multiply by the density)

    def scaled(self, mass: float) -> np.ndarray:
        """The inertia tensor of a part of ``mass`` with this shape."""
        return self.inertia * (mass / self.volume)


def _primitive(shape: Shape) -> tuple[float, np.ndarray]:
    """Volume and inertia (unit density, about the shape's centre, its own axes)."""
    if shape.kind == "box":
        a, b, c = (2.0 * h for h in shape.half_extents)
        v = a * b * c
        return v, np.diag([b * b + c * c, a * a + c * c, a * a + b * b]) * v / 12.0
    if shape.kind == "cylinder":
        r, h = shape.radius, shape.height
        v = math.pi * r * r * h
        side = v * (3.0 * r * r + h * h) / 12.0
        return v, np.diag([side, side, v * r * r / 2.0])
    if shape.kind == "sphere":
        r = shape.radius
        v = 4.0 / 3.0 * math.pi * r**3
        return v, np.eye(3) * (0.4 * v * r * r)
    raise ValueError(f"not a primitive: {shape.kind}")


def _mesh_props(shape: Shape) -> tuple[float, np.ndarray, np.ndarray]:
    """Volume, centroid and inertia (unit density, about the centroid) in the shape's frame."""
    import trimesh

    mesh = trimesh.Trimesh(np.asarray(shape.vertices), np.asarray(shape.faces), process=True)
    if not mesh.is_volume:
        mesh = mesh.convex_hull
    mesh.density = 1.0
    return float(mesh.volume), np.asarray(mesh.center_mass), np.asarray(mesh.moment_inertia)


def mass_properties(shapes: Sequence[Shape]) -> MassProperties:
    """The part's volume, centre of mass and inertia (unit density) from its shapes."""
    parts: list[tuple[float, np.ndarray, np.ndarray]] = []  # volume, centre, inertia (part axes)
    for s in shapes:
        T = np.asarray(s.transform, float)
        R = T[:3, :3]
        if s.kind == "mesh":
            v, c, inertia = _mesh_props(s)
            centre = R @ c + T[:3, 3]
        else:
            v, inertia = _primitive(s)
            centre = T[:3, 3].copy()
        parts.append((v, centre, R @ inertia @ R.T))
    volume = sum(v for v, _, _ in parts)
    if volume <= 0.0:
        raise ValueError("the part's shapes have no volume")
    com = sum(v * c for v, c, _ in parts) / volume
    total = np.zeros((3, 3))
    for v, c, inertia in parts:
        d = c - com
        total += inertia + v * (np.dot(d, d) * np.eye(3) - np.outer(d, d))  # parallel axes
    return MassProperties(volume, com, total)


def box_shape(half_extents: Sequence[float], centre: Sequence[float]) -> Shape:
    """One axis-aligned box (a part given only as its half extents)."""
    T = np.eye(4)
    T[:3, 3] = centre
    return Shape("box", frozen_array(T), half_extents=tuple(float(h) for h in half_extents))


def shapes_in(shapes: Sequence[Shape], T_frame_part: np.ndarray) -> tuple[Shape, ...]:
    """The part's shapes in another frame of the part (the skills' bar frame, say), for a
    `PartSpec`; none for a part that is one axis-aligned box, which the world builds from its
    half extents (as it always has)."""
    if len(shapes) == 1 and shapes[0].kind == "box":
        R = np.asarray(shapes[0].transform)[:3, :3]
        if np.allclose(np.abs(R), np.eye(3), atol=1e-6):
            return ()
    T = np.asarray(T_frame_part, float)
    return tuple(replace(s, transform=frozen_array(T @ np.asarray(s.transform))) for s in shapes)


def _trimesh_of(shape: Shape):
    """The shape as a closed triangle mesh in the part frame (for outline queries)."""
    import trimesh

    if shape.kind == "box":
        mesh = trimesh.creation.box(extents=[2.0 * h for h in shape.half_extents])
    elif shape.kind == "cylinder":
        mesh = trimesh.creation.cylinder(radius=shape.radius, height=shape.height, sections=64)
    elif shape.kind == "sphere":
        mesh = trimesh.creation.icosphere(subdivisions=3, radius=shape.radius)
    else:
        mesh = trimesh.Trimesh(np.asarray(shape.vertices), np.asarray(shape.faces))
    mesh.apply_transform(np.asarray(shape.transform, float))
    return mesh


def outline_y(shapes: Sequence[Shape], x: float, z: float) -> tuple[float, float] | None:
    """Where the line (x, ., z) of the part frame enters and leaves the part's shapes: the
    y span of its outline there (a round seat's edge), or None when it misses them all."""
    import trimesh

    ys: list[float] = []
    for shape in shapes:
        mesh = _trimesh_of(shape)
        segments = trimesh.intersections.mesh_plane(mesh, [1.0, 0.0, 0.0], [x, 0.0, 0.0])
        for p0, p1 in segments:  # the outline at x; where it crosses height z
            z0, z1 = float(p0[2]), float(p1[2])
            if min(z0, z1) <= z <= max(z0, z1) and z0 != z1:
                ys.append(float(p0[1] + (p1[1] - p0[1]) * (z - z0) / (z1 - z0)))
            elif z0 == z1 == z:
                ys += [float(p0[1]), float(p1[1])]
    return (min(ys), max(ys)) if ys else None


def _mesh_file(shape: Shape, scratch: Path, hull: bool) -> str:
    import trimesh

    mesh = trimesh.Trimesh(np.asarray(shape.vertices), np.asarray(shape.faces), process=True)
    if hull:
        mesh = mesh.convex_hull
    scratch.mkdir(parents=True, exist_ok=True)
    path = scratch / f"mesh{len(list(scratch.iterdir()))}.obj"
    mesh.export(path)
    return str(path)


def _shape_arrays(
    shapes: Sequence[Shape], com: np.ndarray, scratch: Path, collision: bool
) -> dict[str, list]:
    kinds = {"box": p.GEOM_BOX, "cylinder": p.GEOM_CYLINDER, "sphere": p.GEOM_SPHERE}
    out: dict[str, list] = {
        k: [] for k in ("types", "radii", "half", "lengths", "files", "pos", "orn")
    }
    for s in shapes:
        T = np.asarray(s.transform, float).copy()
        T[:3, 3] -= com
        pos, quat = pose_to_pq(T)
        out["types"].append(p.GEOM_MESH if s.kind == "mesh" else kinds[s.kind])
        out["radii"].append(float(s.radius))
        out["half"].append([float(h) for h in s.half_extents])
        out["lengths"].append(float(s.height))
        out["files"].append(_mesh_file(s, scratch, collision) if s.kind == "mesh" else "")
        out["pos"].append(list(pos))
        out["orn"].append(list(quat))
    return out


def create_body(
    client: int,
    shapes: Sequence[Shape],
    mass: float,
    com_pose: np.ndarray,
    color: Sequence[float],
    scratch: Path,
    com: np.ndarray | None = None,
) -> int:
    """A body of ``mass`` made of ``shapes`` (part frame), its centre of mass (``com``, by
    default from the geometry) at ``com_pose`` in the world. Mesh files go to ``scratch``."""
    props = mass_properties(shapes)
    com = props.com if com is None else np.asarray(com, float)
    c = _shape_arrays(shapes, com, scratch, collision=True)
    v = _shape_arrays(shapes, com, scratch, collision=False)
    if len(shapes) == 1:
        cs, vs = _single(client, c, v)
    else:
        cs, vs = _arrays(client, c, v)
    pos, quat = pose_to_pq(com_pose)
    body = p.createMultiBody(mass, cs, vs, pos, quat, physicsClientId=client)
    inertia = props.scaled(mass)
    shift = props.com - com  # a centre of mass given apart from the geometry's
    inertia = inertia + mass * (np.dot(shift, shift) * np.eye(3) - np.outer(shift, shift))
    p.changeDynamics(
        body, -1, localInertiaDiagonal=[float(x) for x in np.diag(inertia)], physicsClientId=client
    )
    p.changeVisualShape(body, -1, rgbaColor=list(color), physicsClientId=client)
    return body


def _single(client: int, c: dict[str, list], v: dict[str, list]) -> tuple[int, int]:
    """One shape: pybullet's own shape (not a compound of one)."""

    def size(d: dict[str, list], length_word: str) -> dict:
        if d["files"][0]:
            return {"fileName": d["files"][0]}
        return {"radius": d["radii"][0], "halfExtents": d["half"][0], length_word: d["lengths"][0]}

    cs = p.createCollisionShape(
        c["types"][0],
        collisionFramePosition=c["pos"][0],
        collisionFrameOrientation=c["orn"][0],
        physicsClientId=client,
        **size(c, "height"),
    )
    vs = p.createVisualShape(
        v["types"][0],
        visualFramePosition=v["pos"][0],
        visualFrameOrientation=v["orn"][0],
        physicsClientId=client,
        **size(v, "length"),
    )
    return cs, vs


def _arrays(client: int, c: dict[str, list], v: dict[str, list]) -> tuple[int, int]:
    """Several shapes: a compound collision shape and a visual shape array."""
    n = len(c["types"])
    cs = p.createCollisionShapeArray(
        shapeTypes=c["types"],
        radii=c["radii"],
        halfExtents=c["half"],
        lengths=c["lengths"],
        fileNames=c["files"],
        meshScales=[[1.0, 1.0, 1.0]] * n,
        collisionFramePositions=c["pos"],
        collisionFrameOrientations=c["orn"],
        physicsClientId=client,
    )
    vs = p.createVisualShapeArray(
        shapeTypes=v["types"],
        radii=v["radii"],
        halfExtents=v["half"],
        lengths=v["lengths"],
        fileNames=v["files"],
        meshScales=[[1.0, 1.0, 1.0]] * n,
        visualFramePositions=v["pos"],
        visualFrameOrientations=v["orn"],
        physicsClientId=client,
    )
    return cs, vs


__all__ = [
    "MassProperties",
    "box_shape",
    "create_body",
    "mass_properties",
    "outline_y",
    "shapes_in",
]


def _on_axis(point: np.ndarray, p: np.ndarray, a: np.ndarray, tol: float) -> bool:
    d = point - p
    return bool(np.linalg.norm(d - np.dot(d, a) * a) <= tol)


def _mesh_is_revolved(shape: Shape, p: np.ndarray, a: np.ndarray, tol: float) -> bool:
    """Whether a mesh's vertices lie on rings about the axis that are fine enough that the
    faceted ring differs from its circle by at most `tol` (a 64-gon leg is round, a square
    leg is not): per height, every vertex at one radius, no angular gap too wide."""
    T = np.asarray(shape.transform, float)
    pts = np.asarray(shape.vertices, float) @ T[:3, :3].T + T[:3, 3] - p
    h = pts @ a
    radial = pts - np.outer(h, a)
    r = np.linalg.norm(radial, axis=1)
    u = np.cross(a, [1.0, 0.0, 0.0] if abs(a[0]) < 0.9 else [0.0, 1.0, 0.0])
    u /= np.linalg.norm(u)
    v = np.cross(a, u)
    phi = np.arctan2(radial @ v, radial @ u)
    for level in np.unique(np.round(h / tol)):
        ring = (np.round(h / tol) == level) & (r > tol)
        if not ring.any():
            continue
        rr = r[ring]
        if rr.max() - rr.min() > tol:
            return False
        angles = np.sort(phi[ring])
        gap = np.max(np.diff(np.concatenate([angles, [angles[0] + 2.0 * math.pi]])))
        if rr.max() * (1.0 - math.cos(gap / 2.0)) > tol:
            return False
    return True


def is_solid_of_revolution(
    shapes: Sequence[Shape], point: Sequence[float], direction: Sequence[float], tol: float = 5e-4
) -> bool:
    """Whether every shape (part frame) is unchanged, within `tol` metres, by any turn about
    the axis through `point` along `direction`: spheres centred on it, cylinders along it,
    meshes revolved about it (boxes never)."""
    p = np.asarray(point, float)
    a = np.asarray(direction, float)
    a = a / np.linalg.norm(a)
    for s in shapes:
        T = np.asarray(s.transform, float)
        if s.kind == "sphere":
            ok = _on_axis(T[:3, 3], p, a, tol)
        elif s.kind == "cylinder":
            ok = _on_axis(T[:3, 3], p, a, tol) and abs(abs(float(T[:3, 2] @ a)) - 1.0) < 1e-6
        elif s.kind == "mesh":
            ok = _mesh_is_revolved(s, p, a, tol)
        else:
            ok = False
        if not ok:
            return False
    return bool(shapes)


def spin_axis(part_type: PartType) -> tuple[np.ndarray, np.ndarray] | None:
    """The axis (point, unit direction; part frame) of one of the part's holes about which the
    whole part -- its shapes and all its holes -- is a solid of revolution, so that a turn
    about it changes nothing (a round leg on its dowel); None when there is none."""
    holes = part_type.holes
    for hole in holes:
        p = np.asarray(hole.position, float)
        a = np.asarray(hole.direction, float)
        a = a / np.linalg.norm(a)
        if not is_solid_of_revolution(part_type.shapes, p, a):
            continue
        if all(
            _on_axis(np.asarray(h.position, float), p, a, 5e-4)
            and abs(
                abs(float(np.dot(np.asarray(h.direction, float), a)))
                - float(np.linalg.norm(h.direction))
            )
            < 1e-6
            for h in holes
        ):
            return p, a
    return None
