"""Whether the built assembly is turned over at the end (the blueprint's team action).

The cell builds an assembly on its base part lying with the face its parts join facing up
(the Lack's top upside down, legs up; a bookshelf's side panel lying on its outer face,
`work_frame`). The paper's robots then turn it over onto its legs. That is right when the
assembly, turned over, stands: its centre of mass above the footprint it would stand on.
When it would topple (a shelf's bottom board with the back board standing on its rear edge:
turned over, it would rest on that edge with the board overhanging), it is finished as
built and nothing is turned over. A base part joined on a side face (+-x, +-y) is finished
lying on it, as built: the flip turns an assembly over about a hinge, not onto its side.

`work_frames` lists every way the cell may lay the base part: with its joined face up (the
work frame above, first), then lying with the joined face's normal level, resting on one of
the four faces beside it (a bookshelf built lying on its back: every part stands on an edge),
the lowest assembly first. Which one the cell takes is the demo's choice (reach:
`ikeabot.demo.orientation`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np
from scipy.spatial import ConvexHull, QhullError

from ikeabot.preplan.model import Assembly
from ikeabot.transforms import pose, rot4, trans

#: A face of the base part's box by its outward normal in its frame: `top` = +z,
#: `bottom` = -z, the side faces by axis and sign.
Face = Literal["top", "bottom", "+x", "-x", "+y", "-y"]
NORMALS: dict[str, tuple[float, float, float]] = {
    "top": (0.0, 0.0, 1.0),
    "bottom": (0.0, 0.0, -1.0),
    "+x": (1.0, 0.0, 0.0),
    "-x": (-1.0, 0.0, 0.0),
    "+y": (0.0, 1.0, 0.0),
    "-y": (0.0, -1.0, 0.0),
}
#: Points this close (m) to the lowest one make up the footprint an assembly stands on.
FOOTPRINT_TOL = 0.002
#: The centre of mass must lie this far (m) inside the footprint's edge.
STABILITY_MARGIN = 0.005
#: A hole drilled up to this far (deg) off a face's normal opens on that face (a splayed
#: leg's hole); whether a bar goes into it at that tilt is the capability check's to say.
FACE_TILT_DEG = 30.0


def join_faces(assembly: Assembly) -> list[tuple[str, Face | None]]:
    """For each join end on the base part, the part joined there and the face of the base
    part's box it enters (None: none of its faces), in the joins' order."""
    root = assembly.frame
    ptype = assembly.kit.part(next(p.type for p in assembly.parts if p.name == root))
    lo, hi = ptype.bounds()
    out: list[tuple[str, Face | None]] = []
    for join in assembly.joins:
        for end, other in ((join.a, join.b), (join.b, join.a)):
            if end.part != root:
                continue
            hole = ptype.holes[end.hole]
            if end.end == "exit":
                pos, d = hole.exit_position, tuple(-v for v in hole.direction)
            else:
                pos, d = hole.position, hole.direction
            out.append((other.part, _face_of(pos, d, lo, hi)))
    return out


def joined_face(assembly: Assembly) -> Face | None:
    """The base part's face (in its frame, `top` = +z) that every join on it enters, or
    None when they enter several faces, or none of its box's faces."""
    faces = {face for _, face in join_faces(assembly)}
    return faces.pop() if len(faces) == 1 else None


def _face_of(pos, d, lo: np.ndarray, hi: np.ndarray) -> Face | None:
    """The box face a hole at `pos` opens on, going in along `d` (against the face's
    outward normal, within `FACE_TILT_DEG`), or None."""
    d = np.asarray(d, float) / np.linalg.norm(d)
    for face, n in NORMALS.items():
        k = int(np.argmax(np.abs(n)))
        side = hi[k] if n[k] > 0 else lo[k]
        if abs(pos[k] - side) < 1e-6 and d[k] * n[k] < -math.cos(math.radians(FACE_TILT_DEG)):
            return face  # type: ignore[return-value]
    return None


def face_up(face: Face, centre: np.ndarray) -> np.ndarray:
    """The work frame of a base part joined on `face` (in its part frame): a rotation about
    its box centre that turns the face's normal to +z, so the part rests on the opposite
    face. Identity for `top`; a half turn about x for `bottom` (its own inverse); a quarter
    turn about y or x for a side face."""
    c = np.asarray(centre, float)
    if face == "top":
        return np.eye(4)
    if face == "bottom":  # as the cell has always computed it (see `cell._from_base`)
        return trans(*c) @ rot4((1, 0, 0), math.pi) @ trans(*(-c))
    n = np.asarray(NORMALS[face])
    axis = np.cross(n, (0.0, 0.0, 1.0))  # turns n to +z by a quarter turn
    R = rot4(axis, -math.pi / 2)[:3, :3]  # the work frame's axes in the part frame
    return trans(*c) @ pose(np.round(R)) @ trans(*(-c))  # an exact signed permutation


def base_to_work(work: np.ndarray) -> np.ndarray:
    """The transform from the base part's frame into its work frame `work` (the cell's axes:
    a direction in the base part's frame, turned by this, is one in the cell): the inverse of
    `work`. The identity and the half turn are their own inverses and are used as they are,
    bit for bit (`ikeabot.demo.cell._from_base`)."""
    return work if np.allclose(work @ work, np.eye(4), atol=1e-12) else np.linalg.inv(work)


def work_frame(assembly: Assembly, centre: np.ndarray) -> np.ndarray | None:
    """The base part's work frame (`face_up` of `joined_face`), None when its parts join
    several faces."""
    face = joined_face(assembly)
    return None if face is None else face_up(face, centre)


@dataclass(frozen=True)
class WorkFrame:
    """One way to lay the base part: `frame` is the work frame in the part frame (its +z up
    in the cell, its +x the joined face's normal when lying, see `face_up` otherwise),
    `down` the base part's face it rests on, `joined` the face its parts join."""

    frame: np.ndarray
    down: Face
    joined: Face

    @property
    def lying(self) -> bool:
        """Whether the joined face's normal is level (the assembly built on its back or side)."""
        return self.down != OPPOSITE[self.joined]

    def describe(self) -> str:
        """How the base part lies, for messages."""
        if not self.lying:
            return f"lying on its {self.down} face, its joined {self.joined} face up"
        return f"on its {self.down} face, its joined {self.joined} face level"


OPPOSITE: dict[str, Face] = {
    "top": "bottom",
    "bottom": "top",
    "+x": "-x",
    "-x": "+x",
    "+y": "-y",
    "-y": "+y",
}


def lying_frame(joined: Face, down: Face, centre: np.ndarray) -> np.ndarray:
    """The work frame of a base part resting on `down` (a face beside `joined`): +z out of
    the face opposite `down`, +x the joined face's normal (the parts stand off towards the
    cell's free end), turned about the box centre."""
    x = np.asarray(NORMALS[joined], float)
    z = -np.asarray(NORMALS[down], float)
    R = np.column_stack([x, np.cross(z, x), z])  # the work frame's axes in the part frame
    c = np.asarray(centre, float)
    return trans(*c) @ pose(R) @ trans(*(-c))


def work_frames(assembly: Assembly, centre: np.ndarray) -> tuple[WorkFrame, ...]:
    """The ways the cell may lay the base part (see the module docstring): joined face up
    first, then lying on each face beside the joined one, the lowest built assembly first
    (ties in `NORMALS` order); none when its parts join several faces."""
    joined = joined_face(assembly)
    if joined is None:
        return ()
    first = WorkFrame(face_up(joined, centre), OPPOSITE[joined], joined)
    points, _, _ = _corners_and_mass(assembly)
    c = np.asarray(centre, float)
    lying = []
    for k, down in enumerate(NORMALS):
        if down in (joined, OPPOSITE[joined]):
            continue
        W = lying_frame(joined, down, c)  # type: ignore[arg-type]
        z = (points - c) @ W[:3, 2]
        lying.append((float(z.max() - z.min()), k, WorkFrame(W, down, joined)))  # type: ignore[arg-type]
    return (first, *(w for _, _, w in sorted(lying, key=lambda t: t[:2])))


def _corners_and_mass(assembly: Assembly) -> tuple[np.ndarray, np.ndarray, float]:
    """Every part's bounding-box corners in the base part's frame, the assembly's centre of
    mass (uniform density over the boxes) and its volume."""
    corners, weighted, total = [], np.zeros(3), 0.0
    for placed in assembly.parts:
        ptype = assembly.kit.part(placed.type)
        lo, hi = ptype.bounds()
        T = np.asarray(placed.transform, float)
        pts = ptype.corners() @ T[:3, :3].T + T[:3, 3]
        corners.append(pts)
        volume = float(np.prod(hi - lo))
        weighted += volume * pts.mean(axis=0)
        total += volume
    return np.vstack(corners), weighted / total, total


def stands(points: np.ndarray, com: np.ndarray) -> bool:
    """Whether a body with these points (z up) and centre of mass stands on its lowest ones."""
    low = points[points[:, 2] <= points[:, 2].min() + FOOTPRINT_TOL][:, :2]
    try:
        hull = ConvexHull(low)
    except (QhullError, ValueError):  # a line or a point: no area to stand on
        return False
    # hull.equations: n . p + c <= 0 inside, n a unit normal
    return bool(np.all(hull.equations[:, :2] @ com[:2] + hull.equations[:, 2] <= -STABILITY_MARGIN))


def turned_over(assembly: Assembly) -> bool:
    """Whether the team action turns the built assembly over (see the module docstring).

    Built on its joined face up, the assembly is turned over unless, turned over, it would
    not stand while as built it does. A base part joined on a side face is not turned; one
    joined on several faces keeps the turn (the cell stops it: no work frame)."""
    face = joined_face(assembly)
    if face is None:
        return True
    if face not in ("top", "bottom"):
        return False
    points, com, _ = _corners_and_mass(assembly)
    if face == "bottom":  # built with the base part's -z face up
        points, com = points * [1, -1, -1], com * [1, -1, -1]
    flipped_points, flipped_com = points * [1, -1, -1], com * [1, -1, -1]
    return stands(flipped_points, flipped_com) or not stands(points, com)
