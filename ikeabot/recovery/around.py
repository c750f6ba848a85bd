"""Work spots around robots that broke down: a broken robot is a permanent obstacle.

A robot that broke down never moves again, so waiting for it (the navigation's patience, the
dispatcher's retries, a re-plan that schedules the same step from the same spot) cannot
help: where its outline blocks the spot a step works from, the step works from another one,
found by `ikeabot.sim.skills.stance.clear_stance` (turned approaches, then the base further back or
its heading off the approach). None: `Blocked`, and the run's verdict names the broken robot.

`ScrewAround` and `PlaceAround` are `ScrewIn` and `Place` working from the stance so found
(the search is not theirs: they only say where they stand and what the arm must reach);
`GiverTurn` turns a hand-off's giver in place so that the taker spot moves off a broken
robot; `FlipAround` is the team `Flip` the first way (`FlipWay`: the usual hinge edge, then
the opposite one, the assembly turned the other way; the rim grasps along the edge) whose
stances keep clear of the broken robots through every turn, the reach checked on the
kinematic model before it starts; `for_good` marks a navigation that gave up on a broken
robot as blocked for good.
"""

from __future__ import annotations

import math
from collections.abc import Collection, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import (
    JointMove,
    Phase,
    Skill,
    SkillFailure,
    arm_mask,
    ik_config,
)
from ikeabot.sim.skills.flip import (
    FLIP_REACH,
    FLIP_STAND_OFF,
    Flip,
    FlipGrasp,
    QuarterTurn,
    assign_sides,
    flip_turns,
    reframe,
)
from ikeabot.sim.skills.manipulation import (
    MIN_LIFT,
    PLACE_REACH,
    PRE_LIFT,
    Place,
    base_pose_for,
    nav_phases,
)
from ikeabot.sim.skills.navigate import (
    LOW,
    BaseMove,
    footprint,
    outlines_clear,
    place_outline,
    robots_blocking,
)
from ikeabot.sim.skills.recover import PathCheck, base_clear
from ikeabot.sim.skills.screw import ScrewIn
from ikeabot.sim.skills.stance import (
    BLOCKED_FOR_GOOD,
    MARGIN,
    QUARTERS,
    TURNS,
    Blocked,
    Stance,
    clear_of,
    clear_stance,
    first_config,
)
from ikeabot.transforms import inv, rot4

if TYPE_CHECKING:
    from ikeabot.demo.cell import Cell
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.skills.base import PhaseFactory
    from ikeabot.sim.world import World

__all__ = [
    "BLOCKED_FOR_GOOD",
    "Blocked",
    "FlipAround",
    "FlipWay",
    "GiverTurn",
    "PlaceAround",
    "ScrewAround",
    "TURNS",
    "clear_of",
    "flip_blocked",
    "flip_turns_about",
    "for_good",
    "screw_stance",
]

Pose = tuple[float, float, float]


#: Words of a failure to reach a grasp or a target with the arm.
OUT_OF_REACH = ("cannot reach", "out of reach")
#: A robot whose outline comes this close (m) to a broken robot's stands against it: the
#: navigation stopped it there (its margin is `MARGIN`).
AGAINST = MARGIN + 0.03


def for_good(
    message: str,
    broken: Collection[str],
    world: World | None = None,
    robots: Sequence[SimRobot] = (),
) -> str:
    """A failure message that names broken robots as in the way (the navigation gave up on
    them) says they block it for good: they will never move. So does a failure to reach
    (`OUT_OF_REACH`) of a step one of whose `robots` stands against a broken robot (a
    team step's robot the navigation stopped short of its stance: every retry stops there)."""
    if BLOCKED_FOR_GOOD in message:
        return message
    who = list(robots_blocking(message, sorted(broken)))
    if not who and world is not None and any(w in message for w in OUT_OF_REACH):
        stuck = [b for b in sorted(broken) if b in world.robots]
        who = [
            b
            for b in stuck
            if any(
                not clear_of(world, r, [world.robots[b]], r.base_pose(), 0.0, AGAINST)
                for r in robots
                if r.name != b
            )
        ]
        if who:
            return (
                f"{message} (it stands against {', '.join(who)}, broken down: {BLOCKED_FOR_GOOD})"
            )
    if not who:
        return message
    return f"{message} ({', '.join(who)} broke down: {BLOCKED_FOR_GOOD})"


def screw_stance(world: World, skill: ScrewIn, broken: Sequence[SimRobot]) -> Stance:
    """A stance clear of the broken robots from which `skill` can ring and spin its bar."""
    assert skill.approach is not None
    keep = skill.approach

    def base_for(a: np.ndarray) -> Pose:
        skill.approach = a
        try:
            return ScrewIn.base_goal(skill, world)
        finally:
            skill.approach = keep

    def targets_for(a: np.ndarray) -> list[IkTarget]:
        return [ScrewIn.ring_target(skill, world, back, a) for back in (0.08, 0.0)]

    return clear_stance(
        world,
        skill.robot,
        broken,
        keep,
        base_for,
        targets_for,
        near=skill.part,
        what=f"screw: {skill.part}",
    )


class ScrewAround(ScrewIn):
    """`ScrewIn` from a stance clear of the robots that broke down (chosen as it starts, from
    where they stand then); with none broken, exactly `ScrewIn`."""

    def __init__(self, *args, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.broken = tuple(broken)
        self.around: Stance | None = None

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        if self.broken and self.approach is not None:
            self.around = screw_stance(world, self, self.broken)
            self.approach = self.around.approach
        phases = super().plan(world)
        if self.around is None or self.around.usual:
            return phases
        # the arm goes to the ring's pre-pose on the branch it reaches the ring on from there
        return [(n, self._ring_pre if n == "ring_pre" else f) for n, f in phases]

    def _ring_pre(self, world: World) -> Phase:
        r = self.robot
        q = first_config(r, [self.ring_target(world, 0.08), self.ring_target(world, 0.0)])
        if q is None:
            raise SkillFailure(f"screw: {r.name} cannot reach the ring round {self.part}")
        return JointMove(r, q, arm_mask(), speed=1.0, name="ring_pre")

    def base_goal(self, world: World) -> Pose:
        if self.around is None or self.around.usual:
            return super().base_goal(world)
        return self.around.base

    def ring_target(self, world: World, back: float, a: np.ndarray | None = None) -> IkTarget:
        # from a stance whose heading is off the approach, the tool still comes in along it
        if a is None and self.around is not None and not self.around.usual:
            a = self.around.approach
        return super().ring_target(world, back, a)

    def turned(self) -> str:
        """How the spot was changed ('' when it was not)."""
        return _turned_text(self, f"screw of {self.part}")


def _turned_text(skill: ScrewAround | PlaceAround, what: str) -> str:
    if skill.around is None or skill.around.usual:
        return ""
    names = ", ".join(b.name for b in skill.broken)
    return f"{what} from {skill.around.describe()}, clear of {names} (broken down)"


#: Stances a place tries after its four approaches from the usual distance, in this order:
#: (metres further back along the approach, heading turned off it in rad), each with every
#: approach. The usual place stands `PLACE_REACH` (0.42 m) behind the hand; the level hand
#: reaches further (as a screw's ring), so the base may stand back or swing its heading off
#: a broken robot beside the hole, the arm stretched over to it.
PLACE_STRETCH = tuple(
    (back, math.radians(skew))
    for back in (0.0, 0.06, 0.12)
    for skew in (0, 20, -20, 40, -40)
    if (back, skew) != (0.0, 0)
)


def spun_to(
    T_leg: np.ndarray, T_tcp_part: np.ndarray, a: np.ndarray, centre: np.ndarray
) -> tuple[np.ndarray, float]:
    """`T_leg` turned about the bar's own axis (through `centre`) so that the tool that holds
    it by `T_tcp_part` comes in along `a` (seen across the axis), and the turn (rad)."""
    u = T_leg[:3, 0]
    ak = (T_leg @ inv(T_tcp_part))[:3, 2]
    p = ak - u * float(np.dot(ak, u))
    q = np.asarray(a, float) - u * float(np.dot(a, u))
    th = math.atan2(float(np.dot(u, np.cross(p, q))), float(np.dot(p, q)))
    return rot4(u, th, centre) @ T_leg, th


def _place_pose(
    world: World, skill: Place, a: np.ndarray, spin: bool = False
) -> tuple[Pose, list[IkTarget]]:
    """The base pose and the arm targets (over the hole, then the insert) of `skill` placing
    from (about) approach `a`; with `spin`, from `a` itself, the bar turned about its axis
    off the quarters to suit (`PlaceAround.spin`)."""
    keep = skill.hint
    skill.hint = a
    try:
        T_leg = Place.leg_target(skill, world)
    finally:
        skill.hint = keep
    T_tp = skill.robot.grasp.T_tcp_part  # type: ignore[union-attr]
    if spin:
        T_leg = spun_to(T_leg, T_tp, a, skill.bar.point(T_leg, 0.0))[0]
    T_tcp = T_leg @ inv(T_tp)
    ax, x = T_tcp[:3, 2], T_tcp[:3, 0]
    rise = PRE_LIFT
    if skill.reach_top is not None:  # as `Place`: no higher than the level hand reaches
        rise = max(MIN_LIFT, min(PRE_LIFT, skill.reach_top - float(T_tcp[2, 3])))
    p = T_tcp[:3, 3]
    tgts = [
        IkTarget(p + np.array([0.0, 0.0, rise]), ax, x, roll_symmetric=False, roll_weight=1.0),
        IkTarget(p, ax, x, roll_symmetric=False, roll_weight=1.0),
    ]
    return base_pose_for(p, ax, PLACE_REACH), tgts


#: How far (m) the open hand draws back from a placed bar (as `back_off`).
BACK_OFF = 0.08

#: Turns of the approach (rad, `TURNS` but the quarters) a threaded bar is placed from when
#: no quarter is clear: the thread takes it at any turn about its axis.
OFF_QUARTERS = tuple(t for t in TURNS if abs(math.remainder(t, math.pi / 2)) > 1e-6)


class PlaceAround(Place):
    """`Place` from the first stance whose spot keeps clear of the robots that broke down
    (chosen as it starts): its four approaches from the usual distance, then each from
    further back or with the heading swung (`PLACE_STRETCH`), the arm reaching over the
    hole and into it from there; then, for a bar a thread takes (no `engage`: the thread
    takes it at any turn about its axis, `ThreadState.engage`, and seats it at its blueprint
    pose), the approaches off the quarters (`OFF_QUARTERS`), the bar turned about its axis
    in the hand's stead; with none broken, exactly `Place`."""

    def __init__(self, *args, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.broken = tuple(broken)
        self.around: Stance | None = None
        #: The approach the bar is turned about its axis to suit (None: a quarter's).
        self.spin_to: np.ndarray | None = None

    def leg_target(self, world: World) -> np.ndarray:
        T = super().leg_target(world)
        if self.spin_to is None:
            return T
        T_tp = self.robot.grasp.T_tcp_part  # type: ignore[union-attr]
        return spun_to(T, T_tp, self.spin_to, self.bar.point(T, 0.0))[0]

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        if self.broken and r.holding == self.part and r.grasp is not None:
            T_tcp = Place.leg_target(self, world) @ inv(r.grasp.T_tcp_part)

            def search(
                near: str,
                stretch: Sequence[tuple[float, float]],
                turns: Sequence[float] = QUARTERS,
                spin: bool = False,
            ) -> Stance:
                return clear_stance(
                    world,
                    r,
                    self.broken,
                    T_tcp[:3, 2],
                    lambda a: _place_pose(world, self, a, spin)[0],
                    lambda a: _place_pose(world, self, a, spin)[1],
                    near=near,
                    what=f"place: {self.part}",
                    turns=turns,
                    stretch=stretch,
                )

            try:  # the four approaches at the usual distance: up to the base part's edge
                self.around = search(self.base_part, ())
            except Blocked:
                try:
                    # further back or swung: the base keeps its margin from the base part
                    # too (its corner swings nearer, and the held bar comes in over it)
                    self.around = search("", PLACE_STRETCH)
                except Blocked:
                    if self.engage is not None:  # a press fit takes the bar at its quarters
                        raise
                    self.around = search("", PLACE_STRETCH, OFF_QUARTERS, spin=True)
                    self.spin_to = self.around.approach
            self.hint = self.around.approach
        phases = super().plan(world)
        st = self.around
        if st is not None and (st.back != 0.0 or st.skew != 0.0):
            # from further back or swung: to that base, and over the hole on the arm's
            # branch that goes on into it from there; the hand let go draws back with the
            # base (the arm at full stretch or swung may not reach 8 cm further back)
            own = {**dict(nav_phases(r, st.base)), "pre_place": self._pre_place}
            own["back_off"] = self._back_off
            phases = [(n, own.get(n, f)) for n, f in phases]
        if self._hangs_low(world):
            # the bar hangs lower than the navigation lets a load pass over the parts: the
            # arm takes its pose over the hole (relative to the base) before the drive
            phases = [("raise_load", self._raise_load), *phases]
        return phases

    def _hangs_low(self, world: World) -> bool:
        """The held bar's lowest point is below `LOW` (the navigation would carry it over
        low parts, the base part, it cannot pass over) and over the hole it is not: raising
        it there first helps."""
        r = self.robot
        if r.holding != self.part or self.part not in world.parts or r.grasp is None:
            return False
        lo, _ = pb.getAABB(world.part_body(self.part), physicsClientId=world.client)
        if float(lo[2]) >= LOW:
            return False
        T_leg = self.leg_target(world)
        over, into = self._over_hole(world)[1]
        rise = float(over.position[2] - into.position[2])
        ends = (self.bar.point(T_leg, 0.0), self.bar.point(T_leg, self.bar.length))
        return min(float(e[2]) for e in ends) + rise >= LOW

    def _over_hole(self, world: World) -> tuple[Pose, list[IkTarget]]:
        """The base pose the place ends at and the arm's targets over the hole and in it."""
        st, spin = self.around, self.spin_to is not None
        if st is not None:
            base, targets = _place_pose(world, self, st.approach, spin)
            return (st.base if (st.back or st.skew) else base), targets
        T_leg = self.leg_target(world)
        hint = (T_leg @ inv(self.robot.grasp.T_tcp_part))[:3, 2]  # type: ignore[union-attr]
        return _place_pose(world, self, hint)

    def _raise_load(self, world: World) -> Phase:
        r = self.robot
        base, targets = self._over_hole(world)
        q = first_config(r, targets, base)
        if q is None:
            raise SkillFailure(f"place: {r.name} cannot reach over the hole for {self.part}")
        q[0:3] = r.q_cmd[0:3]
        return JointMove(r, q, arm_mask(), speed=0.9, name="raise_load")

    def _back_off(self, world: World) -> Phase:
        """The open hand drawn `BACK_OFF` straight back along its approach by the base (the
        arm as it is)."""
        r = self.robot
        a = r.tcp_pose()[:3, 2].copy()
        a[2] = 0.0
        a /= max(float(np.linalg.norm(a)), 1e-9)
        x, y, yaw = r.base_pose()
        goal = (x - float(a[0]) * BACK_OFF, y - float(a[1]) * BACK_OFF, yaw)
        return BaseMove(r, goal, 0.15, 0.3, tol=0.003, name="back_off")

    def _pre_place(self, world: World) -> Phase:
        r = self.robot
        assert self.around is not None
        spin = self.spin_to is not None
        q = first_config(r, _place_pose(world, self, self.around.approach, spin)[1])
        if q is None:
            raise SkillFailure(f"place: {r.name} cannot reach over the hole for {self.part}")
        return JointMove(r, q, arm_mask(), speed=0.9, name="pre_place")

    def turned(self) -> str:
        """How the spot was changed ('' when it was not)."""
        text = _turned_text(self, f"place of {self.part}")
        if text and self.spin_to is not None:
            text = text.replace(" from ", " (the bar turned about its axis) from ", 1)
        return text


def _boxes(world: World, skip: Collection[str]) -> list[np.ndarray]:
    """The static boxes and the parts (but `skip`) seen from above, as outlines."""
    bodies = [world.parts[n].body for n in world.parts if n not in skip]
    bodies += [b for n, b in world.statics.items() if n != "floor"]
    out = []
    for body in bodies:
        lo, hi = pb.getAABB(body, physicsClientId=world.client)
        out.append(np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]]))
    return out


class GiverTurn(Skill):
    """Before a hand-off whose taker spot a broken robot blocks: the giver turns in place,
    holding the part, by the least turn (`TURNS`, up to 90 deg either way) that moves the
    taker spot (face to face, `HandOff.taker_base`) clear of the broken robots, of the
    fixtures and the parts, with a path to it; the hand-off is then planned from there.
    Nothing to do when the spot is clear; `Blocked` when no turn is."""

    name = "giver_turn"

    def __init__(self, giver: SimRobot, taker: SimRobot, broken: Sequence[SimRobot]) -> None:
        super().__init__([giver])
        self.giver, self.taker, self.broken = giver, taker, tuple(broken)
        self.turn = 0.0

    def taker_at(self, world: World, turn: float) -> Pose:
        """Where the taker stands if the giver turns by `turn` about its base centre."""
        from ikeabot.sim.skills.manipulation import HandOff

        x, y, yaw = self.giver.base_pose()
        tx, ty, tyaw = HandOff.taker_base(world, self.giver)
        c, s = math.cos(turn), math.sin(turn)
        dx, dy = tx - x, ty - y
        return (x + c * dx - s * dy, y + s * dx + c * dy, tyaw + turn)

    def _sweep_clear(self, world: World, turn: float) -> bool:
        """The giver's outline (the part it holds too) keeps clear while it turns."""
        x, y, yaw = self.giver.base_pose()
        mine = footprint(world, self.giver)
        others = [place_outline(footprint(world, b), b.base_pose()) for b in self.broken]  # type: ignore[arg-type]
        here = place_outline(mine, (x, y, yaw))
        # what it stands clear of now (a staged part within reach of the station may not be)
        boxes = [
            b for b in _boxes(world, {self.giver.holding or ""}) if outlines_clear(here, b, 0.0)
        ]
        for s in np.linspace(0.0, 1.0, 7)[1:]:
            at = place_outline(mine, (x, y, yaw + s * turn))
            if not all(outlines_clear(at, o, MARGIN) for o in others):
                return False
            if not all(outlines_clear(at, b, 0.0) for b in boxes):
                return False
        return True

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        if not self.broken or clear_of(
            world, self.taker, self.broken, self.taker_at(world, 0.0), 0.25
        ):
            return []
        paths: PathCheck | None = None
        for t in TURNS[1:]:
            if t > math.pi / 2 + 1e-9:
                break
            for turn in (t, -t):
                at = self.taker_at(world, turn)
                if not clear_of(world, self.taker, self.broken, at, 0.25):
                    continue
                if not base_clear(world, self.taker, at) or not self._sweep_clear(world, turn):
                    continue
                paths = paths or PathCheck(world, self.taker)
                if not paths.ok(at, 0.25):
                    continue
                self.turn = turn
                x, y, yaw = self.giver.base_pose()
                goal = (x, y, yaw + turn)
                return [
                    (
                        "giver_turn",
                        lambda w, goal=goal: BaseMove(
                            self.giver, goal, 0.1, 0.3, tol=0.002, name="giver_turn"
                        ),
                    )
                ]
        names = ", ".join(b.name for b in self.broken)
        raise Blocked(
            f"hand_off: {names} (broken down) {BLOCKED_FOR_GOOD}: the taker spot is taken and "
            f"no turn of {self.giver.name} up to 90 deg frees one"
        )

    def turned(self) -> str:
        """How the hand-off spot was changed ('' when it was not)."""
        if self.turn == 0.0:
            return ""
        names = ", ".join(b.name for b in self.broken)
        return (
            f"hand-off with {self.giver.name} turned {math.degrees(self.turn):+.0f} deg, "
            f"the taker spot clear of {names} (broken down)"
        )


#: Where the first turn's rim grasps go along the hinge-side rims (m from the hinge edge),
#: tried in this order (the usual first): nearer the hinge keeps the base's sweep short.
RIM_AT = (0.15, 0.10, 0.08, 0.20, 0.25)
#: Samples of each quarter turn checked (the base follows the grasp round the hinge).
ARC_SAMPLES = 5


@dataclass(frozen=True)
class FlipWay:
    """One way to flip the assembly: about the base part's usual hinge edge (`half` False) or
    the opposite one (the assembly turned the other way, `half` True: the blueprint only
    needs it upside down), the first turn's rim grasps `rim_at` from the hinge edge."""

    half: bool
    rim_at: float
    turns: tuple[QuarterTurn, ...]

    @property
    def usual(self) -> bool:
        return not self.half and self.rim_at == RIM_AT[0]

    def describe(self) -> str:
        """How it differs from the usual flip, in words ('' when it does not)."""
        out = ["turned the other way (about the opposite edge)"] if self.half else []
        if self.rim_at != RIM_AT[0]:
            out.append(f"the rims grasped {self.rim_at * 1000:.0f} mm from the hinge")
        return ", ".join(out)


def _half_turn(cell: Cell) -> np.ndarray:
    """A half turn about the vertical through the base part's box centre (work frame)."""
    return rot4((0.0, 0.0, 1.0), math.pi, cell.layout.root_centre)


def flip_turns_about(cell: Cell, half: bool, rim_at: float) -> tuple[QuarterTurn, ...]:
    """`flip_turns` for the cell's base part, laid out in its work frame turned by a half turn
    about the vertical when `half` (the hinge on the opposite bottom edge, the parts nearest
    that edge as the second turn's hinge), in the base part's frame (as `SimExecutor.flip`)."""
    T = _half_turn(cell) if half else np.eye(4)
    Ti = inv(T)
    lay = cell.layout

    def in_frame(X: np.ndarray) -> np.ndarray:
        return Ti @ cell.in_work(X)

    lo = lay.root_centre - np.asarray(lay.root_half)
    holes = {
        p: in_frame(np.array([*cell.hole_in_root(s), 1.0]))[:3] - lo
        for s, p in cell.blueprint.spots.items()
    }
    near = sorted(holes, key=lambda p: holes[p][0])[:2]
    if len(near) != 2 or any(holes[p][0] > cell.top_size[0] / 2 for p in near):
        raise Blocked(f"flip: {cell.root} has no two parts on that hinge edge")
    near = sorted(near, key=lambda p: holes[p][1])
    # the platform's y span under the base part, in this frame
    _, centre, hw = next(b for b in lay.platform if b[0] == "platform")
    W = np.linalg.inv(cell.work_pose() @ T)
    ys = [
        float((W @ np.array([centre[0], centre[1] + s * hw[1], centre[2], 1.0]))[1])
        for s in (-1.0, 1.0)
    ]

    def outline(x: float, z: float) -> tuple[float, float] | None:
        p = T @ np.array([x, 0.0, z, 1.0])
        span = cell.outline_in_work(float(p[0]), float(p[2]))
        if span is None:
            return None
        yy = [float((Ti @ np.array([p[0], y, p[2], 1.0]))[1]) for y in span]
        return (min(yy), max(yy))

    box = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
    pts = []
    for part, m in lay.models.items():
        P = Ti @ cell.in_work(cell.blueprint.parts[part][1])
        pts.append((box * m.half_extents + m.centre) @ P[:3, :3].T + P[:3, 3])
    turns = flip_turns(
        cell.root,
        cell.top_size,
        lay.stand_off,
        (near[0], near[1]),
        cell.bars[near[0]],
        tuple(in_frame(cell.target_in_root(cell.spot_of_part(n))) for n in near),
        rim_at=rim_at,
        clear_y=(min(ys), max(ys)),
        corner=lo,
        outline=outline,
        profile=np.vstack(pts),
    )
    return reframe(turns, cell.root, lay.work @ T)


def _grasp_pose(world: World, body: str, g: FlipGrasp) -> np.ndarray:
    if g.T_body_tcp is not None:
        return world.part_pose(body) @ g.T_body_tcp
    return world.part_pose(g.part) @ g.T_part_tcp


def _whole_body_at(robot: SimRobot, base: Pose, target: IkTarget) -> np.ndarray | None:
    """A whole-body configuration reaching `target` from the base at `base` (as the flip's
    pre-grasp solves it: the base moves as little as it must), or None."""
    q = robot.q_cmd.copy()
    q[0:3] = base
    try:
        return ik_config(robot, target, q, whole_body=True)
    except SkillFailure:
        return None


def flip_blocked(
    world: World,
    robots: Sequence[SimRobot],
    body: str,
    turns: Sequence[QuarterTurn],
    broken: Sequence[SimRobot],
    check_reach: bool = True,
) -> str:
    """Why flipping `body` by `turns` with `robots` (in the order of the turns' grasps) is
    blocked by the `broken` robots ('' when it is not): each robot's stance for its grasp
    (`FLIP_REACH` behind it), through each quarter turn as its base follows the grasp round
    the hinge, keeps clear of them; with `check_reach`, the arm reaches each grasp from there
    (the kinematic model, before the flip starts)."""
    T_body = world.part_pose(body)
    M = np.eye(4)  # the turns made so far, in the world
    for k, turn in enumerate(turns):
        c0 = (M @ T_body @ np.append(turn.p0, 1.0))[:3]
        c1 = (M @ T_body @ np.append(turn.p1, 1.0))[:3]
        axis = (c1 - c0) / np.linalg.norm(c1 - c0)
        for r, g in zip(robots, turn.grasps, strict=True):
            G0 = M @ _grasp_pose(world, body, g)
            for s in np.linspace(0.0, 1.0, ARC_SAMPLES):
                G = rot4(axis, s * turn.angle, c0) @ G0
                base = base_pose_for(G[:3, 3], G[:3, 2], FLIP_REACH)
                final = FLIP_STAND_OFF if s == 0.0 else 0.0
                where = f"turn {k + 1} at {math.degrees(s * turn.angle):.0f} deg"
                if not clear_of(world, r, broken, base, final=final):
                    return f"{r.name}'s stance on {g.part} ({where}) is taken"
                if check_reach:
                    q = _whole_body_at(r, base, IkTarget(G[:3, 3], G[:3, 2], G[:3, 0]))
                    if q is None:
                        return f"{r.name} cannot reach its grasp on {g.part} ({where})"
                    if not clear_of(world, r, broken, tuple(q[0:3]), final=0.0):
                        return f"{r.name}'s base reaching {g.part} ({where}) meets them"
        M = rot4(axis, turn.angle, c0) @ M
    return ""


class FlipAround(Flip):
    """`Flip` the first way (`FlipWay`: the usual hinge edge, then the opposite one; the rim
    grasps at each of `RIM_AT`) whose stances keep clear of the robots that broke down through
    every turn and from which both arms reach their grasps (chosen as it starts); with none
    broken, exactly `Flip`."""

    def __init__(self, *args, cell: Cell, broken: Sequence[SimRobot] = (), **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.cell = cell
        self.broken = tuple(broken)
        self.way: FlipWay | None = None

    def choose(self, world: World) -> FlipWay:
        """The first way to flip clear of the broken robots (`FlipWay`), which the flip then
        takes (its robots in the order of that way's grasps); `Blocked` when none is left."""
        crew = self.robots
        usual = FlipWay(False, RIM_AT[0], self.turns)
        if not flip_blocked(world, crew, self.body, self.turns, self.broken, check_reach=False):
            self.way = usual
            return usual
        why = []
        paths: dict[str, PathCheck] = {}
        skip = tuple(self.cell.world.parts)
        for half in (False, True):
            for rim in RIM_AT:
                way = usual if (not half and rim == RIM_AT[0]) else None
                if way is None:
                    try:
                        way = FlipWay(half, rim, flip_turns_about(self.cell, half, rim))
                    except Blocked as err:  # no parts to turn on near the opposite edge
                        why.append(str(err).removeprefix("flip: "))
                        continue
                rs = assign_sides(world, crew, self.body, way.turns[0])
                why_not = flip_blocked(world, rs, self.body, way.turns, self.broken)
                if not why_not:
                    for r, g in zip(rs, way.turns[0].grasps, strict=True):
                        G = _grasp_pose(world, self.body, g)
                        base = base_pose_for(G[:3, 3], G[:3, 2], FLIP_REACH)
                        if not base_clear(world, r, base, skip=skip):
                            why_not = f"{r.name}'s stance is on a fixture"
                            break
                        p = paths.setdefault(r.name, PathCheck(world, r))
                        if not p.ok(base, FLIP_STAND_OFF):
                            why_not = f"no path to {r.name}'s stance"
                            break
                if not why_not:
                    self.robots, self.way = rs, way
                    return way
                why.append(why_not)
        names = ", ".join(b.name for b in self.broken)
        raise Blocked(
            f"flip: {names} (broken down) {BLOCKED_FOR_GOOD}: no way to flip {self.body} "
            f"clear of {names} ({len(why)} ways tried: {'; '.join(dict.fromkeys(why))})"
        )

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        if self.broken:
            self.turns = self.choose(world).turns
        return super().plan(world)

    def turned(self) -> str:
        """How the flip was changed ('' when it was not)."""
        if self.way is None or self.way.usual:
            return ""
        names = ", ".join(b.name for b in self.broken)
        return f"flip of {self.body} {self.way.describe()}, clear of {names} (broken down)"
