"""How a hand takes a part: a bar from above or from the side, a panel by one edge.

Each grasp is a frozen value computed once from the part's pose (where the TCP goes, the way
it comes in, the roll of the pads) with the IK targets on the way in; the bar grasps also give
their phases from the open fingers to the lift. Driving there and carrying off are the
skills' (`PickUp`, `PickUpAsItLies`, `PickUpEdge`, `HandOffEdge`, `PressJoins`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.skills.base import Fingers, PhaseFactory, SkillFailure, TcpMove, move_to
from ikeabot.transforms import frame_from_axes

if TYPE_CHECKING:
    from ikeabot.sim.bar import BarGeometry
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

UP = np.array([0.0, 0.0, 1.0])
DOWN = -UP
#: The fingers open this much wider than the part before a grasp, and close this much inside
#: it to hold it (m).
OPEN_WIDER, CLOSE_INSIDE = 0.024, 0.01
#: A side grasp: the hand starts SIDE_PRE (m) back from the bar, swings in SIDE_HIGH above
#: that and comes down to it in a straight line (a joint-space swing straight to it can knock
#: a standing bar over); the bar is lifted SIDE_LIFT off what it stands on.
SIDE_PRE, SIDE_HIGH, SIDE_LIFT = 0.06, 0.12, 0.06


def level_approach(
    robot: SimRobot, point: np.ndarray, approach: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """A level approach to `point`: the way in (`approach` levelled, or from the robot's
    base when None) as a unit vector, and the hand frame with that way in and UP."""
    a = approach
    if a is None:
        x, y, _ = robot.base_pose()
        a = point - np.array([x, y, point[2]])
    a = np.array([a[0], a[1], 0.0])
    a /= np.linalg.norm(a)
    return a, frame_from_axes(UP, a)


@dataclass(frozen=True)
class TopDownGrasp:
    """A bar lying down taken from above at a point of its axis, the pads across it."""

    point: np.ndarray  # the grasp point on the bar's axis (world)
    along: np.ndarray  # the bar's axis levelled (unit): the hand's roll
    top: float  # the bar's upper face there (world z)
    width: float

    @staticmethod
    def of(T_bar: np.ndarray, bar: BarGeometry, grasp_at: float) -> TopDownGrasp:
        """The grasp `grasp_at` along a bar (m from its hole end) lying at `T_bar`."""
        u = T_bar[:3, 0].copy()
        u[2] = 0.0
        u /= np.linalg.norm(u)
        g = bar.point(T_bar, grasp_at)
        return TopDownGrasp(g, u, g[2] + bar.width / 2, bar.width)

    def _over(self, z: float) -> IkTarget:
        return IkTarget(np.array([self.point[0], self.point[1], z]), DOWN, self.along)

    @property
    def pre(self) -> IkTarget:
        return self._over(self.top + 0.08)

    @property
    def at(self) -> IkTarget:
        return self._over(self.top - self.width / 2 + 0.008)

    @property
    def lift(self) -> IkTarget:
        return self._over(self.top + 0.15)

    def phases(self, robot: SimRobot, part: str) -> list[tuple[str, PhaseFactory]]:
        """Open, over the bar, down, close on it, lift it."""
        r = robot
        return [
            ("open", lambda w: Fingers(r, self.width + OPEN_WIDER)),
            ("pre_grasp", move_to(r, self.pre, speed=0.9, name="pre_grasp")),
            ("descend", lambda w: TcpMove(r, self.at, speed=0.12, name="descend")),
            ("close", lambda w: Fingers(r, self.width - CLOSE_INSIDE, grasp=part)),
            ("lift", lambda w: TcpMove(r, self.lift, speed=0.2, name="lift")),
        ]


@dataclass(frozen=True)
class SideGrasp:
    """A bar standing or leaning taken from the side: the hand level, approaching along
    `approach`, its pads round the bar's axis at `point` (`roll`: the axis across the
    approach)."""

    point: np.ndarray
    approach: np.ndarray
    roll: np.ndarray

    @property
    def at(self) -> IkTarget:
        return IkTarget(self.point, self.approach, self.roll)

    @property
    def pre(self) -> IkTarget:
        return IkTarget(self.point - self.approach * SIDE_PRE, self.approach, self.roll)

    @property
    def high(self) -> IkTarget:
        """Where the hand swings in to, above `pre`."""
        p = self.point - self.approach * SIDE_PRE + UP * SIDE_HIGH
        return IkTarget(p, self.approach, self.roll)

    def phases(
        self, robot: SimRobot, part: str, width: float, onto_axis: Callable[[World], TcpMove]
    ) -> list[tuple[str, PhaseFactory]]:
        """Open, swing in high, come down and in, onto the bar's axis (`onto_axis`: closed
        loop on where it is now), close on it, lift it."""
        r, a, roll = robot, self.approach, self.roll
        near = IkTarget(self.point - a * 0.03, a, roll)
        lift = IkTarget(self.point + UP * SIDE_LIFT, a, roll)
        return [
            ("open", lambda w: Fingers(r, width + OPEN_WIDER)),
            ("pre_grasp_high", move_to(r, self.high, speed=0.9, name="pre_grasp_high")),
            ("pre_grasp", lambda w: TcpMove(r, self.pre, speed=0.15, name="pre_grasp")),
            ("approach", lambda w: TcpMove(r, near, speed=0.12, name="approach")),
            ("approach_fine", onto_axis),
            ("close", lambda w: Fingers(r, width - CLOSE_INSIDE, grasp=part)),
            ("lift", lambda w: TcpMove(r, lift, speed=0.15, name="lift")),
        ]


@dataclass(frozen=True)
class EdgeGrasp:
    """A level hand's grasp of a panel by one edge: the TCP `point` (world), the `approach`
    into the panel (level), the pads' `roll` (vertical: across a standing panel) and how much
    the IK weighs it (`IkTarget.roll_weight`)."""

    point: np.ndarray
    approach: np.ndarray
    roll: np.ndarray = field(default_factory=lambda: UP)
    roll_weight: float = IkTarget.roll_weight

    @staticmethod
    def of(
        T_part: np.ndarray,
        edge: np.ndarray,
        inward: np.ndarray,
        depth: float = 0.0,
        upright: str | None = None,
    ) -> EdgeGrasp:
        """The grasp `depth` inside the edge point `edge`, coming in along `inward` (both in
        the part frame) levelled, the part at `T_part`. With `upright` (the skill and part, for
        the message) the edge must stand upright, `inward` level within 1 mrad (else a
        SkillFailure), and the hand comes in along the panel's plane as it stands."""
        a = T_part[:3, :3] @ inward
        if upright is not None:
            if abs(a[2]) > 1e-3:
                raise SkillFailure(f"{upright}'s edge is not upright")
            a = a / np.linalg.norm(a)
        else:
            a = np.array([a[0], a[1], 0.0]) / max(float(np.linalg.norm(a[:2])), 1e-9)
        return EdgeGrasp((T_part @ np.array([*edge, 1.0]))[:3] + a * depth, a)

    def target(self, back: float = 0.0, up: float = 0.0) -> IkTarget:
        """The TCP `back` (m) behind the grasp along the approach, `up` above it."""
        return IkTarget(
            self.point - self.approach * back + UP * up,
            self.approach,
            self.roll,
            roll_weight=self.roll_weight,
        )
