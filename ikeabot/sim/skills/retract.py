"""Retract before driving: the base never drives while the hand is at a part it does not hold.

A skill that failed half-way (a back-off out of reach, an aborted place) can leave the hand
at or in a part; the next drive would then drag the part, or the whole assembly, along
(carried_top with 120 Hz physics: a re-plan's first drive pushed the table top 0.73 m).
`hand_near` finds such a part; `Retract` draws the hand back along its approach axis
(arm only, or with the base backing when the arm alone cannot) and folds an empty arm in,
then checks the hand is clear; if it cannot, the drive fails with a reason naming the part
instead of starting.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import pybullet as p

from ikeabot.kinematics.ik import ARM_DOFS, WHOLE_BODY_DOFS, IkOptions, IkTarget, solve_ik
from ikeabot.sim.robot import TUCK
from ikeabot.sim.skills.base import (
    JointMove,
    Phase,
    SkillFailure,
    TcpMove,
    arm_mask,
    arm_target,
)

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: The least distance (m) between the hand and a body it does not hold for a drive to start.
HAND_CLEARANCE = 0.02
#: How far (m) the hand is drawn back along its approach axis before the arm folds in.
RETRACT_DISTANCE = 0.08
#: Largest IK miss (position m, axis rad) a retreat may have (as `TcpMove`'s end check).
_REACH_TOL = (0.01, 0.05)


def hand_near(world: World, robot: SimRobot, margin: float = HAND_CLEARANCE) -> str | None:
    """The first part within `margin` of the robot's hand links, other than the part it
    holds; None when the hand is clear. (Static bodies are not asked about: a drive that
    meets one is stopped by it, it drags nothing along.)"""
    held = robot.holding
    bodies = [(n, pt.body) for n, pt in world.parts.items() if n != held]
    links = [robot.link_index[n] for n in robot.HAND_LINKS]
    for name, body in bodies:
        for link in links:
            if p.getClosestPoints(
                robot.body, body, margin, linkIndexA=link, physicsClientId=world.client
            ):
                return name
    return None


def retreat(robot: SimRobot, distance: float = RETRACT_DISTANCE, name: str = "retreat") -> TcpMove:
    """Draw the hand straight back along its approach axis, `distance` or, where that is out
    of reach, the most of it that is not (at least a third): with the arm alone when it
    reaches, else with the base backing too (a level hand near the reach limit). Raises
    SkillFailure when no such retreat is in reach."""
    T = robot.tcp_pose()
    worst = 0.0
    for frac in (1.0, 0.6, 0.35):
        for whole_body in (False, True):
            opts = IkOptions(
                dofs=WHOLE_BODY_DOFS if whole_body else ARM_DOFS,
                max_iter=300,
                joint_cost={0: 3.0, 1: 3.0, 2: 3.0},
            )
            target = IkTarget(T[:3, 3] - T[:3, 2] * distance * frac, T[:3, 2], T[:3, 0])
            res = solve_ik(robot.model, robot.q_cmd.copy(), target, opts)
            if res.position_error <= _REACH_TOL[0] and res.axis_error <= _REACH_TOL[1]:
                return TcpMove(robot, target, speed=0.15, whole_body=whole_body, name=name)
            worst = max(worst, res.position_error)
    raise SkillFailure(f"{name}: target out of reach (err {worst * 1000:.0f} mm)")


@dataclass
class Retract(Phase):
    """Clear the hand of `part` (found by `hand_near`): retreat, fold an empty arm in, check."""

    robot: SimRobot
    part: str
    margin: float = HAND_CLEARANCE
    name: str = "retract"
    timeout: float = 30.0

    def enter(self, world: World) -> None:
        try:
            first = retreat(self.robot)
        except SkillFailure as err:
            raise self._failure(str(err)) from None
        self.moves: list[Phase] = [first]
        if self.robot.holding is None:
            tuck = arm_target(self.robot, TUCK)
            self.moves.append(JointMove(self.robot, tuck, arm_mask(), speed=0.9, name="tuck"))
        self.k, self.t0 = 0, 0.0
        self._enter_move(world, 0.0)

    def _enter_move(self, world: World, t: float) -> None:
        try:
            self.moves[self.k].enter(world)
        except SkillFailure as err:
            raise self._failure(str(err)) from None
        self.t0 = t

    def _failure(self, why: str) -> SkillFailure:
        return SkillFailure(
            f"{self.robot.name}'s hand is at {self.part} and cannot be drawn back before "
            f"driving ({why})"
        )

    def update(self, world: World, t: float) -> bool:
        if not self.moves[self.k].update(world, t - self.t0):
            return False
        # Clear of every part after the retreat, before the arm folds in (and after).
        still = hand_near(world, self.robot, self.margin)
        if still is not None:
            raise self._failure(f"still within {self.margin * 1000:.0f} mm of {still}")
        self.k += 1
        if self.k < len(self.moves):
            self._enter_move(world, t)
            return False
        return True
