"""Slide: one robot pushes a standing panel along the platform onto level dowels.

A panel built standing on a long edge whose holes go in level, along its length (a
bookshelf's shelf built on its back: dowels in both ends), cannot be lowered onto them, and
a carry by its two upright ends cannot seat it (one end is the joined one). It waits
standing on the platform in line with its holes (`ikeabot.demo.carry_stage`), its weight on
its lower edge. One robot takes its free (trailing) end level, pads across its thickness
(`ikeabot.sim.skills.grasp.EdgeGrasp`, as `PickUpEdge` takes a standing panel), and pushes it
along the platform: the base drives the panel to a stand-off short of the holes, the placement
is then closed loop as `CarryPlace` does (the measured panel pose corrected to its blueprint
pose a stand-off back along the holes' axis, then pushed home until every hole pair meets,
`pair_errors`). The dowels' fit is made the final attachment (`seat`), the hand lets go,
backs off and tucks, and the robot drives back out of the panel's line (`LEAVE`). The arm only pushes and keeps the panel upright: the platform bears it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.blueprint.lift import EDGE_DEPTH
from ikeabot.blueprint.sliding import UP, slide_axis
from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.joins import HolePair, common_axis
from ikeabot.sim.robot import TUCK
from ikeabot.sim.skills.base import (
    Fingers,
    JointMove,
    Phase,
    PhaseFactory,
    Release,
    Skill,
    SkillFailure,
    TcpMove,
    arm_mask,
    arm_target,
    move_to,
)
from ikeabot.sim.skills.engage import engage_on_holes
from ikeabot.sim.skills.grasp import EdgeGrasp
from ikeabot.sim.skills.manipulation import CARRY_REACH, base_pose_for, nav_phases
from ikeabot.sim.skills.navigate import BaseMove
from ikeabot.transforms import angle_between, inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: The base's speed while pushing the panel along the platform (m/s).
PUSH_SPEED = 0.15
#: How far short of its holes the push stops before the closed-loop placement (m).
PUSH_STAND_OFF = 0.03
#: Once it lets go, the robot drives this far straight back along the panel's line (m): a
#: robot 0.38 m wide cannot take the next panel's stance beside it (slid panels of a
#: bookshelf are 0.4 m apart) until it is a base length and a margin behind that stance.
LEAVE = 0.9


def trailing_grasp(
    T_part: np.ndarray, half, centre, d: np.ndarray, depth: float = EDGE_DEPTH
) -> EdgeGrasp:
    """The level grasp of a standing panel at the middle of its trailing end (the one away
    from the holes' direction `d`), `depth` in, coming in along `d`, pads across its
    thickness (SkillFailure when the panel cannot be slid along `d`)."""
    k, why = slide_axis(T_part[:3, :3], half, d)
    if why is not None:
        raise SkillFailure(f"slide: {why}")
    sign = 1.0 if float(T_part[:3, k] @ d) > 0 else -1.0
    edge = np.asarray(centre, float).copy()
    edge[k] -= sign * float(half[k])
    inward = np.zeros(3)
    inward[k] = sign
    g = EdgeGrasp.of(T_part, edge, inward, depth)
    return EdgeGrasp(g.point, g.approach, UP.copy(), roll_weight=1.0)


class SlidePlace(Skill):
    """`robot` pushes `part` along the platform to its blueprint pose on `base_part` through
    `pairs` (see the module's docstring); `seat`: the joins are dowels, pressed home."""

    name = "slide_place"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        pairs: tuple[HolePair, ...],
        *,
        seat: bool = False,
        stand_off: float = PUSH_STAND_OFF,
        capture: float = 0.003,
        axial: float = 0.004,
    ) -> None:
        super().__init__((robot,))
        if not pairs:
            raise SkillFailure(f"slide: no joined holes given for {part}")
        self.robot = robot
        self.part, self.base_part = part, base_part
        self.target_in_base = np.asarray(target_in_base, float)
        self.pairs, self.seat = pairs, seat
        self.stand_off, self.capture, self.axial = stand_off, capture, axial

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        d_base = common_axis(self.pairs)
        if d_base is None:
            raise SkillFailure(f"slide: the holes {self.part} goes onto are not parallel")
        T_part = world.part_pose(self.part)
        spec = world.parts[self.part]
        half, centre = spec.spec.half_extents, spec.center_in_part
        d = world.part_pose(self.base_part)[:3, :3] @ d_base
        g = trailing_grasp(T_part, half, centre, d)
        thickness = 2 * float(min(half))
        local = inv(T_part) @ np.array([*g.point, 1.0])

        def goal_now(back: float):
            """The panel's blueprint pose `back` short of its holes, where the base part is."""

            def at(w: World) -> np.ndarray:
                T_base = w.part_pose(self.base_part)
                d_now = T_base[:3, :3] @ d_base
                return trans(*(-d_now * back)) @ T_base @ self.target_in_base

            return at

        def aim(fine: bool):
            seen: dict[str, np.ndarray] = {}

            def target(w: World) -> IkTarget:
                if "point" not in seen or not fine:
                    seen["point"] = (w.part_pose(self.part) @ local)[:3]
                point = seen["point"]
                if fine:  # closed loop: make up for the measured TCP's offset
                    point = point - r.tcp_pose()[:3, 3] + r.fk(r.q_cmd)[:3, 3]
                return IkTarget(point, g.approach, g.roll, roll_weight=1.0)

            return target

        def push(w: World) -> Phase:
            # the base carries the hand, and the hand the panel, straight along the holes' axis
            T_now = w.part_pose(self.part)
            to = goal_now(self.stand_off)(w)
            if angle_between(T_now[:3, :3], to[:3, :3]) > math.radians(10.0):
                raise SkillFailure(f"slide: {self.part} would have to turn on the way")
            delta = to[:3, 3] - T_now[:3, 3]
            x, y, yaw = (float(v) for v in r.q_cmd[:3])
            return BaseMove(r, (x + delta[0], y + delta[1], yaw), PUSH_SPEED, name="push")

        def correct(goal, name: str, speed: float = 0.02):
            """The hand by the rigid correction taking the measured panel to `goal(w)`."""

            def make(w: World) -> Phase:
                to = goal(w)
                T_now = w.part_pose(self.part)
                if np.linalg.norm(to[:3, 3] - T_now[:3, 3]) > 0.1:
                    raise SkillFailure(f"slide: {self.part} is far off its holes")
                T = to @ inv(T_now) @ r.fk(r.q_cmd)
                tgt = IkTarget(T[:3, 3], T[:3, 2], T[:3, 0], roll_symmetric=False, roll_weight=1.0)
                return TcpMove(r, tgt, speed=speed, name=name, pos_tol=0.0005, whole_body=True)

            return make

        def engage(w: World) -> Phase:
            engage_on_holes(w, self, "slide")
            return JointMove(r, r.q_cmd.copy(), arm_mask(), name="hold")

        def leave(w: World) -> Phase:
            x, y, yaw = (float(v) for v in r.q_cmd[:3])
            return BaseMove(r, (x - d[0] * LEAVE, y - d[1] * LEAVE, yaw), 0.5, name="leave")

        def back_off(w: World) -> Phase:
            T = r.tcp_pose()
            tgt = IkTarget(T[:3, 3] - T[:3, 2] * 0.08, T[:3, 2], T[:3, 0])
            return TcpMove(r, tgt, speed=0.15, whole_body=True, name="back_off")

        return [
            ("tuck", lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), name="tuck")),
            *nav_phases(r, base_pose_for(g.point, g.approach, CARRY_REACH), ignore=(self.part,)),
            ("open", lambda w: Fingers(r, thickness + 0.024)),
            (
                "pre_grasp",
                move_to(r, g.target(back=0.08), speed=0.9, name="pre_grasp", whole_body=True),
            ),
            (
                "approach",
                lambda w: TcpMove(r, g.target(), speed=0.06, whole_body=True, name="approach"),
            ),
            (
                "aim",
                lambda w: TcpMove(
                    r, aim(False), speed=0.03, whole_body=True, pos_tol=0.0005, name="aim"
                ),
            ),
            (
                "aim_fine",
                lambda w: TcpMove(
                    r, aim(True), speed=0.03, whole_body=True, pos_tol=0.0005, name="aim_fine"
                ),
            ),
            ("grasp", lambda w: Fingers(r, thickness - 0.012, grasp=self.part)),
            ("push", push),
            ("align", correct(goal_now(self.stand_off), "align")),
            ("align_fine", correct(goal_now(self.stand_off), "align_fine")),
            ("press", correct(goal_now(0.0), "press")),
            ("press_fine", correct(goal_now(0.0), "press_fine")),
            ("engage", engage),
            ("release", lambda w: Release(r, thickness + 0.016)),
            ("back_off", back_off),
            ("tuck_after", lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), speed=0.9)),
            ("leave", leave),
        ]
