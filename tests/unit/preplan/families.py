"""Generated kit families shaped like real IKEA furniture, with their true assembly.

Each family is drawn assembled: box part types with their holes in their own frames, and
every part's pose in the frame of the first part. `write` checks that every hole meets
exactly one hole of another part (coincident, antiparallel, a fastener that fits both),
writes the kit, and returns it with its truth (the designed poses), so a perturbed copy
(perturb.py) is judged against the design, not against the preplanner's own answer.

- `chair`: a seat, four legs each held by one screw, a back panel on two dowels (6 parts);
- `tall_shelf`: two side panels and five boards on dowels; a side turned end for end fits
  every hole 40 mm lower (7 parts);
- `apron_table`: a top, four legs on one screw each, long and short aprons doweled into the
  legs' inner faces, two dowels at each end (9 parts);
- `wide_shelf`: two sides, a middle divider and eight half-width boards (11 parts);
- `rail_chair`: a seat on four legs (one screw each), four rails doweled into the legs' inner
  faces under the seat, and a back on two dowels (10 parts);
- `bookcase`: two sides, a top sitting on them (doweled into their upper ends), four shelves
  between them and a front and a back plinth, each on one dowel at either end (9 parts).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from ikeabot.kit import load_kit
from ikeabot.kit.model import Kit
from ikeabot.preplan import Assembly, PlacedPart


@dataclass(frozen=True)
class Hole:
    position: tuple[float, float, float]
    direction: tuple[float, float, float]
    fastener: str = "dowel"


@dataclass(frozen=True)
class BoxType:
    name: str
    size: tuple[float, float, float]  # the box spans [0, size] in the part's frame
    holes: tuple[Hole, ...]


@dataclass(frozen=True)
class Design:
    name: str
    types: tuple[BoxType, ...]
    parts: tuple[tuple[str, np.ndarray], ...]  # (type, pose) in the first part's frame
    fasteners: dict[str, float] = field(default_factory=dict)  # name -> diameter


def pose(turn_z_deg: float = 0.0, at: tuple[float, float, float] = (0, 0, 0)) -> np.ndarray:
    matrix = np.eye(4)
    matrix[:3, :3] = Rotation.from_euler("z", turn_z_deg, degrees=True).as_matrix()
    matrix[:3, 3] = at
    return matrix


def centred(size: tuple[float, float, float], turn_z_deg: float, centre: np.ndarray) -> np.ndarray:
    """The pose that turns a box about its vertical axis and puts its centre at `centre`."""
    half = np.array(size) / 2
    turned = pose(turn_z_deg)
    return pose(turn_z_deg, tuple(centre - turned[:3, :3] @ half))


# ---- the families ----

DOWEL, SCREW = 0.008, 0.006


def chair() -> Design:
    seat = (0.42, 0.40, 0.02)
    leg = (0.035, 0.035, 0.43)
    back = (0.42, 0.02, 0.40)
    corners = [(0.0375, 0.0375), (0.3825, 0.0375), (0.3825, 0.3625), (0.0375, 0.3625)]
    seat_holes = [Hole((x, y, 0.0), (0, 0, 1), "screw") for x, y in corners]
    seat_holes += [Hole((x, 0.39, 0.02), (0, 0, -1)) for x in (0.1, 0.32)]
    types = (
        BoxType("seat", seat, tuple(seat_holes)),
        BoxType("leg", leg, (Hole((0.0175, 0.0175, 0.43), (0, 0, -1), "screw"),)),
        BoxType(
            "back", back, (Hole((0.1, 0.01, 0.0), (0, 0, 1)), Hole((0.32, 0.01, 0.0), (0, 0, 1)))
        ),
    )
    parts = [("seat", np.eye(4))]
    parts += [("leg", centred(leg, 0, np.array([x, y, -0.215]))) for x, y in corners]
    parts += [("back", pose(0, (0.0, 0.38, 0.02)))]
    return Design("chair", types, tuple(parts), {"screw": SCREW, "dowel": DOWEL})


def _side_and_boards(
    name: str, height: float, heights: list[float], width: float, depth: float = 0.30
) -> tuple[BoxType, BoxType]:
    side = BoxType(
        name,
        (0.018, depth, height),
        tuple(Hole((0.018, y, z), (-1, 0, 0)) for z in heights for y in (0.06, depth - 0.06)),
    )
    board = BoxType(
        f"{name}_board",
        (width, depth, 0.018),
        tuple(Hole((0.0, y, 0.009), (1, 0, 0)) for y in (0.06, depth - 0.06))
        + tuple(Hole((width, y, 0.009), (-1, 0, 0)) for y in (0.06, depth - 0.06)),
    )
    return side, board


def tall_shelf() -> Design:
    heights = [0.07, 0.345, 0.62, 0.895, 1.17]
    side, board = _side_and_boards("side", 1.2, heights, 0.564)
    parts = [("side", np.eye(4)), ("side", pose(180, (0.6, 0.30, 0.0)))]
    parts += [("side_board", pose(0, (0.018, 0.0, z - 0.009))) for z in heights]
    return Design("tall_shelf", (side, board), tuple(parts), {"dowel": DOWEL})


def wide_shelf() -> Design:
    """Two sides and a divider (holes on both faces) with four boards on each side of it."""
    heights = [0.06, 0.32, 0.58, 0.84]
    side, board = _side_and_boards("side", 0.9, heights, 0.382)
    divider = BoxType(
        "divider",
        (0.018, 0.30, 0.9),
        tuple(Hole((0.018, y, z), (-1, 0, 0)) for z in heights for y in (0.06, 0.24))
        + tuple(Hole((0.0, y, z), (1, 0, 0)) for z in heights for y in (0.06, 0.24)),
    )
    parts = [("side", np.eye(4)), ("divider", pose(0, (0.4, 0.0, 0.0)))]
    parts += [("side", pose(180, (0.818, 0.30, 0.0)))]
    parts += [("side_board", pose(0, (0.018, 0.0, z - 0.009))) for z in heights]
    parts += [("side_board", pose(0, (0.418, 0.0, z - 0.009))) for z in heights]
    return Design("wide_shelf", (side, divider, board), tuple(parts), {"dowel": DOWEL})


def apron_table() -> Design:
    top = (1.0, 0.6, 0.025)
    leg = (0.05, 0.05, 0.72)
    legs = [((0.055, 0.055), 0), ((0.945, 0.055), 90), ((0.945, 0.545), 180), ((0.055, 0.545), 270)]
    top_holes = tuple(Hole((x, y, 0.0), (0, 0, 1), "screw") for (x, y), _ in legs)
    leg_holes = (Hole((0.025, 0.025, 0.72), (0, 0, -1), "screw"),)
    leg_holes += tuple(Hole((0.05, 0.025, z), (-1, 0, 0)) for z in (0.63, 0.67))
    leg_holes += tuple(Hole((0.025, 0.05, z), (0, -1, 0)) for z in (0.63, 0.67))

    def apron(name: str, length: float) -> BoxType:
        ends = [Hole((0.0, 0.01, z), (1, 0, 0)) for z in (0.02, 0.06)]
        ends += [Hole((length, 0.01, z), (-1, 0, 0)) for z in (0.02, 0.06)]
        return BoxType(name, (length, 0.02, 0.08), tuple(ends))

    types = (
        BoxType("top", top, top_holes),
        BoxType("leg", leg, leg_holes),
        apron("long_apron", 0.84),
        apron("short_apron", 0.44),
    )
    parts = [("top", np.eye(4))]
    parts += [("leg", centred(leg, turn, np.array([x, y, -0.36]))) for (x, y), turn in legs]
    parts += [("long_apron", pose(0, (0.08, 0.045, -0.11)))]
    parts += [("long_apron", pose(180, (0.92, 0.555, -0.11)))]
    parts += [("short_apron", pose(90, (0.955, 0.08, -0.11)))]
    parts += [("short_apron", pose(270, (0.045, 0.52, -0.11)))]
    return Design("apron_table", types, tuple(parts), {"screw": SCREW, "dowel": DOWEL})


def _rail(name: str, length: float, height: float = 0.08) -> BoxType:
    """A rail (or apron) `length` long, 2 cm thick, two dowels in each end."""
    ends = [Hole((0.0, 0.01, z), (1, 0, 0)) for z in (0.02, height - 0.02)]
    ends += [Hole((length, 0.01, z), (-1, 0, 0)) for z in (0.02, height - 0.02)]
    return BoxType(name, (length, 0.02, height), tuple(ends))


def rail_chair() -> Design:
    seat = (0.42, 0.40, 0.02)
    side, height = 0.035, 0.43
    leg = (side, side, height)
    corners = [(0.0375, 0.0375), (0.3825, 0.0375), (0.3825, 0.3625), (0.0375, 0.3625)]
    seat_holes = [Hole((x, y, 0.0), (0, 0, 1), "screw") for x, y in corners]
    seat_holes += [Hole((x, 0.39, 0.02), (0, 0, -1)) for x in (0.1, 0.32)]
    rail_z = (height - 0.09, height - 0.05)  # the rails' dowels, in the leg's frame
    leg_holes = (Hole((side / 2, side / 2, height), (0, 0, -1), "screw"),)
    leg_holes += tuple(Hole((side, side / 2, z), (-1, 0, 0)) for z in rail_z)
    leg_holes += tuple(Hole((side / 2, side, z), (0, -1, 0)) for z in rail_z)
    front = corners[1][0] - corners[0][0] - side  # between the legs' inner faces
    depth = corners[2][1] - corners[1][1] - side
    types = (
        BoxType("seat", seat, tuple(seat_holes)),
        BoxType("leg", leg, leg_holes),
        _rail("front_rail", front),
        _rail("side_rail", depth),
        BoxType(
            "back",
            (0.42, 0.02, 0.40),
            (Hole((0.1, 0.01, 0.0), (0, 0, 1)), Hole((0.32, 0.01, 0.0), (0, 0, 1))),
        ),
    )
    turns = (0, 90, 180, 270)
    parts = [("seat", np.eye(4))]
    parts += [
        ("leg", centred(leg, turn, np.array([x, y, -height / 2])))
        for (x, y), turn in zip(corners, turns, strict=True)
    ]
    low, high, z = 0.0375 + side / 2, 0.3825 - side / 2, -0.11
    parts += [("front_rail", pose(0, (low, 0.0375 - 0.01, z)))]
    parts += [("front_rail", pose(180, (high, 0.3625 + 0.01, z)))]
    parts += [("side_rail", pose(90, (0.3825 + 0.01, low, z)))]
    parts += [("side_rail", pose(270, (0.0375 - 0.01, 0.3625 - side / 2, z)))]
    parts += [("back", pose(0, (0.0, 0.38, 0.02)))]
    return Design("rail_chair", types, tuple(parts), {"screw": SCREW, "dowel": DOWEL})


def bookcase() -> Design:
    width, depth, height, board = 0.6, 0.28, 1.0, 0.018
    inner = width - 2 * board
    shelf_z = [0.079, 0.329, 0.579, 0.829]  # dowel heights; the lowest shelf sits on the plinths
    plinth_h = 0.07
    side_holes = [Hole((board, y, z), (-1, 0, 0)) for z in shelf_z for y in (0.06, depth - 0.06)]
    side_holes += [Hole((board / 2, y, height), (0, 0, -1)) for y in (0.06, depth - 0.06)]
    side_holes += [Hole((board, y, plinth_h / 2), (-1, 0, 0)) for y in (0.009, depth - 0.009)]
    top_holes = [
        Hole((x, y, 0.0), (0, 0, 1)) for x in (board / 2, width - board / 2) for y in (0.06, 0.22)
    ]
    plinth = BoxType(
        "plinth",
        (inner, board, plinth_h),
        (
            Hole((0.0, board / 2, plinth_h / 2), (1, 0, 0)),
            Hole((inner, board / 2, plinth_h / 2), (-1, 0, 0)),
        ),
    )
    _, shelf = _side_and_boards("side", height, shelf_z, inner, depth)
    types = (
        BoxType("side", (board, depth, height), tuple(side_holes)),
        BoxType("top", (width, depth, board), tuple(top_holes)),
        shelf,
        plinth,
    )
    parts = [("side", np.eye(4)), ("side", pose(180, (width, depth, 0.0)))]
    parts += [("top", pose(0, (0.0, 0.0, height)))]
    parts += [("side_board", pose(0, (board, 0.0, z - board / 2))) for z in shelf_z]
    parts += [("plinth", pose(0, (board, 0.0, 0.0)))]
    parts += [("plinth", pose(180, (width - board, depth, 0.0)))]
    return Design("bookcase", types, tuple(parts), {"dowel": DOWEL})


FAMILIES = {
    f.__name__: f for f in (chair, tall_shelf, apron_table, wide_shelf, rail_chair, bookcase)
}


# ---- writing a design ----


def _world_holes(design: Design) -> list[tuple[int, int, np.ndarray, np.ndarray, str]]:
    types = {t.name: t for t in design.types}
    rows = []
    for k, (type_name, matrix) in enumerate(design.parts):
        for h, hole in enumerate(types[type_name].holes):
            position = matrix[:3, :3] @ np.array(hole.position) + matrix[:3, 3]
            direction = matrix[:3, :3] @ np.array(hole.direction)
            rows.append((k, h, position, direction, hole.fastener))
    return rows


def check(design: Design) -> None:
    """Every hole meets exactly one hole of another part: same place, facing it, same fastener."""
    rows = _world_holes(design)
    for k, h, position, direction, fastener in rows:
        partners = [
            (k2, h2)
            for k2, h2, p2, d2, f2 in rows
            if k2 != k
            and np.linalg.norm(p2 - position) < 1e-6
            and float(d2 @ direction) < -0.999
            and f2 == fastener
        ]
        assert len(partners) == 1, f"{design.name}: part {k} hole {h} meets {partners}"


def write(design: Design, folder: Path) -> tuple[Path, Assembly]:
    """Write the design as a kit in `folder`; return its path and its true assembly."""
    check(design)
    folder.mkdir(parents=True, exist_ok=True)
    counts = {t.name: sum(1 for n, _ in design.parts if n == t.name) for t in design.types}
    holes = _world_holes(design)
    uses = {name: sum(1 for *_, f in holes if f == name) // 2 for name in design.fasteners}
    lines = [
        f"parts: {{{', '.join(f'{n}: {c}' for n, c in counts.items())}}}",
        f"attach_parts: {{{', '.join(f'{n}: {c}' for n, c in uses.items())}}}",
        f"attach_diameters: {{{', '.join(f'{n}: {d}' for n, d in design.fasteners.items())}}}",
    ]
    for box in design.types:
        hx, hy, hz = (v / 2 for v in box.size)
        (folder / f"{box.name}.xml").write_text(
            f'<KinBody name="{box.name}"><Body name="{box.name}"><Geom type="box">'
            f"<Extents>{hx:.12g} {hy:.12g} {hz:.12g}</Extents>"
            f"<Translation>{hx:.12g} {hy:.12g} {hz:.12g}</Translation>"
            "</Geom></Body></KinBody>\n"
        )
        hole_text = ",\n  ".join(
            f"{{ diameter: {h.fastener}, position: {list(h.position)}, "
            f"direction: {list(h.direction)} }}"
            for h in box.holes
        )
        lines.append(
            f"{box.name}: {{ file: {box.name}.xml, center: [{hx:.12g}, {hy:.12g}, {hz:.12g}], "
            f"holes: [\n  {hole_text}\n] }}"
        )
    path = folder / f"{design.name}.yaml"
    path.write_text("\n".join(lines) + "\n")
    kit = load_kit(path)
    return path, truth(kit, design)


def truth(kit: Kit, design: Design) -> Assembly:
    """The designed assembly as an `Assembly` (poses only: what `perturb.recovered` compares)."""
    index: dict[str, int] = {}
    placed = []
    for type_name, matrix in design.parts:
        k = index.get(type_name, 0)
        index[type_name] = k + 1
        count = sum(1 for n, _ in design.parts if n == type_name)
        name = type_name if count == 1 else f"{type_name}[{k}]"
        placed.append(PlacedPart(name, type_name, k, matrix))
    return Assembly(kit, tuple(placed), (), (), 0.0, 0.0)
