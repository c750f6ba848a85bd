"""The work cell, laid out from the blueprint, the kit and the robots' reach.

`plan_layout(bp, robots)` computes, with no per-kit numbers: where the base part lies (on a
flip platform sized from its footprint, its rims overhanging for the grippers, the face its
parts join up: the Lack's top upside down, a bookshelf's side panel lying flat on its outer
face; `Layout.work`; or, when a panel would be held beyond a level hand's reach so, lying
with that face level on a platform under the whole assembly, its base part held on edge by a
fence: `ikeabot/demo/orientation.py`, `ikeabot/demo/fence.py`), the platform's far end
where the assembly ends up standing (from the base part's size and how far the parts stand
off it), the staging row of loose parts beside the
delivery lane (each bar lying with its hole end towards the lane, rows a robot's width apart;
a panel placed through several holes standing in a rack, `ikeabot/demo/panel.py`), the
hand-off station at the head of the row, and the robots' starts and waiting spots off the
lanes. Distances come from the youBot's footprint and reach (`Fixture`). `build_cell` puts the
layout into a pybullet world. `seed` moves the loose parts and robots a little.

Holes near the platform's end are worked from the base part's sides, the others from its free
end, so one robot can place a part while another screws the previous one.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ikeabot.blueprint.fasteners import fastener_kind
from ikeabot.blueprint.upright import join_faces, work_frame
from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.build_frame import BuildFrame
from ikeabot.demo.capability import PartModel, box_of, cannot_build, check_part, part_model
from ikeabot.demo.carry_stage import stage_carried
from ikeabot.demo.fence import assembly_box, fence, lying_platform
from ikeabot.demo.orientation import choose_orientation
from ikeabot.demo.panel import (
    EDGE_DEPTH,
    PAD_CLEARANCE,
    WALL_CLEARANCE,
    WALL_HEIGHT,
    WALL_THICKNESS,
    PanelGrasp,
    hole_pairs,  # noqa: F401 - re-exported
    rack_pose,
)
from ikeabot.demo.panel_fasteners import check_fastener_heights
from ikeabot.kit.model import PartType
from ikeabot.robot.youbot import YoubotDims
from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.bodies import outline_y, shapes_in
from ikeabot.sim.jigs import add_jigs
from ikeabot.sim.robot import SimRobot, add_robot
from ikeabot.sim.skills.flip import (
    FLIP_REACH,
    FLIP_STAND_OFF,
    QuarterTurn,
    hinge_lines,
    landing,
)
from ikeabot.sim.skills.manipulation import CARRY_REACH
from ikeabot.sim.turns import symmetric_turns
from ikeabot.sim.world import Camera, PartSpec, World
from ikeabot.transforms import inv, rot4, trans

Spot = tuple[float, float, float]  # x, y, yaw
#: Points the flipped assembly lands on lie this close to its lowest (m).
FOOT_TOL = 0.005


@dataclass(frozen=True)
class Fixture:
    """The cell's fixed dimensions, from the robot and the flip platform (not from a kit)."""

    platform_height: float = 0.18  # the flip platform (the paper's, section VIII)
    rim_margin: float = 0.04  # the base part overhangs the platform this much at each side
    standing_margin: float = 0.03  # the far end is this much wider than the base part
    base_length: float = YoubotDims().base_size[0]
    base_width: float = YoubotDims().base_size[1]
    reach: float = CARRY_REACH  # TCP ahead of the base centre when carrying
    #: Between the platform's far edge and the taker's base centre: half a base length and
    #: the carry reach, less the overlap of the carried bar with the table's end.
    station_gap: float = 0.63
    #: Between the base part's side and the delivery lane's centre line.
    lane_gap: float = 0.82
    #: The staging row: first part this far beyond the lane, rows a base width and a margin apart.
    row_gap: float = 0.65
    row_pitch: float = 0.45
    #: Hole ends of the staged parts this far short of the station (inside the arm's reach).
    stage_reach: float = 0.35
    #: Waiting spots beside the far end, this far from the base part's side.
    wait_gap: float = 0.775


@dataclass(frozen=True)
class Layout:
    """Where everything starts: poses are world poses of kit part frames."""

    root: str
    root_pose: np.ndarray
    #: The base part's box in its work frame (`work`): half extents along the work frame's
    #: axes (its footprint x, y and its height), and its centre (the same point in both
    #: frames: the work frame turns about it).
    root_half: tuple[float, float, float]
    root_centre: np.ndarray
    platform: tuple[tuple[str, tuple[float, float, float], tuple[float, float, float]], ...]
    parts: dict[str, np.ndarray]
    models: dict[str, PartModel]
    robots: dict[str, Spot]
    homes: dict[str, Spot]
    station: Spot
    stand_off: float  # how far the joined parts stand off the base part's joined face
    camera: Camera
    #: The work frame in the base part's frame: the frame whose +z face is the joined face,
    #: turned about the box centre (`ikeabot.blueprint.upright.face_up`): identity, a half
    #: turn about x when the parts join the base part's -z face (a seat lies with its
    #: underside up, the flip rights it), a quarter turn when they join a side face (a side
    #: panel lies flat). The base part lies with this frame axis-aligned with the world's;
    #: every pose relative to the base part goes through it (`Cell.in_work`).
    work: np.ndarray = field(default_factory=lambda: np.eye(4))
    #: The racks panels stand in (static boxes, as `platform`).
    racks: tuple[tuple[str, tuple[float, float, float], tuple[float, float, float]], ...] = ()
    #: Between the giver's base centre at the station and the taker's in a hand-off: two
    #: carry reaches, and a panel's width between the edges they hold.
    hand_off_gap: float = 2 * CARRY_REACH
    #: Where the two flipping robots work (x_lo, x_hi, y_lo, y_hi; world): the assembly's
    #: footprint through the turns, grown by the flip's grasp distance and a base: a robot
    #: that waits during a flip waits outside it.
    flip_zone: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
    #: A floor build's fixed build frame (`ikeabot.demo.build_frame`): its jigs are laid
    #: out in the cell and its parts' targets are world poses. None for a build on the base
    #: part (every other kit).
    build: BuildFrame | None = None

    def flip_wait_spot(self, at: Spot) -> Spot:
        """Where a robot at `at` with nothing to do waits while the others flip the assembly:
        where it is if that is outside `flip_zone`, else straight out of the zone across the
        hinges (on its side), facing along them."""
        x_lo, x_hi, y_lo, y_hi = self.flip_zone
        x, y, _ = at
        if not (x_lo < x < x_hi and y_lo < y < y_hi):
            return at
        return (x, y_lo if y < (y_lo + y_hi) / 2 else y_hi, 0.0)


def _from_base(work: np.ndarray) -> np.ndarray:
    """The inverse of a work frame (base part frame -> work frame). Identity and the half
    turn are their own inverses and are used as they are, bit for bit as the cell always
    did: the three-legged stool's flip comes out differently (it topples) when its seat
    starts 1e-16 off that pose."""
    return work if np.allclose(work @ work, np.eye(4), atol=1e-12) else inv(work)


def _corners_in(bp: Blueprint, part: str, to_work: np.ndarray) -> np.ndarray:
    """The corners (8 x 3) of `part`'s box (`PartType.corners`) in the work frame, `to_work`
    taking the base part's frame into it (`_from_base`)."""
    T = to_work @ bp.parts[part][1]
    return bp.part_type(part).corners() @ T[:3, :3].T + T[:3, 3]


def _stand_off(
    bp: Blueprint, models: dict[str, PartModel], face_z: float, work: np.ndarray
) -> float:
    """Height of the joined parts above the base part's joined face (at work-frame z =
    `face_z`)."""
    top = face_z
    to_work = _from_base(work)
    for part in models:
        top = max(top, float(_corners_in(bp, part, to_work)[:, 2].max()))
    return top - face_z


def _half_width(
    bp: Blueprint, models: dict[str, PartModel], centre: np.ndarray, half, work: np.ndarray
) -> float:
    """Half the assembly's width across the flip hinges (the work frame's y), about its
    centre (`half`: the base part's, in the work frame)."""
    out = float(half[1])
    to_work = _from_base(work)
    for part in models:
        ys = _corners_in(bp, part, to_work)[:, 1] - float(centre[1])
        out = max(out, float(np.abs(ys).max()))
    return out


def landing_feet(
    bp: Blueprint,
    models: dict[str, PartModel],
    root_pose: np.ndarray,
    work: np.ndarray,
    lo: np.ndarray,
    size: tuple[float, float, float],
    stand: float,
) -> np.ndarray:
    """The world points the assembly rests on after the flip (n x 3): every part's box
    corners (the base part's too) in its work frame, turned through the flip's two hinges
    (`hinge_lines`, the near bars' edge taken 1 mm in, as without them), and of those the
    lowest (within `FOOT_TOL`)."""
    box = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    to_work = _from_base(work)
    pts = [lo + (box + 1) * (np.asarray(size) / 2)]
    pts.extend(_corners_in(bp, part, to_work) for part in models)
    profile = np.vstack(pts)
    turns = tuple(QuarterTurn(p0, p1, ()) for p0, p1 in hinge_lines(size, stand, profile, None, lo))
    world = landing(profile, root_pose @ work, turns)
    return world[world[:, 2] <= world[:, 2].min() + FOOT_TOL]


def check_landing(feet: np.ndarray, platform, height: float, root: str) -> None:
    """A BackendError (exit 3) unless every point the flipped assembly lands on is over the
    flip platform (it would come to rest tilted, part on the platform and part on the
    floor)."""
    for p in feet:
        if not any(
            all(abs(float(p[k]) - c[k]) <= h[k] + 1e-6 for k in (0, 1))
            and abs(c[2] + h[2] - height) < 1e-6
            for _, c, h in platform
        ):
            raise cannot_build(
                f"after the flip the assembly would land at ({p[0]:.3f}, {p[1]:.3f}) m, off "
                f"the {height:.2f} m flip platform: it would not stand level",
                f"part `{root}`",
            )


def _work_frame(bp: Blueprint, centre: np.ndarray) -> np.ndarray:
    """The base part's work frame (see `Layout.work`), or a BackendError when its parts join
    it on several faces (or on none of its box's)."""
    work = work_frame(bp.assembly, centre)
    if work is None:
        faces = join_faces(bp.assembly)
        first_part, first = faces[0]
        part, face = next(((p, f) for p, f in faces if f != first), faces[0])

        def name(f: str | None) -> str:
            return "none of its box's faces" if f is None else f"its {f} face"

        raise cannot_build(
            f"`{part}` joins it on {name(face)}, `{first_part}` on {name(first)}; the cell "
            "lays the base part with the one face its parts join facing up",
            f"part `{bp.root}`",
        )
    return work


def root_pose_for(
    work: np.ndarray, part_half: np.ndarray, centre: np.ndarray, platform_height: float
) -> np.ndarray:
    """The base part's world pose: its work frame axis-aligned with the world's, its low x
    edge on the flip hinge (x = 0), centred on y = 0, on the platform."""
    half = np.abs(np.round(work[:3, :3])).T @ part_half  # the box in the work frame
    lo = centre - half
    sy = 2 * float(half[1])
    return trans(-lo[0], -lo[1] - sy / 2, platform_height - lo[2]) @ _from_base(work)


def cell_work_frame(bp: Blueprint, fixture: Fixture = Fixture()) -> np.ndarray:
    """The base part's work frame in this cell: the way up `choose_orientation` takes on the
    fixture's platform (`Layout.work`)."""
    return choose_orientation(bp, fixture.platform_height).work


def plan_layout(bp: Blueprint, robot_types: dict[str, str], fixture: Fixture = Fixture()) -> Layout:
    """The cell for this blueprint and crew (a BackendError, exit 3, if there is none)."""
    root = bp.root
    part_half, centre = box_of(bp, root)
    _work_frame(bp, centre)  # refuses a base part joined on several faces, naming them
    f = fixture
    chosen = choose_orientation(bp, f.platform_height)
    work = chosen.work
    half = np.abs(np.round(work[:3, :3])).T @ part_half  # the box in the work frame
    sx, sy, sz = (2 * float(h) for h in half)
    root_pose = root_pose_for(work, part_half, centre, f.platform_height)
    models = {p: check_part(bp, p, work) for p in bp.parts if p != root}
    check_fastener_heights(
        bp,
        [p for p, m in models.items() if m.panel is not None or p in bp.carried],
        root_pose,
        work,
    )
    stand = _stand_off(bp, models, float(centre[2] + half[2]), work)
    x_far = -(sz + stand) + 0.01  # the near turn's hinge line, less a centimetre
    x_end = -(sz + stand + sx) - 0.05  # the assembly stands between x_far and here
    end_half_y = sy / 2 + f.standing_margin
    feet = np.zeros((0, 3))
    if bp.team_action:
        # Where the assembly lands after the flip's last turn (its lowest points): the
        # platform's end reaches past them all, so it stands on one level (a stool's lower
        # top, wider than its table top, lands beyond the table top's own length).
        feet = landing_feet(bp, models, root_pose, work, centre - half, (sx, sy, sz), stand)
        x_end = min(x_end, float(feet[:, 0].min()) - 0.05)
        end_half_y = max(end_half_y, float(np.abs(feet[:, 1]).max()) + f.standing_margin)
    x_edge = sx + 0.02
    platform = (
        (
            "platform",
            ((x_far + x_edge) / 2, 0.0, f.platform_height / 2),
            ((x_edge - x_far) / 2, sy / 2 - f.rim_margin, f.platform_height / 2),
        ),
        (
            "platform_end",
            ((x_end + x_far) / 2, 0.0, f.platform_height / 2),
            ((x_far - x_end) / 2, end_half_y, f.platform_height / 2),
        ),
    )
    if bp.team_action and not chosen.frame.lying:
        check_landing(feet, platform, f.platform_height, root)
    if not bp.team_action:  # nothing is turned over: the platform ends with the base part
        x_lo = -(x_edge - sx)
        platform = (
            (
                "platform",
                ((x_lo + x_edge) / 2, 0.0, f.platform_height / 2),
                ((x_edge - x_lo) / 2, sy / 2 - f.rim_margin, f.platform_height / 2),
            ),
        )
    if chosen.frame.lying:  # built on its back or side (ikeabot/demo/fence.py)
        a_lo, a_hi = assembly_box(bp, root_pose, models)
        platform = (
            lying_platform(bp, root_pose, models, f.platform_height),
            *fence(bp, root_pose, models, f.platform_height),
        )
        x_edge = float(a_hi[0]) + 0.02
        sy = 2 * max(abs(float(a_lo[1])), abs(float(a_hi[1])))
    lane_y = -(sy / 2 + f.lane_gap)
    taker_x = x_edge + f.station_gap
    gap = max(
        [2 * f.reach]
        + [2 * f.reach + m.panel.width - 2 * EDGE_DEPTH for m in models.values() if m.panel]
    )
    station = (taker_x + gap, lane_y, math.pi)
    parts: dict[str, np.ndarray] = {}
    racks = []
    for i, name in enumerate(sorted(n for n in models if n not in bp.carried)):
        m = models[name]
        row = (station[0] - f.stage_reach, lane_y - f.row_gap - f.row_pitch * i)
        if m.panel is not None:
            final = root_pose[:3, :3] @ bp.parts[name][1][:3, :3]
            parts[name], boxes = _rack(name, m, final, row)
            racks.extend(boxes)
            continue
        # The bar frame lies along -x, hole end towards the lane, its side on the floor.
        bar_pose = trans(*row, 0.0)
        parts[name] = bar_pose @ rot4((0, 0, 1), math.pi) @ inv(m.bar_in_part)
    # parts two robots carry wait on stands beyond the free end (ikeabot/demo/carry_stage.py)
    staged = stage_carried(
        bp,
        models,
        bp.carried,
        root_pose,
        x_edge,
        sy / 2,
        f.base_width,
        f.reach,
        (np.array(station[:2]),),
    )
    parts.update(staged.poses)
    platform = (*platform, *staged.stands)
    # A flipping robot's base centre stands FLIP_REACH off its grasp and drives its last
    # FLIP_STAND_OFF straight in; another robot keeps half its own diagonal and a margin
    # beyond that robot's far end.
    diag = math.hypot(f.base_length, f.base_width) / 2
    grow = FLIP_REACH + FLIP_STAND_OFF + f.base_length / 2 + diag + 0.1
    y_half = _half_width(bp, models, centre, half, work)
    flip_zone = (x_end - grow, x_edge + grow, -(y_half + grow), y_half + grow)
    wait_x = (x_end + x_far) / 2
    waits = [
        (wait_x, -(sy / 2 + f.wait_gap), 0.0),
        (wait_x, sy / 2 + f.wait_gap, 0.0),
        (x_far + 0.14, sy / 2 + f.wait_gap + 0.55, 0.0),
    ]
    starts = {
        "DeliveryRobot": [station, (station[0], -lane_y, math.pi)],
        "AssemblyRobot": [(taker_x, lane_y, 0.0), waits[1], waits[2]],
    }
    robots: dict[str, Spot] = {}
    homes: dict[str, Spot] = {}
    used = {k: 0 for k in starts}
    for name, rtype in robot_types.items():
        if rtype not in starts or used[rtype] >= len(starts[rtype]):
            raise cannot_build(
                f"the cell has room for {len(starts.get(rtype, []))} robots of type {rtype}",
                f"robot `{name}`",
            )
        robots[name] = starts[rtype][used[rtype]]
        homes[name] = waits[used[rtype]] if rtype == "AssemblyRobot" else robots[name]
        used[rtype] += 1
    xs = [x_end, station[0]] + [float(T[0, 3]) for T in parts.values()]
    ys = [sy / 2 + f.wait_gap] + [float(T[1, 3]) for T in parts.values()]
    cx, cy = (min(xs) + max(xs)) / 2, (min(ys) + max(ys)) / 2
    extent = max(max(xs) - min(xs), max(ys) - min(ys))
    camera = Camera(target=(cx, cy, 0.1), distance=0.8 * extent, yaw=-30.0, pitch=-42.0)
    return Layout(
        root,
        root_pose,
        tuple(float(h) for h in half),
        centre,
        platform,
        parts,
        models,
        robots,
        homes,
        station,
        stand,
        camera,
        work,
        tuple(racks),
        gap,
        flip_zone,
    )


def _rack(name: str, m: PartModel, final: np.ndarray, row: tuple[float, float]):
    """A panel standing in its rack at `row` (its pick grasp there: x, y), as it stands in
    the built assembly but turned about the vertical, its pick edge towards +x; and the
    rack's boxes: a pedestal under it (the grasp at `RACK_GRASP_HEIGHT`) and two low walls
    either side of it holding it upright."""
    g = m.panel
    assert g is not None
    half, centre = np.asarray(m.half_extents), np.asarray(m.centre)
    R, low = rack_pose(g, final, half, centre)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.array([row[0], row[1], low + g.rise]) - R @ g.pick
    c = T[:3, :3] @ centre + T[:3, 3]
    boxes = []
    along = g.width / 2
    if low > 0.01:
        boxes.append((f"rack_{name}", (c[0], c[1], low / 2), (along - 0.03, 0.06, low / 2)))
    off = g.thickness / 2 + WALL_CLEARANCE + WALL_THICKNESS / 2
    high = min(WALL_HEIGHT, g.rise - PAD_CLEARANCE)  # the walls stay below the pads
    for k, side in enumerate((-1.0, 1.0)):
        boxes.append(
            (
                f"rack_{name}_wall_{k}",
                (c[0], c[1] + side * off, low + high / 2),
                (along - 0.05, WALL_THICKNESS / 2, high / 2),
            )
        )
    return T, boxes


@dataclass
class Cell:
    world: World
    blueprint: Blueprint
    layout: Layout
    bars: dict[str, BarGeometry]
    robots: dict[str, SimRobot]
    roles: dict[str, str]
    start_poses: dict[str, np.ndarray] = field(default_factory=dict)

    @property
    def root(self) -> str:
        return self.blueprint.root

    @property
    def station(self) -> Spot:
        return self.layout.station

    @property
    def top_size(self) -> tuple[float, float, float]:
        return tuple(2 * h for h in self.layout.root_half)

    @property
    def homes(self) -> dict[str, Spot]:
        return self.layout.homes

    def taker_spot(self) -> Spot:
        """Where an assembly robot stands to take a part at the station (face to face)."""
        x, y, yaw = self.station
        d = self.layout.hand_off_gap
        return (x + d * math.cos(yaw), y + d * math.sin(yaw), yaw + math.pi)

    def park_spot(self, robot: str, at_rest: list[str]) -> Spot:
        """Where a robot with nothing to do waits: the first assembly robot at rest (empty
        handed) at the hand-off spot, where the next part comes; every other robot at its
        home (where it started, or for the first assembly robot a spot off the lanes)."""
        taker = next(
            (r for r, t in self.roles.items() if t == "AssemblyRobot" and r in at_rest), None
        )
        if robot == taker:
            return self.taker_spot()
        return self.homes[robot]

    def bar_in_part(self, part: str) -> np.ndarray:
        """The skills' frame of a bar in its kit frame (a panel's is its kit frame)."""
        T = self.layout.models[part].bar_in_part
        return np.eye(4) if T is None else T

    def panel(self, part: str) -> PanelGrasp | None:
        """The grasp of a part placed through several holes at once (None: a bar, the base)."""
        m = self.layout.models.get(part)
        return None if m is None else m.panel

    def finished(self) -> bool:
        """Whether the base part lies as the finished assembly stands: turned over by the
        team action, or, when the blueprint has none, as it was built (`upright.py`)."""
        z = self.work_pose()[2, 2]
        return bool(z < -0.99) if self.blueprint.team_action else bool(z > 0.99)

    def target_in_root(self, spot: str) -> np.ndarray:
        """The sim frame (bar frame) of the part placed at `spot`, in the root's frame."""
        part = self.bar_spots()[spot]
        return self.blueprint.parts[part][1] @ self.bar_in_part(part)

    def target_in_world(self, part: str) -> np.ndarray:
        """A floor build's part's sim frame (bar frame) in the world where it is built
        (`Layout.build`); ValueError for a build on the base part (`target_in_root`)."""
        if self.layout.build is None:
            raise ValueError("the cell builds on the base part: its targets are in its frame")
        return self.layout.build.target(part) @ self.bar_in_part(part)

    def bar_spots(self) -> dict[str, str]:
        """Every spot a bar is placed into, with the part the blueprint puts there: the base
        part's (`Blueprint.spots`) and those of parts placed before it (the stool's lower
        legs go into the lower top)."""
        bp = self.blueprint
        out = dict(bp.spots)
        for j in bp.joins:
            if j.a_part == bp.root or j.b_part in bp.carried or self.panel(j.b_part) is not None:
                continue
            if sum(1 for k in bp.joins if k.b_part == j.b_part) == 1:
                out[j.a_spot] = j.b_part
        return out

    def spot_target(self, spot: str) -> tuple[str, np.ndarray]:
        """The part whose hole `spot` is, and the sim frame of the bar placed there in that
        part's sim frame (the skills read that part's pose from the world)."""
        bp = self.blueprint
        if spot in bp.spots:
            return self.root, self.target_in_root(spot)
        partner = next(j.a_part for j in bp.joins if j.a_spot == spot)
        T = bp.parts[partner][1] @ self.bar_in_part(partner)
        return partner, inv(T) @ self.target_in_root(spot)

    def spot_of_part(self, part: str) -> str:
        """The root spot the blueprint joins `part` at."""
        return next(s for s, p in self.blueprint.spots.items() if p == part)

    def fastener_kind(self, part: str) -> str | None:
        """How the join that places `part` is fastened (`screw`, `press_fit`; fasteners.py)."""
        bp = self.blueprint
        join = next((j for j in bp.joins if j.b_part == part), None)
        return None if join is None else fastener_kind(bp.kit, join.fastener)

    def hole_in_root(self, spot: str) -> np.ndarray:
        """The hole's centre at `spot` (the root's or a part's placed before) in the root's
        frame, from the blueprint pose."""
        part = self.bar_spots()[spot]
        bar = self.bars[part]
        T = self.target_in_root(spot)
        return (T @ np.array([0.0, bar.axis_offset[0], bar.axis_offset[1], 1.0]))[:3]

    def approach(self, spot: str, tool: bool = False) -> np.ndarray:
        """World direction a gripper (or with `tool` the Torq tool) comes in along at `spot`.

        Parts are placed from the nearer side of the base part, or from its free end (away
        from the platform) for the holes there; they are screwed from the sides, so the
        robot that screws one part is never where the next one is being placed."""
        sx, sy, _ = self.top_size
        lo = self.layout.root_centre - np.asarray(self.layout.root_half)
        h = self.in_work(np.array([*self.hole_in_root(spot), 1.0]))[:3] - lo
        R = self.work_pose()[:3, :3]
        if h[0] > sx / 2 and not tool:
            a = np.array([-1.0, 0.0, 0.0])
        else:
            a = np.array([0.0, 1.0 if h[1] < sy / 2 else -1.0, 0.0])
        out = R @ a
        out[2] = 0.0
        return out / np.linalg.norm(out)

    def work_pose(self) -> np.ndarray:
        """The world pose of the base part's work frame (`Layout.work`)."""
        return self.world.part_pose(self.root) @ self.layout.work

    def upside_down(self) -> bool:
        """Whether the base part's joined face points up (as it starts)."""
        return bool(self.work_pose()[2, 2] > 0.0)

    def in_work(self, T: np.ndarray) -> np.ndarray:
        """A pose (or a homogeneous point) in the base part's frame, in its work frame."""
        return _from_base(self.layout.work) @ T

    def outline_in_work(self, x: float, z: float) -> tuple[float, float] | None:
        """The base part's y span at (x, z) of its work frame (see `outline_y`)."""
        W = self.layout.work
        p = W @ np.array([x, 0.0, z, 1.0])
        span = outline_y(self.blueprint.part_type(self.root).shapes, float(p[0]), float(p[2]))
        if span is None:
            return None
        to_work = _from_base(W)
        ys = [float((to_work @ np.array([p[0], y, p[2], 1.0]))[1]) for y in span]
        return (min(ys), max(ys))

    def near_hinge(self) -> tuple[str, str]:
        """The two parts nearest the root's hinge edge (x = 0), the y = 0 side first (in its
        work frame)."""
        lo = self.layout.root_centre - np.asarray(self.layout.root_half)
        holes = {
            p: self.in_work(np.array([*self.hole_in_root(s), 1.0]))[:3] - lo
            for s, p in self.blueprint.spots.items()
        }
        near = sorted(holes, key=lambda p: holes[p][0])[:2]
        if len(near) != 2 or any(holes[p][0] > self.top_size[0] / 2 for p in near):
            raise cannot_build(
                "the flip needs two parts on the hinge edge of the base part",
                f"part `{self.root}`",
            )
        return tuple(sorted(near, key=lambda p: holes[p][1]))  # type: ignore[return-value]


def bar_geometry(model: PartModel, part_type: PartType) -> BarGeometry:
    """The skills' view of a bar: length, axis (y, z) in its bar frame, grasp width, and the
    turns about its axis that leave it the same (`symmetric_turns`)."""
    axis = (model.width / 2, model.depth / 2)
    turns: tuple[float, ...] = (0.0,)  # a panel or the base part: no turn is the same
    if model.bar_in_part is not None:
        B = model.bar_in_part
        turns = symmetric_turns(part_type, (B @ np.array([0.0, *axis, 1.0]))[:3], B[:3, 0])
    return BarGeometry(model.length, axis, model.width, turns)


def build_cell(world: World, bp: Blueprint, layout: Layout, seed: int = 0) -> Cell:
    """Floor, platform, the kit's parts (root upside down on the platform), the robots."""
    rng = np.random.default_rng(seed)
    jitter = seed != 0
    world.add_floor()
    for name, c, h in (*layout.platform, *layout.racks):
        world.add_static_box(name, c, h)
    if layout.build is not None:
        add_jigs(world, layout.build.jigs, layout.build.place)
    root_model = part_model(bp, bp.root)
    top_pose = layout.root_pose
    if jitter:
        top_pose = trans(*rng.uniform(-0.003, 0.003, 2), 0.0) @ top_pose
    world.add_part(
        PartSpec(
            bp.root,
            "root",
            top_pose,
            root_model.half_extents,
            root_model.mass,
            center_in_part=tuple(root_model.centre),
            shapes=shapes_in(bp.part_type(bp.root).shapes, np.eye(4)),
        )
    )
    starts = {bp.root: top_pose}
    bars: dict[str, BarGeometry] = {}
    for name, pose in layout.parts.items():
        m = layout.models[name]
        bars[name] = bar_geometry(m, bp.part_type(name))
        if (
            m.panel is not None or name in bp.carried
        ):  # in its rack / on its stand, in its kit frame
            if jitter and m.panel is not None:
                pose = trans(rng.uniform(-0.01, 0.01), 0.0, 0.0) @ pose
            starts[name] = pose
            world.add_part(
                PartSpec(
                    name,
                    "panel",
                    pose,
                    m.half_extents,
                    m.mass,
                    center_in_part=tuple(m.centre),
                    shapes=shapes_in(bp.part_type(name).shapes, np.eye(4)),
                )
            )
            continue
        sim_pose = pose @ m.bar_in_part  # the world part is in its bar frame
        if jitter:
            dx, dy = rng.uniform(-0.015, 0.015, 2)
            turn = rot4((0, 0, 1), rng.uniform(-0.035, 0.035), sim_pose[:3, 3])
            sim_pose = trans(dx, dy, 0.0) @ turn @ sim_pose
        starts[name] = sim_pose
        half = (m.length / 2, m.width / 2, m.depth / 2)
        shapes = shapes_in(bp.part_type(name).shapes, inv(m.bar_in_part))
        world.add_part(
            PartSpec(name, "bar", sim_pose, half, m.mass, center_in_part=half, shapes=shapes)
        )
    robots: dict[str, SimRobot] = {}
    for name, (x, y, yaw) in layout.robots.items():
        if jitter:
            x, y = x + rng.uniform(-0.03, 0.03), y + rng.uniform(-0.03, 0.03)
        robots[name] = add_robot(world, name, (x, y, yaw))
    roles = {n: t for n, t in _roles(bp).items() if n in robots}
    return Cell(world, bp, layout, bars, robots, roles, start_poses=starts)


def _roles(bp: Blueprint) -> dict[str, str]:
    return {r.name: r.type for r in bp.robots}
