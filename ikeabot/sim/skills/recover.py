"""Picking up a bar as it lies: the grasp chosen from the part's observed pose.

A part that fell (a slipped grasp, a robot that broke down holding it) comes to rest where
it comes to rest: lying on the floor, standing on an end, leaning on something, next to a
robot that no longer moves. `PickUpAsItLies` reads the part's stance when it starts
(`ikeabot.monitor.stance`) and chooses

- a bar **lying**: the usual top-down grasp (`PickUp`) when its base pose is free, else a
  top-down grasp from another free side (across the bar, diagonally, from further out),
  at the usual grasp point or, when no side has that, a little along the bar (towards its
  hole end first: the hand-off's taker grasps above the giver); the hand's roll is the
  usual one whatever the side, so that the carry can stand the bar upright (the 5-DOF
  wrist cannot roll a bar taken the other way round, it would be carried 12 deg off);
- a bar **standing** or **leaning** on its x = 0 end: a side grasp at the usual grasp
  point, the hand swinging in from above and approaching horizontally with its fingers
  round the bar's axis (closed loop onto the axis where it is), which leaves the bar held
  as it is carried (upright, hand horizontal);
- a bar standing on its other end: the same side grasp, then it is laid down flat, let go
  and picked up from the floor (the 5-DOF wrist cannot roll it over with the hand
  horizontal).

A side is free when the base rectangle there keeps clear of the static boxes, the other
parts and every other robot's outline (a broken-down robot is an obstacle like any other),
and reachable when the grasp has an IK solution from that base pose; sides the navigation
has a path to come first. General for any bar (`BarGeometry`), nothing named.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.kinematics.ik import IkTarget
from ikeabot.monitor.stance import Stance, stance_of
from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.base import (
    PhaseFactory,
    Release,
    SkillFailure,
    TcpMove,
    Wait,
    ik_config,
)
from ikeabot.sim.skills.grasp import DOWN, UP, SideGrasp, TopDownGrasp
from ikeabot.sim.skills.manipulation import (
    LEG,
    PICK_REACH,
    PickUp,
    Then,
    back_off,
    nav_phases,
    pick_up_phases,
    tuck_phase,
)
from ikeabot.sim.skills.navigate import (
    BASE_HALF,
    BaseMove,
    astar,
    footprint,
    occupancy,
    outlines_clear,
    place_outline,
)

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: Headings tried around the part, relative to the preferred one (rad).
SIDES = (0.0, math.pi, math.pi / 2, -math.pi / 2, math.pi / 4, -math.pi / 4, 0.75 * math.pi)
#: Distances (m) of the base centre from a side grasp.
SIDE_REACHES = (0.62, 0.64, 0.60)
#: Between grasp points as near the usual one, the one nearer this height (m): mid-window of
#: the youBot's horizontal reach (0.48-0.68 m out at 0.2-0.3 m high; 0.54-0.64 m at 0.14 m,
#: none lower).
SIDE_HEIGHT = 0.24
#: A side grasp is taken this far (m) from the bar's ends at least, in steps of SIDE_STEP.
END_MARGIN, SIDE_STEP = 0.05, 0.02
#: The base keeps this clear (m) of obstacles at a chosen side.
CLEARANCE = 0.04
#: A bar laid down flat is let go with the hand this high (m; the lowest horizontal reach).
LAY_HEIGHT = 0.16
#: A lying bar taken from another side: more headings (rad, relative to the usual one),
#: base distances from the grasp point (m), lifts above the bar's top (m), and grasp points
#: along the bar (m from the usual one: towards the hole end first, at most ALONG_UP up,
#: since the hand-off's taker grasps above the giver).
MORE_SIDES = tuple(math.radians(d) for d in range(15, 360, 15))
TOP_REACHES = (0.42, 0.45, 0.39, 0.48)
TOP_LIFTS = (0.15, 0.10)
ALONG_DOWN, ALONG_UP, ALONG_STEP = 0.07, 0.04, 0.01
#: No side takes it at a point the hand-off can use: it is taken anywhere along the bar,
#: lifted, the base drives straight back this far (m, the least that frees the usual side
#: first), the bar is put down there and picked up again as it then lies.
SHIFTS = (0.2, 0.3, 0.4, 0.5)
SHIFT_STEP = 0.05  # the straight drive back is checked clear at this spacing (m)
#: The drive's direction: straight back from the grasp, else turned by these (rad).
SHIFT_TURNS = (0.0, math.pi / 4, -math.pi / 4, math.pi / 2, -math.pi / 2)


@dataclass(frozen=True)
class RolledTopDown(TopDownGrasp):
    """The top-down grasp with the hand's roll fixed (`along` is the TCP's x axis: towards
    the bar's hole end, as the usual pick-up's hand lies) and its lift `rise` above the bar."""

    rise: float = 0.15

    @staticmethod
    def of_at(T_bar: np.ndarray, bar: BarGeometry, s: float, rise: float) -> RolledTopDown:
        g = TopDownGrasp.of(T_bar, bar, s)
        return RolledTopDown(g.point, -g.along, g.top, g.width, rise)

    def _over(self, z: float) -> IkTarget:
        p = np.array([self.point[0], self.point[1], z])
        return IkTarget(p, DOWN, self.along, roll_symmetric=False)

    @property
    def lift(self) -> IkTarget:
        return self._over(self.top + self.rise)


def base_clear(
    world: World,
    robot: SimRobot,
    pose: tuple[float, float, float],
    skip: tuple[str, ...] = (),
    near: str | None = None,
) -> bool:
    """The robot's base rectangle at `pose` keeps CLEARANCE from the static boxes, the parts
    (but `skip`) and the other robots' outlines; from part `near` (the one it is to grasp)
    it need only not overlap."""
    h = BASE_HALF
    rect = place_outline(
        np.array([[-h[0], -h[1]], [h[0], -h[1]], [h[0], h[1]], [-h[0], h[1]]]), pose
    )
    boxes = [
        (world.parts[n].body, 0.0 if n == near else CLEARANCE)
        for n in world.parts
        if n not in skip and n != robot.holding
    ]
    boxes += [(b, CLEARANCE) for n, b in world.statics.items() if n != "floor"]
    for body, margin in boxes:
        lo, hi = pb.getAABB(body, physicsClientId=world.client)
        box = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        if not outlines_clear(rect, box, margin):
            return False
    for other in world.robots.values():
        if other is robot:
            continue
        theirs = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        if not outlines_clear(rect, theirs, CLEARANCE):
            return False
    return True


class PathCheck:
    """Whether the navigation finds a path to a base pose's stand-off (the grid of the
    coarse stage, its disc-inflated form: one grid for every side tried)."""

    def __init__(self, world: World, robot: SimRobot) -> None:
        self.robot = robot
        self.grid = occupancy(world, robot)

    def ok(self, base: tuple[float, float, float], standoff: float) -> bool:
        back = _dir(base[2])[:2]
        g = np.array(base[:2], float) - back * standoff
        for _ in range(30):  # a stand-off inside an obstacle backs off, as the stage does
            if not self.grid.occ[self.grid.cell(g)]:
                break
            g = g - back * 0.05
        x, y, _ = self.robot.base_pose()
        try:
            astar(self.grid, np.array([x, y]), g)
        except SkillFailure:
            return False
        return True


def _reaches(robot: SimRobot, base: tuple[float, float, float], target: IkTarget) -> bool:
    q = robot.q_cmd.copy()
    q[0:3] = base
    try:
        ik_config(robot, target, q)
    except SkillFailure:
        return False
    return True


def _heading(d: np.ndarray) -> float:
    return math.atan2(float(d[1]), float(d[0]))


def _dir(yaw: float) -> np.ndarray:
    return np.array([math.cos(yaw), math.sin(yaw), 0.0])


class PickUpAsItLies(PickUp):
    """Pick a bar up from wherever it came to rest, the grasp chosen from its stance; then
    hold it upright to carry, as `PickUp` does (its top-down grasp where that is free)."""

    def __init__(
        self, robot: SimRobot, part: str, bar: BarGeometry = LEG, grasp_at: float = 0.12
    ) -> None:
        super().__init__(robot, part, bar, grasp_at)
        self.stance: Stance | None = None
        self.how = ""  # the grasp chosen: top_down | top_down_side | side
        self.taken_at = grasp_at  # where along the bar (m from its hole end) it is held
        self.may_shift = True  # a bar shifted once is not shifted again by the same pick-up

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        self.stance = st = stance_of(world, self.part)
        if st.kind == "lying":
            return self._lying(world)
        return self._side(world, st)

    # ---- a bar lying down: top-down ----
    def _lying(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r, bar = self.robot, self.bar
        grasp = TopDownGrasp.of(world.part_pose(self.part), bar, self.grasp_at)
        g, u = grasp.point, grasp.along
        usual = _heading(u)
        goal = (*(g - u * PICK_REACH)[:2], usual)
        # the usual side unless a robot or a fixture is there (it drives up to other parts
        # lying on the floor as it always did), or no path leads there
        paths = PathCheck(world, r)
        usual_free = base_clear(world, r, goal, skip=tuple(world.parts))
        if usual_free and paths.ok(goal, 0.15):
            self.how = "top_down"
            return super().plan(world)
        found, has_path = self._other_side(world, paths)
        if usual_free and not has_path:
            self.how = "top_down"
            return super().plan(world)
        if found is None:
            shift = self._shift(world, paths) if self.may_shift else None
            if shift is None:
                raise SkillFailure(f"pick_up: no free side to take {self.part} from (lying)")
            self.how = "shift"
            return self._shift_phases(*shift)
        base, grasp = found
        self.how = "top_down_side"
        self.taken_at = float(np.dot(grasp.point - bar.point(world.part_pose(self.part), 0.0), u))
        return pick_up_phases(r, self.part, base, grasp.phases(r, self.part))

    def _other_side(
        self, world: World, paths: PathCheck
    ) -> tuple[tuple[tuple[float, float, float], RolledTopDown] | None, bool]:
        """The first free, reachable top-down grasp from another side (at the usual grasp
        point first, then along the bar; a side the navigation has a path to first): the
        base pose and the grasp (or None), and whether a path leads there."""
        r, bar = self.robot, self.bar
        T = world.part_pose(self.part)
        along = np.arange(-ALONG_DOWN, ALONG_UP + 1e-9, ALONG_STEP)
        ss = sorted(
            (
                self.grasp_at + float(d)
                for d in along
                if END_MARGIN <= self.grasp_at + d <= bar.length - END_MARGIN
            ),
            key=lambda s: (abs(s - self.grasp_at), s),
        )
        u = TopDownGrasp.of(T, bar, self.grasp_at).along
        usual = _heading(u)
        no_path = None
        for s in ss:
            for rise in TOP_LIFTS:
                grasp = RolledTopDown.of_at(T, bar, s, rise)
                g = grasp.point
                for d in (*SIDES[1:], *(x for x in MORE_SIDES if x not in SIDES)):
                    for reach in TOP_REACHES:
                        base = (*(g - _dir(usual + d) * reach)[:2], usual + d)
                        if not (
                            base_clear(world, r, base, near=self.part)
                            and _reaches(r, base, grasp.at)
                            and _reaches(r, base, grasp.pre)
                            and _reaches(r, base, grasp.lift)
                        ):
                            continue
                        if paths.ok(base, 0.15):
                            return (base, grasp), True
                        no_path = no_path or (base, grasp)
        return no_path, False

    def _shift(
        self, world: World, paths: PathCheck
    ) -> tuple[tuple[float, float, float], RolledTopDown, np.ndarray] | None:
        """A grasp anywhere along the bar from a free side with a path, and the least drive
        (straight back first, else turned) after which the bar, put down, has a free side
        at its usual grasp point: base pose, grasp and the drive (m, x y), or None."""
        r, bar = self.robot, self.bar
        T = world.part_pose(self.part)
        ss = np.arange(END_MARGIN, bar.length - END_MARGIN + 1e-9, ALONG_STEP * 2)
        ss = sorted((float(x) for x in ss), key=lambda x: abs(x - self.grasp_at))
        u = TopDownGrasp.of(T, bar, self.grasp_at).along
        usual = _heading(u)
        g0 = TopDownGrasp.of(T, bar, self.grasp_at).point
        for s in ss:
            grasp = RolledTopDown.of_at(T, bar, s, TOP_LIFTS[-1])
            g = grasp.point
            for d in (*SIDES[1:], *(x for x in MORE_SIDES if x not in SIDES)):
                for reach in TOP_REACHES:
                    base = (*(g - _dir(usual + d) * reach)[:2], usual + d)
                    if not base_clear(world, r, base, near=self.part):
                        continue
                    drive = self._drive(world, base, g0, usual)
                    if (
                        drive is not None
                        and _reaches(r, base, grasp.at)
                        and _reaches(r, base, grasp.pre)
                        and _reaches(r, base, grasp.lift)
                        and paths.ok(base, 0.15)
                    ):
                        return base, grasp, drive
        return None

    def _drive(
        self, world: World, base: tuple[float, float, float], g0: np.ndarray, usual: float
    ) -> np.ndarray | None:
        """The least straight drive (x, y; back from the grasp first, else turned) from
        `base` that keeps clear and leaves the bar with a free side, or None."""
        for turn in SHIFT_TURNS:
            back = -_dir(base[2] + turn)[:2]
            for dist in SHIFTS:
                if not self._clear_back(world, base, back, dist):
                    break  # further along this way is no clearer
                if self._free_after(world, g0 + np.r_[back * dist, 0.0], usual, back * dist):
                    return back * dist
        return None

    def _free_after(
        self, world: World, g: np.ndarray, usual: float, by: np.ndarray | None = None
    ) -> bool:
        """With the usual grasp point moved to `g` (the bar moved by `by`, x y): its usual
        base, or one of the other sides', keeps clear of the robots and fixtures, does not
        stand on the bar where it then lies, and reaches the grasp there, its pre-grasp and
        its lift (as the pick-up that follows checks them; the bar put down as it was taken,
        only moved)."""
        r = self.robot
        u = _dir(usual)
        grasp = RolledTopDown(g, -u, g[2] + self.bar.width / 2, self.bar.width, TOP_LIFTS[0])
        lo, hi = pb.getAABB(world.parts[self.part].body, physicsClientId=world.client)
        d_xy = np.zeros(2) if by is None else np.asarray(by, float)[:2]
        bar = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]) + d_xy
        h = BASE_HALF
        corners = np.array([[-h[0], -h[1]], [h[0], -h[1]], [h[0], h[1]], [-h[0], h[1]]])
        for d in SIDES:
            base = (*(g - _dir(usual + d) * PICK_REACH)[:2], usual + d)
            skip = tuple(world.parts) if d == 0.0 else (self.part,)
            if (
                base_clear(world, r, base, skip=skip)
                and (d == 0.0 or outlines_clear(place_outline(corners, base), bar, 0.0))
                and _reaches(r, base, grasp.at)
                and _reaches(r, base, grasp.pre)
                and _reaches(r, base, grasp.lift)
            ):
                return True
        return False

    def _clear_back(
        self, world: World, base: tuple[float, float, float], back: np.ndarray, dist: float
    ) -> bool:
        """The straight drive `dist` along `back` from `base` keeps clear (the bar goes
        along; the youBot's base drives in any direction)."""
        n = max(1, int(math.ceil(dist / SHIFT_STEP)))
        r = self.robot
        for k in range(1, n + 1):
            p = np.array(base[:2]) + back * dist * k / n
            if not base_clear(world, r, (float(p[0]), float(p[1]), base[2]), skip=(self.part,)):
                return False
        return True

    def _shift_phases(
        self, base: tuple[float, float, float], grasp: RolledTopDown, drive: np.ndarray
    ) -> list[tuple[str, PhaseFactory]]:
        """Take the bar, drive straight by `drive` with it, put it down, let go, pick it up
        again as it then lies."""
        r = self.robot
        back = np.r_[drive, 0.0]
        there = (base[0] + float(back[0]), base[1] + float(back[1]), base[2])
        down = IkTarget(grasp.at.position + back, DOWN, grasp.along, roll_symmetric=False)
        up = IkTarget(grasp.pre.position + back, DOWN, grasp.along, roll_symmetric=False)
        again = PickUpAsItLies(r, self.part, self.bar, self.grasp_at)
        again.may_shift = False
        return [
            tuck_phase(r),
            *nav_phases(r, base, standoff=0.15),
            *grasp.phases(r, self.part),
            ("shift", lambda w: BaseMove(r, there, speed=0.15, name="shift")),
            ("put_down", lambda w: TcpMove(r, down, speed=0.1, name="put_down")),
            ("let_go", lambda w: Release(r)),
            ("clear", lambda w: TcpMove(r, up, speed=0.15, name="clear")),
            ("settle", lambda w: Wait(1.0, name="settle")),
            ("pick_up_again", lambda w: Then(again)),
        ]

    # ---- a bar standing or leaning: from the side ----
    def _side(self, world: World, st: Stance) -> list[tuple[str, PhaseFactory]]:
        r, bar = self.robot, self.bar
        T = world.part_pose(self.part)
        u = T[:3, 0]
        flat = u.copy()
        flat[2] = 0.0
        x, y, _ = r.base_pose()
        c = bar.point(T, bar.length / 2)
        toward = np.array([c[0] - x, c[1] - y, 0.0])
        if st.kind == "leaning" and np.linalg.norm(flat) > 1e-6:
            # across the lean: the fingers close on the axis, the hand rolls with it
            side = np.array([-flat[1], flat[0], 0.0])
            usual = _heading(side if np.dot(side, toward) >= 0 else -side)
        else:
            usual = _heading(toward) if np.linalg.norm(toward) > 1e-6 else 0.0
        ss = np.arange(END_MARGIN, bar.length - END_MARGIN + 1e-9, SIDE_STEP)
        # nearest the usual grasp point first: the hand-off and the placement that follow
        # expect the bar held there (the hand-off's taker grasps `rise` above it)
        ss = sorted(
            ss, key=lambda s: (abs(s - self.grasp_at), abs(bar.point(T, s)[2] - SIDE_HEIGHT))
        )
        paths = PathCheck(world, r)
        for need_path in (True, False):  # a side with a path first, else any free side
            for d in SIDES:
                a = _dir(usual + d)
                roll = u - np.dot(u, a) * a
                if np.linalg.norm(roll) < 0.3:
                    continue  # the axis would run along the approach: no grasp across it
                roll /= np.linalg.norm(roll)
                for s in ss:
                    p = bar.point(T, float(s))
                    grasp = SideGrasp(p, a, roll)
                    for reach in SIDE_REACHES:
                        base = (*(p - a * reach)[:2], usual + d)
                        if (
                            base_clear(world, r, base, near=self.part)
                            and (not need_path or paths.ok(base, 0.25))
                            and _reaches(r, base, grasp.at)
                            and _reaches(r, base, grasp.pre)
                            and _reaches(r, base, grasp.high)
                        ):
                            if st.end_up:
                                self.how = "lay_down"
                                return self._lay_down_phases(base, grasp)
                            self.how = "side"
                            return pick_up_phases(
                                r, self.part, base, self._side_grasp(grasp), standoff=0.25
                            )
        raise SkillFailure(f"pick_up: no side from which to grasp {self.part} ({st.text()})")

    def _side_grasp(self, grasp: SideGrasp) -> list[tuple[str, PhaseFactory]]:
        a, roll = grasp.approach, grasp.roll
        return grasp.phases(
            self.robot, self.part, self.bar.width, lambda w: self._onto_axis(w, a, roll)
        )

    def _onto_axis(self, world: World, a: np.ndarray, roll: np.ndarray) -> TcpMove:
        """Closed loop: the hand onto the bar's axis where it is now (it may have moved)."""
        r = self.robot
        tcp = r.tcp_pose()[:3, 3]
        c = self.bar.axis_point(world.part_pose(self.part), tcp)
        err = c - tcp
        err -= np.dot(err, roll) * roll  # along the axis it may grasp anywhere
        if np.linalg.norm(err) > 0.08:
            raise SkillFailure(f"pick_up: {self.part} moved {np.linalg.norm(err) * 1000:.0f} mm")
        return TcpMove(
            r, IkTarget(tcp + err, a, roll), speed=0.03, pos_tol=0.001, name="approach_fine"
        )

    def _lay_down_phases(
        self, base: tuple[float, float, float], grasp: SideGrasp
    ) -> list[tuple[str, PhaseFactory]]:
        """A bar standing on its far end would be carried upside down (the hand cannot roll
        it over while it approaches horizontally): grasp it from the side, lay it down flat,
        let go, and pick it up from the floor."""
        r, p, a = self.robot, grasp.point, grasp.approach
        across = np.cross(UP, a)
        low = np.array([p[0], p[1], LAY_HEIGHT])
        flat = IkTarget(low + UP * 0.10, a, across, roll_symmetric=True)
        down = IkTarget(low, a, across, roll_symmetric=True)
        again = PickUpAsItLies(r, self.part, self.bar, self.grasp_at)
        return [
            tuck_phase(r),
            *nav_phases(r, base, standoff=0.25),
            *self._side_grasp(grasp),
            ("lay", lambda w: TcpMove(r, flat, speed=0.15, ang_speed=0.8, name="lay")),
            ("lower", lambda w: TcpMove(r, down, speed=0.1, name="lower")),
            ("let_go", lambda w: Release(r)),
            ("back_off", lambda w: back_off(r)),
            ("settle", lambda w: Wait(1.0, name="settle")),
            ("pick_up_again", lambda w: Then(again)),
        ]
