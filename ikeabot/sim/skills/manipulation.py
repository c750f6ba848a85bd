"""PickUp, HandOff and Place (a bar into one hole), PlaceJoins (any part onto its holes),
PickUpEdge and HandOffEdge (a panel by an edge; the grasps themselves: `grasp`).

Conventions for a leg-like bar: part x is the long axis, the hole end is x = 0, the bar axis
runs through ``axis_offset`` (its cross-section centre). A picked bar is carried upright,
hole end down, the gripper approaching horizontally (the 5-DOF arm's natural grasp).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.faults.hooks import seen_target
from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.bar import QUARTER_TURNS, BarGeometry
from ikeabot.sim.joins import HolePair, JoinState, common_axis
from ikeabot.sim.robot import TUCK
from ikeabot.sim.skills.base import (
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Release,
    Skill,
    SkillFailure,
    SkillStatus,
    TcpMove,
    arm_mask,
    arm_target,
    ik_config,
    move_to,
)
from ikeabot.sim.skills.engage import holes_meet
from ikeabot.sim.skills.grasp import UP, EdgeGrasp, TopDownGrasp
from ikeabot.sim.skills.navigate import _Coarse, precise
from ikeabot.sim.skills.retract import retreat
from ikeabot.sim.thread import ThreadState
from ikeabot.transforms import inv, rot4, trans

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: Reach of the TCP ahead of the base centre for a horizontal approach, and its height.
CARRY_REACH = 0.50
CARRY_HEIGHT = 0.40
#: Where the floor grasp is made, ahead of the base centre.
PICK_REACH = 0.42
#: Reach for placing (the TCP is high there, so closer in).
PLACE_REACH = 0.42
#: Above the insert pose the placing hand starts (m), when the level hand reaches so high.
PRE_LIFT = 0.03
#: The least a bar's screw tip starts above its hole's mouth before going in (m).
MIN_LIFT = 0.008
#: The lift a grasp for a hole high up is chosen for (m): MIN_LIFT and room for the part
#: lying a few millimetres higher than its blueprint pose, or the bar slipping in the hand.
PLANNED_LIFT = 0.016
#: The lowest grasp on a bar (m from its hole end to the TCP): the pads are 20 mm tall.
MIN_GRASP = 0.012
#: Place puts a bar's end this far above its hole (m) past the screw's length: the tip's
#: 1 mm clearance.
TIP_CLEARANCE = 0.001


def nav_phases(
    robot: SimRobot,
    goal: tuple[float, float, float],
    standoff: float = 0.15,
    coarse_speed: float = 0.7,
    precise_speed: float = 0.15,
    ignore: tuple[str, ...] = (),
) -> list[tuple[str, PhaseFactory]]:
    """Coarse (planned, global frame) then precise (straight, part frame) navigation."""
    gx, gy, gyaw = goal
    stage = (gx - standoff * math.cos(gyaw), gy - standoff * math.sin(gyaw), gyaw)

    def coarse(w: World) -> _Coarse:
        x, y = robot.q_cmd[0], robot.q_cmd[1]
        if math.hypot(gx - x, gy - y) < standoff + 0.05:
            return _Coarse(robot, (float(x), float(y), gyaw), coarse_speed, ignore)
        return _Coarse(robot, stage, coarse_speed, ignore, final=(gx, gy))

    return [
        ("navigate_coarse", coarse),
        (
            "navigate_precise",
            lambda w: precise(robot, goal, precise_speed, 0.4, standoff),
        ),
    ]


def base_pose_for(
    tcp: np.ndarray, approach: np.ndarray, reach: float = CARRY_REACH
) -> tuple[float, float, float]:
    """Base pose that puts a horizontal-approach TCP ``reach`` ahead on the base's x axis."""
    a = np.array([approach[0], approach[1], 0.0])
    a /= np.linalg.norm(a)
    yaw = math.atan2(a[1], a[0])
    lateral = np.array([-a[1], a[0], 0.0]) * 0.0
    b = tcp - a * reach + lateral
    return float(b[0]), float(b[1]), yaw


def carry_target(
    robot: SimRobot,
    leg_axis_in_tcp: np.ndarray,
    base: tuple[float, float, float] | None = None,
    height: float = CARRY_HEIGHT,
    reach: float = CARRY_REACH,
) -> IkTarget:
    """TCP target holding a bar upright in front of the base (bar x axis pointing up)."""
    x, y, yaw = base if base is not None else tuple(float(v) for v in robot.q_cmd[:3])
    fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
    pos = np.array([x, y, 0.0]) + fwd * reach + UP * height
    lx = float(leg_axis_in_tcp[0])
    return IkTarget(pos, fwd, UP * (1.0 if lx > 0 else -1.0), roll_symmetric=False, roll_weight=1.0)


LEG = BarGeometry()


def high_grasp(
    reach_top: float, hole_z: float, default: float, screw_length: float = 0.010
) -> float:
    """Where along a bar (m from its hole end) a placer holds it for a hole `hole_z` up: the
    `default` unless the level hand (at most `reach_top` high, `level_height`) could not
    then start `PRE_LIFT` above the insert pose; lower down the bar then, so that it starts
    `PLANNED_LIFT` above (never below `MIN_GRASP`: Place reports what is out of reach)."""
    insert = hole_z + screw_length + TIP_CLEARANCE
    if insert + PRE_LIFT + default <= reach_top:
        return default
    return max(MIN_GRASP, min(default, reach_top - insert - PLANNED_LIFT))


def level_back_off(robot: SimRobot, distance: float = 0.08) -> TcpMove:
    """Draw a level hand straight back along its approach, the base backing with it (at a
    panel's edge the arm alone cannot fold back at that height)."""
    T = robot.tcp_pose()
    return TcpMove(
        robot,
        IkTarget(T[:3, 3] - T[:3, 2] * distance, T[:3, 2], T[:3, 0]),
        speed=0.15,
        whole_body=True,
        name="back_off",
    )


def back_off(robot: SimRobot) -> TcpMove:
    """Draw the hand 8 cm straight back along the gripper's approach axis, the base backing
    with it when the arm alone does not reach (`retreat`: a level hand near the reach limit;
    carried_top at 120 Hz released a leg with the TCP 7 mm lower and 1.2 deg tilted than at
    240 Hz, and the arm-only back-off missed by 12 mm)."""
    return retreat(robot, 0.08, name="back_off")


class PickUp(Skill):
    """Drive to a bar lying on the floor, grasp it top-down, lift it upright to carry."""

    name = "pick_up"

    def __init__(
        self, robot: SimRobot, part: str, bar: BarGeometry = LEG, grasp_at: float = 0.12
    ) -> None:
        super().__init__([robot])
        self.robot, self.part, self.bar, self.grasp_at = robot, part, bar, grasp_at

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        grasp = TopDownGrasp.of(world.part_pose(self.part), self.bar, self.grasp_at)
        u = grasp.along
        goal_xy = grasp.point - u * PICK_REACH
        goal = (float(goal_xy[0]), float(goal_xy[1]), math.atan2(u[1], u[0]))
        return pick_up_phases(self.robot, self.part, goal, grasp.phases(self.robot, self.part))


def tuck_phase(robot: SimRobot) -> tuple[str, PhaseFactory]:
    """Fold the arm in (before driving off, after letting go)."""
    return (
        "tuck",
        lambda w: JointMove(robot, arm_target(robot, TUCK), arm_mask(), speed=0.9, name="tuck"),
    )


def pick_up_phases(
    robot: SimRobot,
    part: str,
    base: tuple[float, float, float],
    grasp: list[tuple[str, PhaseFactory]],
    standoff: float = 0.15,
) -> list[tuple[str, PhaseFactory]]:
    """A pick-up: tuck, drive to `base`, the `grasp`'s phases, then hold the bar upright to
    carry (SkillFailure if it slipped out while lifting)."""
    r = robot

    def carry(w: World) -> TcpMove:
        if r.grasp is None:  # it slipped out while lifting
            raise SkillFailure(f"pick_up: {r.name} lost {part} before the carry")
        axis_in_tcp = r.grasp.T_tcp_part[:3, 0]
        return TcpMove(r, carry_target(r, axis_in_tcp), speed=0.2, ang_speed=1.5, name="carry")

    return [tuck_phase(r), *nav_phases(r, base, standoff=standoff), *grasp, ("carry", carry)]


class Then(Phase):
    """Run a whole skill as one phase (one planned once the world is as the phases before
    left it: a pick-up once the part lies anew, a hand-off once the bar is carried)."""

    name = "then"
    timeout = 180.0

    def __init__(self, skill: Skill) -> None:
        self.skill = skill

    def enter(self, world: World) -> None:
        self.skill.start(world)

    def update(self, world: World, t: float) -> bool:
        status = self.skill.tick(world)
        if status is SkillStatus.FAILED:
            raise SkillFailure(self.skill.result.message if self.skill.result else "failed")
        return status is SkillStatus.SUCCEEDED


def _approach_fine(taker: SimRobot, point: np.ndarray, a: np.ndarray, what: str) -> TcpMove:
    """A hand-off taker's closed-loop last move: its TCP shifted by the measured offset of
    `point` (the bar's axis, the panel's edge), refused when that is over 3 cm."""
    err = point - taker.tcp_pose()[:3, 3]
    if np.linalg.norm(err) > 0.03:
        raise SkillFailure(f"hand_off: {what} {np.linalg.norm(err) * 1000:.0f} mm off")
    return TcpMove(
        taker,
        IkTarget(taker.fk(taker.q_cmd)[:3, 3] + err, a, UP),
        speed=0.03,
        pos_tol=0.001,
        name="approach_fine",
    )


class HandOff(Skill):
    """The giver holds a bar upright; the taker comes face to face, grasps higher, the giver
    lets go and backs off."""

    name = "hand_off"

    def __init__(
        self,
        giver: SimRobot,
        taker: SimRobot,
        part: str,
        bar: BarGeometry = LEG,
        rise: float = 0.11,
        place_at: tuple[float, float] | None = None,
    ) -> None:
        super().__init__([giver, taker])
        self.giver, self.taker, self.part, self.bar, self.rise = giver, taker, part, bar, rise
        #: (highest level TCP, height of the hole the taker will place the bar in): the
        #: taker's grasp is then chosen for that hole (`high_grasp`).
        self.place_at = place_at
        #: A giver that holds the bar other than upright in its carry pose takes that first.
        self.carry_first = True

    def carried(self, world: World) -> bool:
        """The giver holds the bar as a pick-up leaves it: its hand at the carry pose in
        front of its base (`_carry_pose`). Not so when the pick-up was cut short after the
        grasp (a re-plan aborts the running steps): the bar may still lie on the floor."""
        return _carry_pose(self.giver) is None

    def _carry_first(self, world: World) -> list[tuple[str, PhaseFactory]]:
        """The giver lifts the bar clear of the floor (`CARRY_LIFT`, straight up), holds it
        upright in its carry pose, and the hand-off is planned from there."""
        g = self.giver
        assert g.grasp is not None
        T = g.tcp_pose()
        up = IkTarget(T[:3, 3] + UP * CARRY_LIFT, T[:3, 2], T[:3, 0], roll_symmetric=False)
        axis_in_tcp = g.grasp.T_tcp_part[:3, 0]
        then = HandOff(g, self.taker, self.part, self.bar, self.rise, self.place_at)
        then.carry_first = False
        return [
            ("giver_raise", lambda w: TcpMove(g, up, speed=0.1, name="giver_raise")),
            (
                "giver_carry",
                lambda w: TcpMove(
                    g, carry_target(g, axis_in_tcp), speed=0.2, ang_speed=1.5, name="giver_carry"
                ),
            ),
            ("hand_off", lambda w: Then(then)),
        ]

    @staticmethod
    def taker_base(
        world: World, giver: SimRobot, reach: float = CARRY_REACH
    ) -> tuple[float, float, float]:
        x, y, yaw = giver.base_pose()
        fwd = np.array([math.cos(yaw), math.sin(yaw)])
        tcp = _held_at(giver)
        b = tcp[:2] + fwd * reach
        return float(b[0]), float(b[1]), yaw + math.pi

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        g, t = self.giver, self.taker
        if g.holding != self.part:
            raise SkillFailure(f"hand_off: {g.name} does not hold {self.part}")
        if self.carry_first and not self.carried(world):
            return self._carry_first(world)
        goal = self.taker_base(world, g)
        T_tcp_g = g.tcp_pose()
        a = -T_tcp_g[:3, 2]
        a[2] = 0.0
        a /= np.linalg.norm(a)
        # The taker's pads go round the bar's axis (measured), `rise` above the giver's, or
        # for a hole high up as low down the bar as placing it there needs.
        T_bar = world.part_pose(self.part)
        point = self.bar.axis_point(T_bar, T_tcp_g[:3, 3] + UP * self.rise)
        goal = _facing(goal, point - T_tcp_g[:3, 3], a)
        margin, raised = 0.03, 0.0
        if self.place_at is not None:
            end = self.bar.point(T_bar, 0.0)
            s0 = float(np.dot(point - end, T_bar[:3, 0]))
            s = high_grasp(*self.place_at, s0)
            if s < s0:  # lower down the bar: the giver lifts it as far as the taker needs
                margin = s
                raised = self.giver_lift(end + T_bar[:3, 0] * s, a, goal)
                point = end + T_bar[:3, 0] * s + UP * raised
        pre = IkTarget(point - a * 0.08, a, UP)
        at = IkTarget(point, a, UP)

        def lift_giver(w: World) -> TcpMove:
            return TcpMove(
                g,
                IkTarget(T_tcp_g[:3, 3] + UP * raised, T_tcp_g[:3, 2], T_tcp_g[:3, 0]),
                speed=0.1,
                name="giver_lift",
            )

        def fine(w: World) -> TcpMove:
            # Closed loop: shift the TCP by the measured offset of the bar's axis.
            c = self.bar.axis_point(w.part_pose(self.part), t.tcp_pose()[:3, 3], margin)
            return _approach_fine(t, c, a, "bar")

        return [
            *([("giver_lift", lift_giver)] if raised > 0.0 else []),
            *nav_phases(t, goal, standoff=0.25),
            ("open", lambda w: Fingers(t, self.bar.width + 0.024)),
            ("pre_grasp", move_to(t, pre, speed=0.9, name="pre_grasp")),
            ("approach", lambda w: TcpMove(t, at, speed=0.15, name="approach")),
            ("approach_fine", fine),
            ("close", lambda w: _Swap(t, self.part, self.bar.width - 0.03)),
            ("giver_release", lambda w: Release(g)),
            ("giver_back_off", lambda w: back_off(g)),
        ]

    def giver_lift(
        self, point: np.ndarray, a: np.ndarray, goal: tuple[float, float, float]
    ) -> float:
        """How far (m, in 1 cm steps) the giver lifts the bar for the taker's level hand,
        from its base `goal`, to reach `point` (and 8 cm before it): 0 if it reaches it as
        it is; SkillFailure if no lift within the giver's own reach does."""
        g, t = self.giver, self.taker
        T_g = g.tcp_pose()
        q_t = t.q_cmd.copy()
        q_t[:3] = goal

        def reaches(robot: SimRobot, target: IkTarget, q: np.ndarray) -> bool:
            try:
                ik_config(robot, target, q)
            except SkillFailure:
                return False
            return True

        for k in range(11):
            dz = 0.01 * k
            p = point + UP * dz
            if (
                reaches(t, IkTarget(p - a * 0.08, a, UP), q_t)
                and reaches(t, IkTarget(p, a, UP), q_t)
                and (
                    k == 0
                    or reaches(g, IkTarget(T_g[:3, 3] + UP * dz, T_g[:3, 2], T_g[:3, 0]), g.q_cmd)
                )
            ):
                return dz
        raise SkillFailure(
            f"hand_off: {t.name}'s level hand cannot take {self.part} "
            f"{float(np.dot(point, UP)):.2f} m up, nor {g.name} lift it within its reach"
        )


#: A giver whose hand is more than this (m) below its carry pose, or whose bar's axis is
#: less than this (rad) above the floor, carries the bar first, lifting it this far (m)
#: straight up before (off the floor, where a cut-short pick-up left it).
CARRIED_LOW, UPRIGHT_MIN, CARRY_LIFT = 0.10, math.radians(60), 0.15


def _carry_pose(giver: SimRobot) -> np.ndarray | None:
    """Where the giver's hand holds its bar upright to carry it (`carry_target`), when it
    does not hold it so: the bar's axis below `UPRIGHT_MIN` or the hand more than
    `CARRIED_LOW` below that pose; None when it does (or holds nothing). Generous bounds: a
    carry that stopped a little short (a bar taken from another side is carried 12 deg
    off vertical) is a carry."""
    if giver.grasp is None or giver.holding is None:
        return None
    want = carry_target(giver, giver.grasp.T_tcp_part[:3, 0], giver.base_pose()).position
    axis = giver.tcp_pose()[:3, :3] @ giver.grasp.T_tcp_part[:3, 0]
    upright = abs(float(axis[2])) >= math.sin(UPRIGHT_MIN)
    low = float(want[2] - giver.tcp_pose()[2, 3]) > CARRIED_LOW
    return want if low or not upright else None


def _held_at(giver: SimRobot) -> np.ndarray:
    """Where the giver's hand is for the hand-off: at its carry pose, once it has taken it."""
    want = _carry_pose(giver)
    return giver.tcp_pose()[:3, 3] if want is None else want


#: A bar held this far (m) off the giver's hand plane moves the taker's base across to it.
OFF_PLANE = 0.005


def _facing(
    goal: tuple[float, float, float], off: np.ndarray, a: np.ndarray
) -> tuple[float, float, float]:
    """The taker's base moved across its approach `a` by the grasp point's offset `off`
    from the giver's TCP (a bar carried tilted: the 5-DOF level hand reaches only in its
    arm's plane, so the plane must pass through the point), when beyond OFF_PLANE."""
    side = np.array([-a[1], a[0], 0.0])
    e = float(np.dot(off, side))
    if abs(e) <= OFF_PLANE:
        return goal
    return (goal[0] + side[0] * e, goal[1] + side[1] * e, goal[2])


class _Swap(Fingers):
    """Close the taker's fingers; the part is still held by the giver (two grasps for a moment)."""

    def __init__(self, robot: SimRobot, part: str, width: float) -> None:
        super().__init__(robot, width, grasp=part)


class Place(Skill):
    """Bring a carried bar to its hole: its screw tip (``screw_length`` out of the bar end)
    goes into the hole, within capture tolerance, where the thread takes it (see Screw).
    ``engage`` puts another joint there instead (a dowel's `DowelFit`, pushed home by
    PressFit): called with the world once the tip is in the hole's mouth."""

    name = "place"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        approach_hint: np.ndarray | None = None,
        bar: BarGeometry = LEG,
        screw_length: float = 0.010,
        capture: float = 0.003,
        engage: Callable[[World], object] | None = None,
        reach_top: float | None = None,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part, self.base_part, self.bar = robot, part, base_part, bar
        self.target_in_base = np.asarray(target_in_base, float)
        self.hint = approach_hint
        self.screw_length, self.capture, self.engage = screw_length, capture, engage
        #: The highest the level hand reaches (`level_height`); None: no limit.
        self.reach_top = reach_top

    def leg_target(self, world: World) -> np.ndarray:
        """The bar's world pose with its screw tip just in the hole, turned about its axis to
        suit the grasp and the approach hint: by any quarter turn for a screw (the thread
        turns it to its blueprint pose as it seats), for a press fit only by those that leave
        the bar the same (`BarGeometry.turns`: quarters for a square bar, a half turn for a
        rectangular one, sixths for a hexagonal one), since it stays as it is pushed home."""
        r = self.robot
        if r.grasp is None:
            raise SkillFailure(f"place: {r.name} does not hold {self.part}")
        T_goal = world.part_pose(self.base_part) @ seen_target(
            world, r.name, self.part, self.target_in_base
        )
        c = self.bar.point(T_goal, 0.0)
        axis = T_goal[:3, 0]
        T_tp = r.grasp.T_tcp_part
        best, best_score = None, -np.inf
        hint = (
            self.hint
            if self.hint is not None
            else (c - world.part_pose(self.base_part)[:3, 3]) * -1
        )
        hint = np.asarray(hint, float)
        hint[2] = 0.0
        hint /= np.linalg.norm(hint)
        turns = QUARTER_TURNS if self.engage is None else self.bar.turns
        for turn in turns:
            Tk = rot4(axis, turn, c) @ T_goal
            Tk = trans(*(axis * (self.screw_length + TIP_CLEARANCE))) @ Tk
            a = (Tk @ inv(T_tp))[:3, 2]
            score = float(np.dot(a, hint))
            if score > best_score:
                best, best_score = Tk, score
        assert best is not None
        return best

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        if r.holding != self.part:
            raise SkillFailure(f"place: {r.name} does not hold {self.part}")
        T_leg = self.leg_target(world)
        T_tcp = T_leg @ inv(r.grasp.T_tcp_part)  # type: ignore[union-attr]
        a = T_tcp[:3, 2]
        goal = base_pose_for(T_tcp[:3, 3], a, PLACE_REACH)
        rise = PRE_LIFT
        if self.reach_top is not None:  # a hole high up: as high as the level hand reaches
            rise = min(PRE_LIFT, self.reach_top - float(T_tcp[2, 3]))
            if rise < MIN_LIFT - 1e-6:
                raise SkillFailure(
                    f"place: {r.name}'s level hand would hold {self.part} "
                    f"{(MIN_LIFT - rise) * 1000:.0f} mm higher than it reaches "
                    f"({self.reach_top:.3f} m) to start over its hole"
                )
        lift = trans(0, 0, rise)

        def insert(w: World) -> TcpMove:
            return TcpMove(
                r,
                IkTarget(T_tcp[:3, 3], a, T_tcp[:3, 0], roll_symmetric=False, roll_weight=1.0),
                speed=0.05,
                name="insert",
                pos_tol=0.001,
            )

        def insert_fine(w: World) -> TcpMove:
            # Closed loop: shift the commanded TCP by the measured error of the bar's end.
            err = self.bar.point(T_leg, 0.0) - self.bar.point(w.part_pose(self.part), 0.0)
            if np.linalg.norm(err) > 0.03:
                raise SkillFailure(
                    f"place: bar end {np.linalg.norm(err) * 1000:.0f} mm from the hole"
                )
            T_cmd = r.fk(r.q_cmd)
            return TcpMove(
                r,
                IkTarget(
                    T_cmd[:3, 3] + err, a, T_tcp[:3, 0], roll_symmetric=False, roll_weight=1.0
                ),
                speed=0.02,
                name="insert_fine",
                pos_tol=0.0005,
            )

        def check(w: World) -> JointMove:
            T_now = w.part_pose(self.part)
            T_hole = w.part_pose(self.base_part) @ self.target_in_base  # where it really is
            err = self.bar.point(T_hole, 0.0) - self.bar.point(T_now, 0.0)
            lat = np.linalg.norm(err - T_leg[:3, 0] * float(np.dot(err, T_leg[:3, 0])))
            if lat > self.capture:
                raise SkillFailure(f"place: screw tip {lat * 1000:.1f} mm off the hole")
            if self.engage is not None:
                r.hold_as_is()  # the grasp and the press fit agree on where the part is
                self.engage(w)
            else:
                w.threads[self.part] = ThreadState.engage(
                    w, self.part, self.base_part, self.target_in_base, self.bar
                )
            return JointMove(r, r.q_cmd.copy(), arm_mask(), name="engaged")

        pre = IkTarget(
            (lift @ T_tcp)[:3, 3], a, T_tcp[:3, 0], roll_symmetric=False, roll_weight=1.0
        )

        def raise_bar(w: World) -> TcpMove:
            # Over a part higher than the bar's lower end: up to the pre-place height before
            # driving in (the TCP the place reach ahead of the base, as it will be).
            x, y, yaw = r.base_pose()
            fwd = np.array([math.cos(yaw), math.sin(yaw), 0.0])
            p = np.array([x, y, 0.0]) + fwd * PLACE_REACH
            p[2] = float(pre.position[2])
            T = r.tcp_pose()
            return TcpMove(
                r,
                IkTarget(p, fwd, T[:3, 0], roll_symmetric=False, roll_weight=1.0),
                speed=0.2,
                name="raise",
            )

        low_end = float(self.bar.point(world.part_pose(self.part), 0.0)[2])
        high = low_end < float(T_leg[2, 3]) + 0.02 and abs(float(T_leg[2, 0])) > 0.99
        return [
            *([("raise", raise_bar)] if high else []),
            *nav_phases(r, goal),
            ("pre_place", move_to(r, pre, speed=0.9, name="pre_place")),
            ("insert", insert),
            ("insert_fine", insert_fine),
            ("insert_fine2", insert_fine),
            ("engage", check),
            ("release", lambda w: Release(r)),
            ("back_off", lambda w: back_off(r)),
            tuck_phase(r),
        ]


class PlaceJoins(Skill):
    """Bring a held part to its blueprint pose relative to the base part, through one or
    several joined holes at once: carried to stand off the holes along their common axis,
    corrected in closed loop on the measured hole pairs, lowered until they meet; every
    pair must be within `capture` laterally and `seat` along the axis, then the part rests
    on its holes (`JoinState`) and is let go. With `short` > 0 it is lowered only until its
    dowels are that far into their holes' mouths (a press-fit pushes them home)."""

    name = "place"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        pairs: tuple[HolePair, ...],
        approach_hint: np.ndarray | None = None,
        stand_off: float = 0.03,
        capture: float = 0.003,
        seat: float = 0.004,
        short: float = 0.0,
    ) -> None:
        super().__init__([robot])
        if not pairs:
            raise SkillFailure(f"place: no joined holes given for {part}")
        self.robot, self.part, self.base_part = robot, part, base_part
        self.target_in_base = np.asarray(target_in_base, float)
        self.pairs, self.hint = pairs, approach_hint
        self.stand_off, self.capture, self.seat = stand_off, capture, seat
        self.short = short

    def axis_in_base(self) -> np.ndarray:
        """The holes' common direction into the base part (SkillFailure if they differ)."""
        d = common_axis(self.pairs)
        if d is None:
            raise SkillFailure(f"place: the holes {self.part} goes onto are not parallel")
        return d

    def goal(self, world: World) -> np.ndarray:
        return world.part_pose(self.base_part) @ self.target_in_base

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        if r.holding != self.part or r.grasp is None:
            raise SkillFailure(f"place: {r.name} does not hold {self.part}")
        T_base = world.part_pose(self.base_part)
        d = T_base[:3, :3] @ self.axis_in_base()  # world direction the part moves to engage
        T_goal = self.goal(world)
        T_tp = r.grasp.T_tcp_part

        def tcp_for(T_part: np.ndarray) -> np.ndarray:
            return T_part @ inv(T_tp)

        T_tcp = tcp_for(T_goal)
        # A level approach (an edge grasp) decides where the robot stands and reaches as
        # when carrying; a top-down one comes from where the robot is, at the place reach.
        level = abs(float(T_tcp[2, 2])) < 0.7
        if self.hint is not None:
            hint = np.asarray(self.hint, float)
        elif level:
            hint = T_tcp[:3, 2]
        else:
            hint = T_tcp[:3, 3] - np.array([*r.base_pose()[:2], 0.0])
        hint = np.array([hint[0], hint[1], 0.0])
        if np.linalg.norm(hint) < 1e-6:
            hint = np.array([1.0, 0.0, 0.0])
        goal = base_pose_for(T_tcp[:3, 3], hint, CARRY_REACH if level else PLACE_REACH)

        def target(T_part: np.ndarray) -> IkTarget:
            T = tcp_for(T_part)
            return IkTarget(T[:3, 3], T[:3, 2], T[:3, 0], roll_symmetric=False, roll_weight=1.0)

        def off(distance: float) -> np.ndarray:
            return trans(*(-d * distance)) @ T_goal

        def mean_error(w: World) -> np.ndarray:
            """World offset from where the part's holes are to their partners (mean)."""
            T_now, T_b = w.part_pose(self.part), w.part_pose(self.base_part)
            errs = [
                (T_b @ np.array([*p.on_base, 1.0]))[:3] - (T_now @ np.array([*p.on_part, 1.0]))[:3]
                for p in self.pairs
            ]
            return np.mean(errs, axis=0)

        def closed_loop(distance: float, name: str, limit: float = math.inf) -> PhaseFactory:
            """Closed loop: move by the held part's measured offset from `distance` short of
            its goal along the axis (SkillFailure when that is over `limit`)."""

            def make(w: World) -> TcpMove:
                err = mean_error(w) - d * distance
                if np.linalg.norm(err) > limit:
                    raise SkillFailure(
                        f"place: {self.part}'s holes {np.linalg.norm(err) * 1000:.0f} mm off"
                    )
                T_cmd = r.fk(r.q_cmd)
                t = target(off(distance))
                return TcpMove(
                    r,
                    IkTarget(
                        T_cmd[:3, 3] + err,
                        t.approach,
                        t.roll,
                        roll_symmetric=False,
                        roll_weight=1.0,
                    ),
                    speed=0.02,
                    name=name,
                    pos_tol=0.0005,
                )

            return make

        lower = closed_loop(self.short, "lower")

        def check(w: World) -> JointMove:
            holes_meet(w, self.part, self.base_part, self.pairs, self.capture, self.seat, "place")
            w.threads[self.part] = JoinState.rest(
                w, self.part, self.base_part, self.target_in_base, self.pairs
            )
            return JointMove(r, r.q_cmd.copy(), arm_mask(), name="engaged")

        return [
            *nav_phases(r, goal),
            (
                "pre_place",
                move_to(r, target(off(self.stand_off + 0.05)), speed=0.9, name="pre_place"),
            ),
            (
                "align",
                lambda w: TcpMove(
                    r, target(off(self.stand_off)), speed=0.05, name="align", pos_tol=0.001
                ),
            ),
            ("align_fine", closed_loop(self.stand_off, "align_fine", limit=0.03)),
            ("lower", lower),
            ("lower_fine", lower),
            ("engage", check),
            ("release", lambda w: Release(r)),
            ("back_off", lambda w: level_back_off(r) if level else back_off(r)),
            tuck_phase(r),
        ]


class PickUpEdge(Skill):
    """Take a panel standing in a rack by one of its upright side edges: the gripper comes
    in level, along the panel's plane, the pads across its thickness `depth` inside the edge
    (`edge` is the point of the edge to take, `inward` the direction into the panel, both in
    the part frame); then it lifts the panel straight out of the rack."""

    name = "pick_up"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        edge: tuple[float, float, float],
        inward: tuple[float, float, float],
        thickness: float,
        depth: float = 0.02,
        lift: float = 0.12,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part = robot, part
        self.edge, self.inward = np.asarray(edge, float), np.asarray(inward, float)
        self.thickness, self.depth, self.lift = thickness, depth, lift

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        grasp = EdgeGrasp.of(
            world.part_pose(self.part),
            self.edge,
            self.inward,
            self.depth,
            upright=f"pick_up: {self.part}",
        )
        goal = base_pose_for(grasp.point, grasp.approach, CARRY_REACH)
        at, pre, up = grasp.target(), grasp.target(back=0.08), grasp.target(up=self.lift)
        return [
            tuck_phase(r),
            *nav_phases(r, goal),
            ("open", lambda w: Fingers(r, self.thickness + 0.024)),
            ("pre_grasp", move_to(r, pre, speed=0.9, name="pre_grasp")),
            ("approach", lambda w: TcpMove(r, at, speed=0.08, name="approach")),
            ("close", lambda w: Fingers(r, self.thickness - 0.01, grasp=self.part)),
            ("lift", lambda w: TcpMove(r, up, speed=0.1, name="lift")),
        ]


class HandOffEdge(Skill):
    """The giver holds a panel level by one side edge; the taker comes face to face at the
    opposite edge (`edge`, `inward` in the part frame), takes it there, the giver lets go
    and backs off. The taker's grasp is corrected in closed loop on the edge's measured
    position."""

    name = "hand_off"

    def __init__(
        self,
        giver: SimRobot,
        taker: SimRobot,
        part: str,
        edge: tuple[float, float, float],
        inward: tuple[float, float, float],
        thickness: float,
    ) -> None:
        super().__init__([giver, taker])
        self.giver, self.taker, self.part = giver, taker, part
        self.edge, self.inward = np.asarray(edge, float), np.asarray(inward, float)
        self.thickness = thickness

    def grasp(self, world: World) -> EdgeGrasp:
        """The taker's grasp, as the world shows the panel now."""
        return EdgeGrasp.of(world.part_pose(self.part), self.edge, self.inward)

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        g, t = self.giver, self.taker
        if g.holding != self.part:
            raise SkillFailure(f"hand_off: {g.name} does not hold {self.part}")
        grasp = self.grasp(world)
        a = grasp.approach
        goal = base_pose_for(grasp.point, a, CARRY_REACH)
        pre, at = grasp.target(back=0.08), grasp.target()

        def fine(w: World) -> TcpMove:
            return _approach_fine(t, self.grasp(w).point, a, "edge")

        return [
            *nav_phases(t, goal, standoff=0.25),
            ("open", lambda w: Fingers(t, self.thickness + 0.024)),
            ("pre_grasp", move_to(t, pre, speed=0.9, name="pre_grasp")),
            ("approach", lambda w: TcpMove(t, at, speed=0.08, name="approach")),
            ("approach_fine", fine),
            ("close", lambda w: _Swap(t, self.part, self.thickness - 0.01)),
            ("giver_release", lambda w: Release(g)),
            ("giver_back_off", lambda w: back_off(g)),
        ]
