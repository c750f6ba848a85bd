"""Part geometry: OpenRAVE KinBody XML (box, cylinder, sphere, trimesh) or a mesh file.

KinBody conventions follow OpenRAVE's XML reader: `Extents` are half sizes; `Translation`
adds up and `RotationAxis` (axis, angle in degrees), `RotationMat` (row-major) and `Quat`
(w x y z) turn the orientation; cylinders run along the y axis. Mesh files (STL, OBJ, PLY,
GLB, ...) are read by trimesh and split into connected pieces. Every file a kit names must
stay inside the kit's folder.
"""

from __future__ import annotations

import math
from pathlib import Path
from xml.etree.ElementTree import Element, ParseError

import numpy as np
from defusedxml import DefusedXmlException
from defusedxml import ElementTree as SafeET

from ikeabot.kit.errors import KitError
from ikeabot.kit.model import Shape, frozen_array

MESH_SUFFIXES = (".stl", ".obj", ".ply", ".glb", ".gltf", ".off")
MAX_MESH_BYTES = 64 * 1024 * 1024  # a mesh file; docs/limits.md
_MAX_SHOWN = 60  # characters of a value echoed in a message


def resolve_inside(base: Path, name: object, kit_folder: Path, file: str, field: str) -> Path:
    """The file `name` relative to `base`, refusing anything that leaves `kit_folder`."""
    if not isinstance(name, str) or not name.strip():
        raise KitError(file, field, f"expected a file name, got {_show(name)}")
    relative = Path(name.strip())
    if "\\" in name and not (base / relative).is_file():
        relative = Path(name.strip().replace("\\", "/"))  # a kit written on Windows
    if relative.is_absolute():
        raise KitError(
            file, field, f"{_show(name)} is an absolute path; name a file inside the kit folder"
        )
    resolved = (base / relative).resolve()
    if not resolved.is_relative_to(kit_folder.resolve()):
        raise KitError(file, field, f"{_show(name)} lies outside the kit folder")
    if not resolved.is_file():
        raise KitError(file, field, f"geometry file {_show(name)} not found")
    return resolved


def load_geometry(
    path: Path, display: str, kit_folder: Path, file: str, field: str
) -> tuple[Shape, ...]:
    """Shapes of one part from `path`; `display` names the file in messages."""
    suffix = path.suffix.lower()
    if suffix == ".xml":
        return _load_kinbody(path, display, kit_folder)
    if suffix in MESH_SUFFIXES:
        return _load_mesh(path, display, np.eye(4), np.ones(3))
    raise KitError(
        file,
        field,
        f"unsupported geometry format '{path.suffix}' (use KinBody .xml or {', '.join(MESH_SUFFIXES)})",
    )


def _show(value: object) -> str:
    text = repr(value) if not isinstance(value, str) else f"'{value}'"
    return text if len(text) <= _MAX_SHOWN else text[: _MAX_SHOWN - 3] + "..."


# ---- KinBody XML ---------------------------------------------------------------------------


def _tag(element: Element) -> str:
    return element.tag.lower() if isinstance(element.tag, str) else ""


def _load_kinbody(path: Path, display: str, kit_folder: Path) -> tuple[Shape, ...]:
    try:
        root = SafeET.parse(path).getroot()
    except ParseError as err:
        line, _column = err.position
        raise KitError(display, f"line {line}", f"malformed XML: {err}") from None
    except DefusedXmlException as err:
        raise KitError(display, "<xml>", f"refused unsafe XML: {err}") from None
    if _tag(root) != "kinbody":
        raise KitError(display, root.tag, "the root element must be <KinBody>")
    if "file" in {key.lower() for key in root.attrib}:
        raise KitError(
            display, "KinBody", "KinBody file= includes are not supported; inline the bodies"
        )
    bodies = [child for child in root if _tag(child) == "body"]
    if not bodies:
        raise KitError(display, "KinBody", "no <Body> element")
    shapes: list[Shape] = []
    for b, body in enumerate(bodies):
        body_field = f"KinBody/Body[{b}]"
        body_pose = _pose_of(body, display, body_field)
        geoms = [child for child in body if _tag(child) == "geom"]
        for g, geom in enumerate(geoms):
            geom_field = f"{body_field}/Geom[{g}]"
            shapes.extend(
                _geom_shapes(geom, body_pose, display, geom_field, path.parent, kit_folder)
            )
    if not shapes:
        raise KitError(display, "KinBody", "no <Geom> with geometry in any <Body>")
    return tuple(shapes)


def _numbers(element: Element, count: tuple[int, ...], display: str, field: str) -> list[float]:
    words = (element.text or "").split()
    if len(words) not in count:
        want = " or ".join(str(c) for c in count)
        raise KitError(display, field, f"expected {want} numbers, got {len(words)}")
    try:
        values = [float(word) for word in words]
    except ValueError:
        raise KitError(
            display, field, f"expected numbers, got '{(element.text or '').strip()}'"
        ) from None
    if not all(math.isfinite(v) for v in values):
        raise KitError(display, field, "numbers must be finite")
    return values


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = axis / np.linalg.norm(axis)
    x, y, z = axis
    k = np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])
    return np.eye(3) + math.sin(angle) * k + (1.0 - math.cos(angle)) * (k @ k)


def _pose_of(element: Element, display: str, field: str) -> np.ndarray:
    """The pose given by the transform children of a Body or Geom, in OpenRAVE's order."""
    rotation = np.eye(3)
    translation = np.zeros(3)
    for child in element:
        tag = _tag(child)
        child_field = f"{field}/{child.tag}"
        if tag == "translation":
            translation = translation + np.array(_numbers(child, (3,), display, child_field))
        elif tag == "rotationaxis":
            x, y, z, degrees = _numbers(child, (4,), display, child_field)
            if math.hypot(x, y, z) < 1e-12:
                raise KitError(display, child_field, "the rotation axis has zero length")
            rotation = _axis_angle(np.array([x, y, z]), math.radians(degrees)) @ rotation
        elif tag == "rotationmat":
            matrix = np.array(_numbers(child, (9,), display, child_field)).reshape(3, 3)
            if (
                not np.allclose(matrix @ matrix.T, np.eye(3), atol=1e-6)
                or np.linalg.det(matrix) < 0
            ):
                raise KitError(display, child_field, "not a rotation matrix")
            rotation = matrix @ rotation
        elif tag == "quat":
            quat = np.array(_numbers(child, (4,), display, child_field))
            norm = np.linalg.norm(quat)
            if norm < 1e-12:
                raise KitError(display, child_field, "the quaternion has zero length")
            w, x, y, z = quat / norm
            matrix = np.array(
                [
                    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
                ]
            )
            rotation = matrix @ rotation
        elif tag == "offsetfrom":
            raise KitError(
                display,
                child_field,
                "<offsetfrom> is not supported; give poses in the KinBody frame",
            )
    pose = np.eye(4)
    pose[:3, :3] = rotation
    pose[:3, 3] = translation
    return pose


def _child(element: Element, name: str) -> Element | None:
    for child in element:
        if _tag(child) == name:
            return child
    return None


def _positive(
    element: Element | None, name: str, count: int, display: str, field: str
) -> list[float]:
    if element is None:
        raise KitError(display, f"{field}/{name}", f"missing <{name}>")
    values = _numbers(element, (count,), display, f"{field}/{name}")
    if any(v <= 0 for v in values):
        raise KitError(display, f"{field}/{name}", "sizes must be positive")
    return values


def _geom_shapes(
    geom: Element, body_pose: np.ndarray, display: str, field: str, folder: Path, kit_folder: Path
) -> list[Shape]:
    kind = geom.get("type", "").lower()
    pose = body_pose @ _pose_of(geom, display, field)
    if kind == "box":
        half = _positive(_child(geom, "extents"), "Extents", 3, display, field)
        return [Shape("box", frozen_array(pose), half_extents=(half[0], half[1], half[2]))]
    if kind == "sphere":
        (radius,) = _positive(_child(geom, "radius"), "Radius", 1, display, field)
        return [Shape("sphere", frozen_array(pose), radius=radius)]
    if kind == "cylinder":
        (radius,) = _positive(_child(geom, "radius"), "Radius", 1, display, field)
        (height,) = _positive(_child(geom, "height"), "Height", 1, display, field)
        along_y = np.eye(4)
        along_y[:3, :3] = _axis_angle(np.array([1.0, 0.0, 0.0]), math.pi / 2)
        return [Shape("cylinder", frozen_array(pose @ along_y), radius=radius, height=height)]
    if kind == "trimesh":
        source = _child(geom, "data")
        if source is None:
            source = _child(geom, "render")
        if source is None:
            raise KitError(display, f"{field}/Data", "a trimesh Geom needs <Data> or <Render>")
        words = (source.text or "").split()
        source_field = f"{field}/{source.tag}"
        if not words:
            raise KitError(display, source_field, "missing mesh file name")
        scale = np.ones(3)
        if len(words) > 1:
            scale_element = Element("scale")
            scale_element.text = " ".join(words[1:])
            values = _numbers(scale_element, (1, 3), display, source_field)
            scale = np.array(values * 3 if len(values) == 1 else values)
        mesh_path = resolve_inside(folder, words[0], kit_folder, display, source_field)
        return list(_load_mesh(mesh_path, display, pose, scale))
    raise KitError(
        display,
        f"{field}",
        f"unsupported Geom type '{geom.get('type', '')}' (box, cylinder, sphere, trimesh)",
    )


# ---- meshes --------------------------------------------------------------------------------


def _check_mesh_file(path: Path, display: str) -> None:
    """Refuse what trimesh reports badly: huge files, binary STL whose length does not match
    its triangle count (trimesh then guesses a text encoding with a module we do not ship),
    ASCII STL that is not text, OBJ lines with too few numbers or faces out of range."""
    size = path.stat().st_size
    if size > MAX_MESH_BYTES:
        raise KitError(display, "<mesh>", f"larger than {MAX_MESH_BYTES:,} bytes, the limit")
    suffix = path.suffix.lower()
    if suffix == ".stl":
        data = path.read_bytes()
        if len(data) >= 84:
            triangles = int.from_bytes(data[80:84], "little")
            if len(data) == 84 + 50 * triangles:
                return  # a well-formed binary STL
        if not data.lstrip().lower().startswith(b"solid"):
            want = f"{84 + 50 * triangles:,}" if len(data) >= 84 else "at least 84"
            raise KitError(
                display,
                "<mesh>",
                f"malformed binary STL: {len(data):,} bytes, its header needs {want} (truncated?)",
            )
        try:
            data.decode("ascii")
        except UnicodeDecodeError as err:
            raise KitError(
                display, "<mesh>", f"malformed ASCII STL: a non-ASCII byte at {err.start:,}"
            ) from None
    elif suffix == ".obj":
        _check_obj(path.read_bytes(), display)


def _check_obj(data: bytes, display: str) -> None:
    try:
        lines = data.decode("utf-8").splitlines()
    except UnicodeDecodeError as err:
        raise KitError(display, "<mesh>", f"OBJ is not UTF-8 text (byte {err.start:,})") from None
    vertices = sum(1 for line in lines if line.split()[:1] == ["v"])
    for number, line in enumerate(lines, 1):
        words = line.split()
        if not words or words[0] not in ("v", "f"):
            continue
        where = f"line {number}"
        if words[0] == "v":
            try:
                values = [float(w) for w in words[1:4]]
            except ValueError:
                raise KitError(display, where, "a vertex needs 3 numbers") from None
            if len(values) < 3:
                raise KitError(display, where, f"a vertex needs 3 numbers, got {len(values)}")
            continue
        if len(words) < 4:
            raise KitError(
                display, where, f"a face needs at least 3 vertices, got {len(words) - 1}"
            )
        for word in words[1:]:
            head = word.split("/")[0]
            try:
                index = int(head)
            except ValueError:
                raise KitError(
                    display, where, f"'{_show(word)[1:-1]}' is not a vertex index"
                ) from None
            if index == 0 or abs(index) > vertices:
                raise KitError(
                    display,
                    where,
                    f"vertex index {index} is out of range: the file has {vertices} vertices "
                    "(truncated?)",
                )


def _load_mesh(path: Path, display: str, pose: np.ndarray, scale: np.ndarray) -> tuple[Shape, ...]:
    import trimesh  # imported here: trimesh costs a noticeable start-up time

    _check_mesh_file(path, display)
    try:
        scene = trimesh.load(str(path), force="scene")
        meshes = scene.dump()
    except Exception as err:  # noqa: BLE001 - any reader failure is a bad input file
        raise KitError(display, "<mesh>", f"cannot read mesh: {_show(str(err))[1:-1]}") from None
    shapes: list[Shape] = []
    for mesh in meshes:
        if not isinstance(mesh, trimesh.Trimesh) or len(mesh.faces) == 0:
            continue
        for piece in mesh.split(only_watertight=False) or [mesh]:
            vertices = np.asarray(piece.vertices, dtype=float) * scale
            if not np.all(np.isfinite(vertices)):
                raise KitError(display, "<mesh>", "mesh vertices must be finite")
            faces = np.array(piece.faces, dtype=np.int64)
            faces.setflags(write=False)
            shapes.append(
                Shape("mesh", frozen_array(pose), vertices=frozen_array(vertices), faces=faces)
            )
    if not shapes:
        raise KitError(display, "<mesh>", "the file holds no triangles")
    return tuple(shapes)
