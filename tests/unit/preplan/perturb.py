"""Perturb our kits the way real CAD models are perturbed, and check the shape is recovered.

Real models converted to kits differ from hand-drawn ones in five ways, each a knob here:

- approximate collision primitives: every box face moved out (grown, overlapping its
  neighbour at the joint) or in (shrunk, so the holes, placed on the visual mesh, sit off the
  geometry) by a random amount in `resize`;
- holes not exactly where their partners are: each moved by up to `hole_jitter`;
- parts drawn as several primitives (`pieces`): a box longer than 20 cm is cut into up to
  that many boxes, each resized on its own (so the seams overlap or gap by a few mm);
- congruent parts listed as separate part types (`split`): a type of two or more parts becomes
  two types under different names, the second drawn in its own frame (a random rigid motion)
  with its holes in a shuffled order;
- parts drawn in arbitrary frames (`turn_frames`): every type's frame is a random rigid motion
  of the original, so nothing lines up with the axes and a part held by a single hole must be
  turned by its geometry, not by its axes;
- hole axes drilled a few degrees off (`axis_error_deg`), and holes moved along their axis
  (`axial_offset`), so two holes that meet are neither coaxial nor coincident;
- a leg drawn as a box and a cylinder (`cylinders`): a long thin box is cut across, and one
  piece becomes the cylinder inscribed in it, overlapping the other by 3 mm.

Holes stay where the true assembly has them, so the unperturbed kit's assembly is the truth.
`recovered` compares a found assembly with it as the issue measures real models: every part
within 5 mm of its true pose relative to the base part (its solids' sampled points, as a set,
so a part's own symmetry does not count), parts of one original type interchangeable.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment
from scipy.spatial.transform import Rotation

from ikeabot.kit.model import Kit, PartType, Shape
from ikeabot.preplan import Assembly, PreplanResult
from ikeabot.preplan.congruence import hausdorff, shape_points
from ikeabot.preplan.rigid import invert


@dataclass(frozen=True)
class Level:
    """How hard a perturbation is (lengths in meters)."""

    name: str
    resize: tuple[float, float] = (0.0, 0.0)  # each box face moves out by an amount in this
    hole_jitter: float = 0.0
    split: bool = False
    turn_frames: bool = False
    pieces: int = 1  # a long box becomes up to this many boxes, each resized on its own
    axis_error_deg: float = 0.0  # each hole's axis turned by up to this
    axial_offset: float = 0.0  # each hole moved along its axis by up to this, either way
    cylinders: bool = False  # a leg-like box becomes a box and a cylinder


LEVELS = (
    Level("exact"),
    Level("mild", resize=(-0.002, 0.002), hole_jitter=0.0005, split=True),
    Level(
        "real", resize=(-0.012, 0.0035), hole_jitter=0.001, split=True, turn_frames=True, pieces=2
    ),
    Level(
        "rough", resize=(-0.031, 0.004), hole_jitter=0.0015, split=True, turn_frames=True, pieces=3
    ),
    Level(
        "skewed",
        resize=(-0.012, 0.0035),
        hole_jitter=0.001,
        split=True,
        turn_frames=True,
        pieces=2,
        axis_error_deg=3.0,
        axial_offset=0.002,
        cylinders=True,
    ),
)


@dataclass(frozen=True, eq=False)
class Origin:
    """A perturbed part type: the original type it draws, and `motion` (original frame to its
    frame); `first` is the index in the original type of its first part."""

    type: str
    motion: np.ndarray
    first: int


@dataclass(frozen=True, eq=False)
class Perturbed:
    path: Path
    truth: Assembly
    origins: dict[str, Origin]


# ---- writing a kit ----


def _matrix_text(pose: np.ndarray) -> str:
    rotation = " ".join(f"{v:.12g}" for v in pose[:3, :3].ravel())
    translation = " ".join(f"{v:.12g}" for v in pose[:3, 3])
    return f"<Translation>{translation}</Translation><RotationMat>{rotation}</RotationMat>"


_ALONG_Y = np.eye(4)
_ALONG_Y[:3, :3] = Rotation.from_euler("x", 90, degrees=True).as_matrix()


def _geometry_xml(name: str, shapes: list[tuple[Shape, np.ndarray]], folder: Path) -> str:
    """A KinBody for `shapes`, each with its pose in the new part frame."""
    geoms = []
    meshes = []
    for shape, pose in shapes:
        if shape.kind == "box":
            extents = " ".join(f"{v:.12g}" for v in shape.half_extents)
            geoms.append(
                f'<Geom type="box"><Extents>{extents}</Extents>{_matrix_text(pose)}</Geom>'
            )
        elif shape.kind == "cylinder":
            geom_pose = pose @ invert(_ALONG_Y)
            geoms.append(
                f'<Geom type="cylinder"><Radius>{shape.radius:.12g}</Radius>'
                f"<Height>{shape.height:.12g}</Height>{_matrix_text(geom_pose)}</Geom>"
            )
        elif shape.kind == "sphere":
            geoms.append(
                f'<Geom type="sphere"><Radius>{shape.radius:.12g}</Radius>{_matrix_text(pose)}</Geom>'
            )
        else:
            vertices = np.asarray(shape.vertices) @ pose[:3, :3].T + pose[:3, 3]
            meshes.append((vertices, np.asarray(shape.faces)))
    if meshes:
        lines, offset = [], 1
        for vertices, faces in meshes:
            lines += [f"v {x:.12g} {y:.12g} {z:.12g}" for x, y, z in vertices]
            lines += [f"f {a + offset} {b + offset} {c + offset}" for a, b, c in faces]
            offset += len(vertices)
        (folder / f"{name}.obj").write_text("\n".join(lines) + "\n")
        geoms.append(f'<Geom type="trimesh"><Data>{name}.obj</Data></Geom>')
    body = "\n    ".join(geoms)
    return f'<KinBody name="{name}">\n  <Body name="{name}">\n    {body}\n  </Body>\n</KinBody>\n'


def _resized(shape: Shape, rng: np.random.Generator, level: Level) -> Shape:
    """The shape with each box face moved out by a random amount within `level.resize`."""
    if shape.kind != "box" or level.resize == (0.0, 0.0):
        return shape
    half = np.asarray(shape.half_extents)
    low, high = level.resize
    minus = rng.uniform(low, high, 3)
    plus = rng.uniform(low, high, 3)
    minus = np.maximum(minus, -0.4 * half)  # never shrink a board away
    plus = np.maximum(plus, -0.4 * half)
    new_half = half + (minus + plus) / 2
    shift = (plus - minus) / 2
    pose = np.array(shape.transform)
    pose[:3, 3] = pose[:3, 3] + pose[:3, :3] @ shift
    return Shape("box", pose, half_extents=tuple(float(v) for v in new_half))


def _leg_pieces(shape: Shape, rng: np.random.Generator, level: Level) -> list[Shape] | None:
    """A leg-like box (its length at least 4 times its thickness, its section within a
    factor 2 square) as a box and the cylinder inscribed in the rest, 3 mm into the box."""
    half = np.asarray(shape.half_extents)
    axis = int(np.argmax(half))
    section = np.delete(half, axis)
    if half[axis] < 4 * section.max() or section.max() > 2 * section.min():
        return None
    cut = rng.uniform(0.3, 0.7) * 2 * half[axis] - half[axis]
    side = 1.0 if rng.random() < 0.5 else -1.0  # the cylinder on the + or the - end
    pose = np.array(shape.transform)
    rotation = pose[:3, :3]
    box_low, box_high = (-half[axis], cut) if side > 0 else (cut, half[axis])
    cyl_low, cyl_high = (cut - 0.003, half[axis]) if side > 0 else (-half[axis], cut + 0.003)
    box_half = half.copy()
    box_half[axis] = (box_high - box_low) / 2
    shift = np.zeros(3)
    shift[axis] = (box_high + box_low) / 2
    box_pose = pose.copy()
    box_pose[:3, 3] = pose[:3, 3] + rotation @ shift
    box = _resized(
        Shape("box", box_pose, half_extents=tuple(float(v) for v in box_half)), rng, level
    )
    shift = np.zeros(3)
    shift[axis] = (cyl_high + cyl_low) / 2
    cyl_pose = np.eye(4)
    cyl_pose[:3, :3] = rotation[:, [(axis + 1) % 3, (axis + 2) % 3, axis]]  # z along the leg
    cyl_pose[:3, 3] = pose[:3, 3] + rotation @ shift
    cylinder = Shape(
        "cylinder", cyl_pose, radius=float(section.min()), height=float(cyl_high - cyl_low)
    )
    return [box, cylinder]


def _pieces(shape: Shape, rng: np.random.Generator, level: Level) -> list[Shape]:
    """A box longer than 20 cm cut across its longest axis into up to `level.pieces` boxes
    (real models draw a panel as several primitives), each then resized on its own; with
    `level.cylinders`, a leg as a box and a cylinder (`_leg_pieces`)."""
    if shape.kind == "box" and level.cylinders:
        legs = _leg_pieces(shape, rng, level)
        if legs is not None:
            return legs
    if shape.kind != "box" or level.pieces < 2:
        return [_resized(shape, rng, level)]
    half = np.asarray(shape.half_extents)
    axis = int(np.argmax(half))
    count = int(rng.integers(1, level.pieces + 1))
    if 2 * half[axis] < 0.2 or count < 2:
        return [_resized(shape, rng, level)]
    cuts = np.sort(rng.uniform(0.2, 0.8, count - 1))
    edges = np.concatenate([[-1.0], 2 * cuts - 1, [1.0]]) * half[axis]
    out = []
    for low, high in zip(edges[:-1], edges[1:], strict=True):
        piece_half = half.copy()
        piece_half[axis] = (high - low) / 2
        shift = np.zeros(3)
        shift[axis] = (high + low) / 2
        pose = np.array(shape.transform)
        pose[:3, 3] = pose[:3, 3] + pose[:3, :3] @ shift
        piece = Shape("box", pose, half_extents=tuple(float(v) for v in piece_half))
        out.append(_resized(piece, rng, level))
    return out


def _tilt(rng: np.random.Generator, direction: tuple[float, ...], degrees: float) -> np.ndarray:
    """A rotation turning `direction` by up to `degrees`, about a random perpendicular."""
    if degrees <= 0.0:
        return np.eye(3)
    axis = np.cross(np.asarray(direction), rng.normal(size=3))
    axis /= np.linalg.norm(axis)
    angle = math.radians(rng.uniform(0.0, degrees))
    return Rotation.from_rotvec(axis * angle).as_matrix()


def _random_motion(rng: np.random.Generator) -> np.ndarray:
    motion = np.eye(4)
    motion[:3, :3] = Rotation.random(random_state=rng).as_matrix()
    motion[:3, 3] = rng.uniform(-0.2, 0.2, 3)
    return motion


def _hole_text(
    part: PartType, index: int, motion: np.ndarray, jitter: np.ndarray, tilt: np.ndarray
) -> str:
    """A hole moved by `jitter` and its axis turned by `tilt` (3x3), both in the part frame,
    written in the frame `motion` takes the part to."""
    hole = part.holes[index]
    position = motion[:3, :3] @ (np.asarray(hole.position) + jitter) + motion[:3, 3]
    direction = motion[:3, :3] @ tilt @ np.asarray(hole.direction)
    diameter = hole.fastener if hole.fastener is not None else f"{hole.diameter:.12g}"
    text = (
        f"{{ diameter: {diameter}, position: [{', '.join(f'{v:.12g}' for v in position)}], "
        f"direction: [{', '.join(f'{v:.12g}' for v in direction)}]"
    )
    if hole.pass_through is not None:
        text += f", pass_through: {hole.pass_through:.12g}"
    return text + " }"


def perturb(kit: Kit, truth: Assembly, level: Level, seed: int, folder: Path) -> Perturbed:
    """Write a perturbed copy of `kit` into `folder`; `truth` is its unperturbed assembly."""
    rng = np.random.default_rng(seed)
    folder.mkdir(parents=True, exist_ok=True)
    blocks: list[str] = []
    counts: list[tuple[str, int]] = []
    extra_blocks: list[str] = []
    extra_counts: list[tuple[str, int]] = []
    origins: dict[str, Origin] = {}
    for part in kit.parts:
        shapes = [piece for shape in part.shapes for piece in _pieces(shape, rng, level)]
        jitter = [
            rng.normal(size=3) * level.hole_jitter / math.sqrt(3)
            if level.hole_jitter
            else np.zeros(3)
            for _ in part.holes
        ]
        jitter = [
            j
            if np.linalg.norm(j) <= level.hole_jitter
            else j * level.hole_jitter / np.linalg.norm(j)
            for j in jitter
        ]
        if level.axial_offset:  # (only then drawn: the other levels' cases stay as they were)
            jitter = [
                j + rng.uniform(-1.0, 1.0) * level.axial_offset * np.asarray(hole.direction)
                for j, hole in zip(jitter, part.holes, strict=True)
            ]
        tilts = [_tilt(rng, hole.direction, level.axis_error_deg) for hole in part.holes]
        chunks = [(part.name, part.count, 0)]
        if level.split and part.count >= 2:
            first = (part.count + 1) // 2
            chunks = [(part.name, first, 0), (f"{part.name}_copy", part.count - first, first)]
        for k, (name, count, start) in enumerate(chunks):
            motion = _random_motion(rng) if (level.turn_frames or k > 0) else np.eye(4)
            order = list(range(len(part.holes)))
            if k > 0:
                rng.shuffle(order)
            placed = [(shape, motion @ np.asarray(shape.transform)) for shape in shapes]
            (folder / f"{name}.xml").write_text(_geometry_xml(name, placed, folder))
            center = motion[:3, :3] @ np.asarray(part.center) + motion[:3, 3]
            holes = ",\n  ".join(_hole_text(part, i, motion, jitter[i], tilts[i]) for i in order)
            block = (
                f"{name}: {{ file: {name}.xml, center: [{', '.join(f'{v:.12g}' for v in center)}], "
                f"holes: [\n  {holes}\n] }}\n"
            )
            origins[name] = Origin(part.name, motion, start)
            (blocks if k == 0 else extra_blocks).append(block)
            (counts if k == 0 else extra_counts).append((name, count))
    all_counts = counts + extra_counts
    fasteners = ", ".join(f"{f.name}: {f.count}" for f in kit.fasteners)
    diameters = ", ".join(f"{f.name}: {f.diameter:.12g}" for f in kit.fasteners)
    text = (
        f"parts: {{{', '.join(f'{n}: {c}' for n, c in all_counts)}}}\n"
        f"attach_parts: {{{fasteners}}}\n"
        f"attach_diameters: {{{diameters}}}\n"
    )
    if kit.hole_diameters:
        text += f"hole_diameters: [{', '.join(f'{d:.12g}' for d in kit.hole_diameters)}]\n"
    path = folder / f"{kit.name}.yaml"
    path.write_text(text + "".join(blocks + extra_blocks))
    return Perturbed(path, truth, origins)


# ---- judging a result ----


def pose_errors(perturbed: Perturbed, result: PreplanResult) -> list[float]:
    """Per part, how far (m) its solids are from a true part's of its kind, matched one to one."""
    assembly = result.assembly
    assert assembly is not None
    truth = perturbed.truth
    classes = {c.name: c for c in result.classes}
    points = {p.name: shape_points(p) for p in truth.kit.parts}
    # Where each found part's original geometry lies, in the original base part's frame.
    base_origin = perturbed.origins[assembly.kit.parts[0].name]
    to_truth = invert(base_origin.motion)
    found: dict[str, list[np.ndarray]] = {}
    for placed in assembly.parts:
        lead = perturbed.origins[placed.type]
        motion = lead.motion
        if placed.type in classes:
            member, _ = classes[placed.type].origin(placed.index)
            motion = member.transform @ perturbed.origins[member.type].motion
            lead = perturbed.origins[member.type]
        pose = to_truth @ placed.transform @ motion
        cloud = points[lead.type]
        found.setdefault(lead.type, []).append(cloud @ pose[:3, :3].T + pose[:3, 3])
    errors: list[float] = []
    for part_type, clouds in found.items():
        wanted = [
            points[part_type] @ p.transform[:3, :3].T + p.transform[:3, 3]
            for p in truth.parts
            if p.type == part_type
        ]
        cost = np.array([[hausdorff(a, b) for b in wanted] for a in clouds])
        rows, cols = linear_sum_assignment(cost)
        errors += [float(cost[r, c]) for r, c in zip(rows, cols, strict=True)]
        if len(clouds) != len(wanted):
            errors.append(math.inf)
    return errors


def recovered(perturbed: Perturbed, result: PreplanResult, tolerance: float = 0.005) -> bool:
    """The issue's measure: an assembly with every part within `tolerance` of its true pose."""
    if result.assembly is None:
        return False
    return max(pose_errors(perturbed, result)) <= tolerance
