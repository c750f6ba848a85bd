"""Carry: two robots take a panel one arm cannot hold at opposite edges, carry it in step and
set it down onto its holes (the blueprint's team carry, kind `carry_place`).

The panel is carried as it ends up (its blueprint pose): lying flat (its thin axis
vertical) or standing (its thin axis horizontal, its holes in its lower edge). The robots
stand on either side of the line it travels along and grasp the middle of the two edges
across that line (a standing panel: its two upright side edges, at its centre's height),
pads closing across its thickness (the grippers' fixed constraints, as for any grasp). Lifted, each arm's share
of the weight is read off its grasp constraint and checked against the arm's payload (the
load is shared, not assumed). Both bases then make the same straight move at the same time
(the same min-jerk profile), so the panel is carried rigidly. Over its holes the placement is
closed loop, as `PlaceJoins` does for one robot: the measured panel pose is corrected to its
blueprint pose a stand-off above the holes (both hands move by the same rigid correction),
then lowered until every hole pair meets (`pair_errors` within the capture and seat
tolerances). The panel then rests on its holes (`JoinState`); with dowels the fit is made the
final attachment (`seat`), and both robots let go, back off and tuck.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.blueprint.lift import ARM_PAYLOAD, EDGE_DEPTH, GRAVITY, PAD_INSET
from ikeabot.kinematics.ik import ARM_DOFS, IkOptions, IkTarget, solve_ik
from ikeabot.kinematics.model import ARM_SLICE
from ikeabot.sim.joins import HolePair, common_axis
from ikeabot.sim.robot import TUCK
from ikeabot.sim.skills.base import (
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Release,
    SeqPhase,
    Skill,
    SkillFailure,
    TcpMove,
    Together,
    arm_mask,
    arm_target,
    move_to,
)
from ikeabot.sim.skills.engage import engage_on_holes
from ikeabot.sim.skills.grasp import UP, EdgeGrasp
from ikeabot.sim.skills.manipulation import CARRY_REACH, base_pose_for, nav_phases
from ikeabot.sim.skills.navigate import BaseMove
from ikeabot.sim.skills.push_home import CLEAR, pads_blocked, push_phases
from ikeabot.transforms import angle_between, inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: How high the panel is lifted off its stand before the robots drive (m; by default).
LIFT = 0.04
#: The bases' speed while carrying (m/s).
CARRY_SPEED = 0.3
#: Dynamic allowance on the payload while the share is read (the panel settles in the hands).
LOAD_MARGIN = 1.05


def edge_grasps(
    T_part: np.ndarray,
    half: Sequence[float],
    centre: Sequence[float],
    travel: np.ndarray,
    inset: float = PAD_INSET,
) -> tuple[EdgeGrasp, EdgeGrasp]:
    """The two grasps of a panel (box `half`, `centre` in its frame, world pose `T_part`) at
    the middles of its edges across the horizontal `travel` direction, pads across its
    thickness: a panel lying flat by two of its edges, a standing one (thin axis horizontal)
    by its two upright side edges at the height of its centre; SkillFailure when it does
    neither, or when a standing panel's side edges are not across the travel."""
    R = T_part[:3, :3]
    thin = int(np.argmin(half))
    tilt = abs(float(R[:, thin] @ UP))
    flat = tilt >= math.cos(math.radians(5.0))
    if not flat and tilt > math.sin(math.radians(5.0)):
        raise SkillFailure("carry: the panel neither lies flat nor stands upright")
    c = (T_part @ np.array([*centre, 1.0]))[:3]
    t = np.array([travel[0], travel[1], 0.0])
    t = t / np.linalg.norm(t) if np.linalg.norm(t) > 1e-6 else np.array([1.0, 0.0, 0.0])
    side = [k for k in range(3) if k != thin]
    if not flat:  # standing: its horizontal side, the edges upright
        side = [k for k in side if abs(float(R[:, k] @ UP)) < 0.5]
    # the panel axis most across the travel: its edges are taken
    k = max(side, key=lambda j: abs(float(np.cross(t, R[:, j]) @ UP)))
    across = float(np.cross(t, R[:, k]) @ UP)
    if not flat and abs(across) < math.cos(math.radians(30.0)) and np.linalg.norm(travel) > 0.05:
        raise SkillFailure("carry: a standing panel travels along its width, not across it")
    u = R[:, k] * (1.0 if across > 0 else -1.0)
    u[2] = 0.0
    u /= np.linalg.norm(u)
    # pads across the thickness: a flat panel's is vertical (the roll horizontal), a
    # standing one's horizontal (the roll vertical, as `PickUpEdge` takes a standing panel)
    roll = np.cross(UP, u) if flat else UP.copy()
    # a standing panel is taken `EDGE_DEPTH` in (as `PickUpEdge` does): the palm stays clear
    # of its edge, which would push it over on its stand
    reach = float(half[k]) - (inset if flat else min(inset, EDGE_DEPTH))
    return (
        EdgeGrasp(c - u * reach, u, roll, roll_weight=1.0),  # on the -u side, reaching +u
        EdgeGrasp(c + u * reach, -u, roll, roll_weight=1.0),
    )


def across_face(T_part: np.ndarray, half: Sequence[float], d: np.ndarray) -> bool:
    """Whether a standing panel (box `half` at `T_part`) goes onto level holes along its
    face's normal (a bookshelf's second side panel built on its back): carried by its
    upright side edges, it is set down beside them and moved straight onto them."""
    n = T_part[:3, :3][:, int(np.argmin(half))]
    return abs(float(n @ UP)) < math.sin(math.radians(5.0)) and abs(float(n @ d)) > math.cos(
        math.radians(5.0)
    )


def support(world: World, robot: SimRobot, part: str) -> np.ndarray:
    """The force (N, world frame) `robot` exerts on `part` now: through its grasp constraint
    and through its links' contacts (pads and palm). pybullet reports a constraint's force
    and a contact's normal as the reaction on the part's side, hence the sign."""
    force = np.zeros(3)
    if robot.grasp is not None and robot.grasp.part == part:
        force -= np.asarray(
            pb.getConstraintState(robot.grasp.cid, physicsClientId=world.client)[:3]
        )
    body = world.part_body(part)
    for c in pb.getContactPoints(robot.body, body, physicsClientId=world.client):
        force -= c[9] * np.asarray(c[7]) + c[10] * np.asarray(c[11]) + c[12] * np.asarray(c[13])
    return force


def wrist_torque(world: World, robot: SimRobot) -> float:
    """The torque (N m) the wrist pitch's motor (arm_joint_4) applies now."""
    j = robot.joint_index["arm_joint_4"]
    return float(pb.getJointState(robot.body, j, physicsClientId=world.client)[3])


@dataclass
class ShareLoad(Phase):
    """Hold still, then read the weight each arm holds up (the vertical part of its
    `support`, mean over `window` seconds). Two rigid grasps share a panel as their hands'
    heights decide (the arms sag under load): while one arm holds more than its payload, the
    hands are levelled, the heavier one lowered and the lighter one raised by `step`, up to
    `rounds` times; SkillFailure when a share stays over the payload."""

    robots: tuple[SimRobot, ...]
    part: str
    payload: float = ARM_PAYLOAD
    settle: float = 0.6
    window: float = 0.4
    step: float = 0.0015
    rounds: int = 10
    name: str = "share_load"
    timeout: float = 20.0
    loads: list[float] = field(default_factory=list)
    #: Each arm's wrist pitch (arm_joint_4) motor torque (N m), mean over the window.
    wrist: list[float] = field(default_factory=list)

    def enter(self, world: World) -> None:
        self._restart(0.0)
        self.round = 0

    def _restart(self, t: float) -> None:
        self.sums = [0.0] * len(self.robots)
        self.torques = [0.0] * len(self.robots)
        self.n = 0
        self.t0 = t

    def update(self, world: World, t: float) -> bool:
        if t - self.t0 < self.settle:
            return False
        for i, r in enumerate(self.robots):
            if r.grasp is None or r.grasp.part != self.part:
                raise SkillFailure(f"carry: {r.name} lost its grasp of {self.part}")
            self.sums[i] += float(support(world, r, self.part)[2])
            self.torques[i] += wrist_torque(world, r)
        self.n += 1
        if t - self.t0 < self.settle + self.window:
            return False
        self.loads[:] = [s / self.n / GRAVITY for s in self.sums]
        self.wrist[:] = [s / self.n for s in self.torques]
        over = [k for k, kg in enumerate(self.loads) if kg > self.payload * LOAD_MARGIN]
        if not over:
            return True
        fair = sum(self.loads) <= len(self.robots) * self.payload
        if not fair or self.round >= self.rounds:
            r, kg = self.robots[over[0]], self.loads[over[0]]
            raise SkillFailure(
                f"carry: {r.name} holds {kg:.2f} kg of {self.part}, more than the youBot "
                f"arm's {self.payload:g} kg payload"
            )
        heavy = int(np.argmax(self.loads))
        light = int(np.argmin(self.loads))
        for k, dz in ((heavy, -self.step), (light, self.step)):
            r = self.robots[k]
            T = r.fk(r.q_cmd)
            tgt = IkTarget(T[:3, 3] + UP * dz, T[:3, 2], T[:3, 0], roll_symmetric=False)
            res = solve_ik(r.model, r.q_cmd, tgt, IkOptions(dofs=ARM_DOFS, max_iter=100))
            if res.position_error > 0.001:
                raise SkillFailure(f"carry: {r.name} cannot level its hand")
            r.command(res.q)  # from where it is: a millimetre step, no other arm pose
        self.round += 1
        self._restart(t)
        return False


class CarryPlace(Skill):
    """Two robots carry `part` to its blueprint pose on `base_part` through `pairs` (see the
    module's docstring); `seat`: its joins are dowels, pushed home as it is set down."""

    name = "carry_place"
    #: Whether the part goes onto holes (`pairs`); a subclass that sets it down elsewhere
    #: (`ikeabot.sim.skills.stand.StandPlace`, on the floor) says no.
    needs_pairs = True

    def __init__(
        self,
        robots: tuple[SimRobot, SimRobot],
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        pairs: tuple[HolePair, ...],
        *,
        seat: bool = False,
        stand_off: float = 0.03,
        capture: float = 0.003,
        axial: float = 0.004,
        payload: float = ARM_PAYLOAD,
        lift: float = LIFT,
    ) -> None:
        super().__init__(robots)
        if not pairs and self.needs_pairs:
            raise SkillFailure(f"carry: no joined holes given for {part}")
        self.part, self.base_part = part, base_part
        self.target_in_base = np.asarray(target_in_base, float)
        self.pairs, self.seat = pairs, seat
        self.stand_off, self.capture, self.axial = stand_off, capture, axial
        self.lift = lift
        self.share = ShareLoad(tuple(robots), part, payload)

    def goal(self, world: World) -> np.ndarray:
        return self.frame(world) @ self.target_in_base

    def frame(self, world: World) -> np.ndarray:
        """The world pose of the frame the target is in: the base part's, where it is now."""
        return world.part_pose(self.base_part)

    def direction(self) -> np.ndarray:
        """The direction (in `frame`) the part moves the last `stand_off` to its target:
        its holes' common axis."""
        d_base = common_axis(self.pairs)
        if d_base is None:
            raise SkillFailure(f"carry: the holes {self.part} goes onto are not parallel")
        return d_base

    def set_down(self, world: World) -> None:
        """What makes the part stay at its target once let go: it rests on its holes."""
        engage_on_holes(world, self, "carry")

    #: How far short of its target along `direction` the part is let go (m).
    release_gap = 0.0

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        d_base = self.direction()
        T_base = self.frame(world)
        d = T_base[:3, :3] @ d_base  # world direction the panel moves to engage
        T_part = world.part_pose(self.part)
        level = float(d @ UP) > -math.cos(math.radians(5.0))
        if level and not across_face(T_part, world.parts[self.part].spec.half_extents, d):
            raise SkillFailure(
                f"carry: {self.part}'s holes go in neither straight down nor across its face"
            )
        T_goal = self.goal(world)
        spec = world.parts[self.part]
        half, centre = spec.spec.half_extents, spec.center_in_part
        travel = T_goal[:3, 3] - T_part[:3, 3]
        grasps = edge_grasps(T_part, half, centre, travel)
        robots = self._sides(grasps)
        thickness = 2 * float(min(half))
        above = trans(*(-d * self.stand_off)) @ T_goal

        def approach(r: SimRobot, g: EdgeGrasp) -> Phase:
            goal = base_pose_for(g.point, g.approach, CARRY_REACH)
            nav = [f for _, f in nav_phases(r, goal, ignore=(self.part,))]
            return SeqPhase(
                [
                    lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck"),
                    *nav,
                    lambda w: Fingers(r, thickness + 0.024),
                    # whole body: the pads' roll across the thickness puts the TCP a few
                    # millimetres to the side of the arm's plane; the base makes up for it
                    move_to(r, g.target(back=0.08), speed=0.9, name="pre_grasp", whole_body=True),
                    lambda w: TcpMove(r, g.target(), speed=0.06, whole_body=True, name="approach"),
                ],
                name="approach",
                timeout=120.0,
            )

        # The grasps close one after the other: once the first holds the panel, the second
        # takes its edge where it is now (the first's pads may have moved it a millimetre).
        local = [inv(T_part) @ np.array([*g.point, 1.0]) for g in grasps]
        # onto level holes, a finger on the leading face where a partner will be: let go
        # `CLEAR` short and push it home (`ikeabot.sim.skills.push_home`)
        blocked = level and pads_blocked(
            world, self.part, T_goal, local, grasps, d, float(min(half)), EDGE_DEPTH
        )
        home = CLEAR if blocked else self.release_gap

        def grasp(k: int) -> PhaseFactory:
            r, g = robots[k], grasps[k]

            seen: dict[str, np.ndarray] = {}

            def aim(fine: bool):
                def target(w: World) -> IkTarget:
                    if not fine:  # where the edge is as the hand comes to it
                        seen["point"] = (w.part_pose(self.part) @ local[k])[:3]
                    point = seen["point"]
                    if fine:  # closed loop: make up for the measured TCP's offset
                        point = point - r.tcp_pose()[:3, 3] + r.fk(r.q_cmd)[:3, 3]
                    return IkTarget(point, g.approach, g.roll, roll_weight=1.0)

                return target

            return lambda w: SeqPhase(
                [
                    lambda w: TcpMove(
                        r, aim(False), speed=0.03, whole_body=True, pos_tol=0.0005, name="aim"
                    ),
                    lambda w: TcpMove(
                        r, aim(True), speed=0.03, whole_body=True, pos_tol=0.0005, name="aim_fine"
                    ),
                    lambda w: Fingers(r, thickness - 0.012, grasp=self.part),
                ],
                name="grasp",
            )

        def both(make) -> PhaseFactory:
            return lambda w: Together([make(w, r) for r in robots])

        held: dict[str, np.ndarray] = {}  # each arm's joints as it took the panel

        def lift(w: World, r: SimRobot) -> Phase:
            held[r.name] = r.q_cmd.copy()
            T = r.fk(r.q_cmd)
            tgt = IkTarget(T[:3, 3] + UP * self.lift, T[:3, 2], T[:3, 0], roll_symmetric=False)
            return TcpMove(r, tgt, speed=0.05, name="lift")

        def drive(w: World, r: SimRobot) -> Phase:
            # the same base displacement for both: the panel's, from where it is to above
            # its holes (the hands keep their reach; no turn)
            T_now = w.part_pose(self.part)
            if angle_between(T_now[:3, :3], above[:3, :3]) > math.radians(10.0):
                raise SkillFailure(f"carry: {self.part} would have to turn on the way")
            delta = above[:3, 3] - T_now[:3, 3]
            x, y, yaw = (float(v) for v in r.q_cmd[:3])
            return BaseMove(r, (x + delta[0], y + delta[1], yaw), CARRY_SPEED, name="drive")

        def descend(w: World, r: SimRobot) -> Phase:
            # onto level holes (across its face): down to their height beside them first,
            # as the lift went up, before the rigid corrections. The arm's pose as it took
            # the panel (its hand as high within a centimetre) seeds the IK: from the lifted
            # pose it falls into a bent-arm minimum a centimetre short
            dz = float(above[2, 3] - w.part_pose(self.part)[2, 3])
            T = r.fk(r.q_cmd)
            tgt = IkTarget(T[:3, 3] + UP * dz, T[:3, 2], T[:3, 0], roll_symmetric=False)
            seed = r.q_cmd.copy()
            seed[ARM_SLICE] = held[r.name][ARM_SLICE]
            res = solve_ik(r.model, seed, tgt, IkOptions(dofs=ARM_DOFS, max_iter=200))
            if res.position_error > 0.002:
                raise SkillFailure(
                    f"carry: {r.name} cannot set {self.part} down to its holes' height "
                    f"(IK {res.position_error * 1000:.0f} mm short)"
                )
            return JointMove(r, res.q, arm_mask(), speed=0.3, name="descend")

        def goal_now(up: float):
            """The panel's blueprint pose `up` above its holes on the base part where the
            base part is now (it may have moved since the carry began)."""

            def at(w: World) -> np.ndarray:
                T_base_now = self.frame(w)
                d_now = T_base_now[:3, :3] @ d_base
                return trans(*(-d_now * up)) @ T_base_now @ self.target_in_base

            return at

        def correct(goal, name: str):
            """Both hands by the rigid correction taking the measured panel to `goal(w)`."""

            def make(w: World, r: SimRobot) -> Phase:
                to = goal(w)
                T_now = w.part_pose(self.part)
                if np.linalg.norm(to[:3, 3] - T_now[:3, 3]) > 0.1:
                    raise SkillFailure(f"carry: {self.part} is far off its holes")
                T_fix = to @ inv(T_now)
                T = T_fix @ r.fk(r.q_cmd)
                tgt = IkTarget(T[:3, 3], T[:3, 2], T[:3, 0], roll_symmetric=False, roll_weight=1.0)
                # whole body: a correction across the arm's plane (the pads' roll puts the TCP
                # beside it) is the base's; the arm alone left one hand 4 mm short sideways
                return TcpMove(r, tgt, speed=0.02, name=name, pos_tol=0.0005, whole_body=True)

            return make

        def engage(w: World) -> Phase:
            self.set_down(w)
            return Together([JointMove(r, r.q_cmd.copy(), arm_mask(), name="hold") for r in robots])

        def back_off(w: World, r: SimRobot) -> Phase:
            T = r.tcp_pose()
            tgt = IkTarget(T[:3, 3] - T[:3, 2] * 0.08, T[:3, 2], T[:3, 0])
            return TcpMove(r, tgt, speed=0.15, whole_body=True, name="back_off")

        def remaining(w: World) -> float:
            return float((goal_now(0.0)(w)[:3, 3] - w.part_pose(self.part)[:3, 3]) @ d)

        def push_home(w: World) -> Phase:
            half_thin = float(min(half))
            return Together(
                [
                    SeqPhase(
                        push_phases(r, self.part, local[k], grasps[k], d, half_thin, remaining),
                        name="push_home",
                    )
                    for k, r in enumerate(robots)
                ]
            )

        def clear_face(w: World, r: SimRobot) -> Phase:
            T = r.tcp_pose()
            tgt = IkTarget(T[:3, 3] - d * 0.03, T[:3, 2], T[:3, 0], roll_symmetric=False)
            return TcpMove(r, tgt, speed=0.1, whole_body=True, name="clear_face")

        release = ("release", lambda w: Together([Release(r, thickness + 0.016) for r in robots]))
        if blocked:
            finish = [
                release,
                ("back_off", both(back_off)),
                ("push_home", push_home),
                ("engage", engage),
                ("clear_face", both(clear_face)),
            ]
        else:
            finish = [("engage", engage), release, ("back_off", both(back_off))]

        return [
            ("approach", lambda w: Together([approach(r, g) for r, g in zip(robots, grasps)])),
            ("grasp", grasp(0)),
            ("grasp_second", grasp(1)),
            ("lift", both(lift)),
            ("share_load", lambda w: self.share),
            ("drive", both(drive)),
            *([("descend", both(descend))] if level else []),
            ("align", both(correct(goal_now(self.stand_off), "align"))),
            ("align_fine", both(correct(goal_now(self.stand_off), "align_fine"))),
            ("lower", both(correct(goal_now(home), "lower"))),
            ("lower_fine", both(correct(goal_now(home), "lower_fine"))),
            *finish,
            (
                "tuck",
                both(lambda w, r: JointMove(r, arm_target(r, TUCK), arm_mask(), speed=0.9)),
            ),
        ]

    def _sides(self, grasps: tuple[EdgeGrasp, EdgeGrasp]) -> tuple[SimRobot, SimRobot]:
        """The robots in the grasps' order: the pairing with the shorter total drive."""
        a, b = self.robots

        def dist(r: SimRobot, g: EdgeGrasp) -> float:
            x, y, _ = r.base_pose()
            return math.hypot(g.point[0] - x, g.point[1] - y)

        straight = dist(a, grasps[0]) + dist(b, grasps[1])
        crossed = dist(b, grasps[0]) + dist(a, grasps[1])
        return (a, b) if straight <= crossed else (b, a)

    @property
    def loads(self) -> list[float]:
        """Each arm's share of the weight (kg) as read off its grasp, once lifted."""
        return list(self.share.loads)

    @property
    def wrist_torques(self) -> list[float]:
        """Each arm's wrist pitch motor torque (N m) while its share was read."""
        return list(self.share.wrist)
