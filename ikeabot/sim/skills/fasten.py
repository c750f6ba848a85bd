"""Drive a panel's fasteners: wood screws through a pass-through hole, and cam bolts.

The model (the seat model of `ikeabot.sim.seat`, applied to a panel resting on its holes,
`JoinState`): the fastener is not a body; it is a travel ``s`` along its axis that the Torq
tool, its ring centred on the fastener's head and its axis along the fastener's, drives at
``pitch`` per turn. A wood screw first travels ``free`` (through the clearance hole of the
part its head is in, into the partner, until the head bears on the face); every further turn
draws the two parts together by ``pitch`` along the holes' axis (the resting joint becomes
a fit on that axis, moved each physics substep), until the panel is seated; after its last
fastener the joint becomes the final rigid attachment. A screw whose gap at the head is wider
than its bite into the partner does not catch (a failure). A cam bolt is modelled in one
stage: the bolt is taken to be in the partner already (turned in before the kit is
assembled, as a person does first) and the panel rests over it; the cam in the panel's face
draws the bolt's head, and with it the panel, home over half a turn (``draw`` at most).
The tool's ring axis is the TCP's x: for a fastener driven down (or up) the tool comes in
level, the ring round the head's axis; for one driven level it comes from above, the hand
turned so the ring's axis lies along the fastener's, or, where that does not reach (the ring
higher up), level with the wrist rolled a quarter turn, from a stance searched round the ring
(`ikeabot.sim.skills.fasten_pose`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal

import numpy as np

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.joins import JoinState
from ikeabot.sim.robot import TUCK
from ikeabot.sim.seat import SEATED_FORCE
from ikeabot.sim.skills.base import (
    Call,
    JointMove,
    Phase,
    PhaseFactory,
    Skill,
    SkillFailure,
    TcpMove,
    arm_mask,
    arm_target,
    ik_config,
)
from ikeabot.sim.skills.fasten_pose import (
    DOWN_REACH,
    LIFT,
    PRE,
    RING_STAND_OFF,
    SIDE_PRE,
    RingPose,
    choose_pose,
    level_drive,
    ring_target,
)

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

#: A wood screw's thread pitch (m per turn) and how far it goes into the partner (m).
SCREW_PITCH = 0.002
SCREW_BITE = 0.02
#: A cam lock's draw (m) over its half turn, and how far in from the panel's end face the
#: cam sits on the bolt's axis (m).
CAM_DRAW = 0.004
CAM_INSET = 0.024
#: The ring is taken as on the fastener when its centre is this close (m) to the axis.
RING_TOL = 0.006


@dataclass(frozen=True)
class Fastener:
    """One fastener of a panel's join: where the tool meets it and how it draws.

    ``head`` and ``axis`` (the direction it is driven in along) are in the frame of
    `head_part`; ``free`` is the travel (m) before it draws the parts together."""

    kind: Literal["screw", "cam"]
    part: str  # the panel resting on its holes (`JoinState`)
    head_part: str
    head: tuple[float, float, float]
    axis: tuple[float, float, float]
    free: float = 0.0

    def world_head(self, world: World) -> tuple[np.ndarray, np.ndarray]:
        """The head point and the drive axis in the world, as the parts lie now."""
        T = world.part_pose(self.head_part)
        p = (T @ np.array([*self.head, 1.0]))[:3]
        u = T[:3, :3] @ np.asarray(self.axis, float)
        return p, u / np.linalg.norm(u)

    def level(self, world: World) -> bool:
        """Whether the tool comes in level, its ring's axis vertical (a fastener driven up
        or down), rather than for one driven level (`fasten_pose`)."""
        return level_drive(self, world)


@dataclass
class Drive(Phase):
    """Turn the fastener with the tool's ring on it: it travels at `pitch` per turn; past
    its free travel it draws the panel home along the holes' axis (`JoinState`)."""

    robot: SimRobot
    fastener: Fastener
    state: JoinState
    pitch: float
    rate: float = 4.0 * math.pi
    name: str = "drive"
    timeout: float = 120.0

    def enter(self, world: World) -> None:
        self.s = 0.0
        self._seen = world.time
        self._drawing = False
        self._failure: str | None = None

        def turn(dt: float) -> bool:
            if world.time - self._seen > 3 * world.dt or self._failure is not None:
                return False  # the skill stopped driving the tool
            if self._done():
                return False
            self.s += self.pitch * self.rate * dt / (2 * math.pi)
            if self.s <= self.fastener.free:
                return True
            st = self.state
            if not self._drawing:
                gap = st.measured_depth(world)
                if self.fastener.kind == "screw" and gap > SCREW_BITE - 0.005:
                    self._failure = (
                        f"the screw into {st.part} does not catch: the gap at its head is "
                        f"{gap * 1000:.1f} mm"
                    )
                    return False
                if self.fastener.kind == "cam" and gap > CAM_DRAW:
                    self._failure = (
                        f"the cam of {st.part} does not catch its bolt: {gap * 1000:.1f} mm "
                        f"short, more than its {CAM_DRAW * 1000:.0f} mm draw"
                    )
                    return False
                st.begin_press(world, SEATED_FORCE)
                self._drawing = True
            st.depth = max(st.depth - self.pitch * self.rate * dt / (2 * math.pi), 0.0)
            world.move_fixed(st.cid, st._com_rel(world, st.depth))
            return True

        world.substep_hooks.append(turn)

    def _done(self) -> bool:
        return self.s > self.fastener.free and (self._drawing and self.state.depth <= 0.0)

    def update(self, world: World, t: float) -> bool:
        self._seen = world.time
        if self._failure is not None:
            raise SkillFailure(f"fasten: {self._failure}")
        return self._done()


class Fasten(Skill):
    """With the Torq tool in hand: drive each of a panel's fasteners in turn (ring on the
    head, turn it home), then fix the panel (the seat's rigid attachment)."""

    name = "screw"

    def __init__(
        self,
        robot: SimRobot,
        part: str,
        fasteners: tuple[Fastener, ...],
        rate: float = 4.0 * math.pi,
        reach: float = 0.48,
    ) -> None:
        super().__init__([robot])
        self.robot, self.part, self.fasteners = robot, part, fasteners
        self.rate, self.reach = rate, reach
        self._stances: tuple[tuple[float, float, float], ...] = ()  # chosen in `plan`

    def stances_ahead(self) -> dict[str, list[tuple[float, float, float]]]:
        """Where the base will still stand to drive a fastener (robot name -> stances): the
        one it drives to or works at now and the later ones; the executor keeps robots at
        rest off them (`ikeabot/demo/aside.py`)."""
        state = self.state
        if self.result is not None or not self._stances or state == "seat":
            return {}
        i = 0  # before the first drive (hands_off): all of them
        if state[-1:].isdigit():
            i = int(state.rsplit("_", 1)[1])
            if not state.startswith("navigate"):  # standing at stance i now: the later ones
                i += 1
        return {self.robot.name: list(self._stances[i:])} if i < len(self._stances) else {}

    def pose(self, world: World, f: Fastener) -> RingPose:
        """How the tool meets `f` and where the base stands for it (`choose_pose`)."""
        return choose_pose(world, self.robot, f, self.reach)

    def joins(self, world: World) -> JoinState:
        st = world.threads.get(self.part)
        if not isinstance(st, JoinState):
            raise SkillFailure(f"fasten: {self.part} is not resting on its holes")
        if st.fastened:
            raise SkillFailure(f"fasten: {self.part} is already fastened")
        return st

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        from ikeabot.sim.skills.manipulation import nav_phases

        r = self.robot
        if not r.tool_held:
            raise SkillFailure(f"fasten: {r.name} does not hold its Torq tool")
        st = self.joins(world)

        def hands_off(w: World) -> Call:
            # The ring goes round the head as round a Lack leg (ScrewIn): the hand holding the
            # tool passes the parts the head is in (the skill puts collisions back at its end).
            # Why: the tool's ring is no body (its one collision shape is the handle, touching
            # only its robot's fingers, `SimRobot._make_tool`); the hand would sit inside the
            # real tool's housing. Left colliding, the hand meets the face the head is in, or
            # the panel's edge, before the ring is on the head: every case of
            # tests/unit/sim/test_fasten.py then stops (ring_fine 90-98 mm short of its
            # target, or the ring 6.5 mm off the screw). This robot's hand only, these parts.
            names = {f.head_part for f in self.fasteners} | {self.part, st.base_part}
            bodies = {w.part_body(n) for n in names}
            for b in bodies:
                r.hand_collides(b, False)
            self.at_end(lambda w2: [r.hand_collides(b, True) for b in bodies])
            return Call(lambda w2: None, name="hands_off")

        phases: list[tuple[str, PhaseFactory]] = [("hands_off", hands_off)]
        stances = []
        for i, f in enumerate(self.fasteners):
            pose = self.pose(world, f)
            stances.append(pose.base)
            phases += [
                (f"{n}_{i}", nav) for n, nav in nav_phases(r, pose.base, ignore=(self.part,))
            ]
            phases += self._drive_phases(i, f, st, pose)
        phases.append(("seat", lambda w: Call(lambda w2: st.seat(w2), name="seat")))
        self._stances = tuple(tuple(float(v) for v in b) for b in stances)  # type: ignore[misc]
        return phases

    def _drive_phases(
        self, i: int, f: Fastener, st: JoinState, pose: RingPose
    ) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        pitch = SCREW_PITCH if f.kind == "screw" else 2 * CAM_DRAW
        # rolled, the TCP sits off the wrist's roll axis: the base makes up the offset

        def pre_config(w: World) -> np.ndarray:
            q = r.q_cmd.copy()
            if pose.arm_pre is not None:  # the rolled wrist's branch (`RingPose.arm_pre`)
                q[3:8] = pose.arm_pre
            return ik_config(r, target(w, pre, lift), q)

        def target(w: World, back: float, lift: float = 0.0) -> IkTarget:
            return ring_target(w, r, f, back, pose, lift)

        side = pose.how == "side"
        lift = LIFT if side else 0.0  # swung out above, then down (LIFT)
        pre = SIDE_PRE if side else PRE

        def ring_fine(w: World) -> TcpMove:
            tgt = target(w, 0.0)
            p, u = f.world_head(w)
            err = (p - u * RING_STAND_OFF) - r.ring_center()
            goal = IkTarget(
                r.fk(r.q_cmd)[:3, 3] + err,
                tgt.approach,
                tgt.roll,
                roll_symmetric=tgt.roll_symmetric,
                roll_weight=1.0,
            )
            return TcpMove(r, goal, speed=0.02, name="ring_fine", pos_tol=0.001)

        def drive(w: World) -> Drive:
            p, u = f.world_head(w)
            d = r.ring_center() - p
            off = float(np.linalg.norm(d - u * float(np.dot(d, u))))
            if off > RING_TOL:
                raise SkillFailure(f"fasten: Torq ring {off * 1000:.1f} mm off the fastener")
            return Drive(r, f, st, pitch, self.rate)

        def withdraw(w: World) -> TcpMove:
            # back the way the ring came in, to where it started from
            return TcpMove(r, target(w, pre), speed=0.15, name="withdraw")

        def lifted(name: str, up: float) -> tuple[str, PhaseFactory]:
            return (
                f"{name}_{i}",
                lambda w: TcpMove(r, target(w, pre, up), speed=0.05, name=name),
            )

        down = [lifted("ring_down", 0.0)] if lift else []
        up = [lifted("ring_up", lift)] if lift else []
        return [
            (
                f"ring_pre_{i}",
                lambda w: JointMove(
                    r, pre_config(w), arm_mask(), speed=0.3 if side else 0.6, name="ring_pre"
                ),
            ),
            *down,
            (
                f"ring_in_{i}",
                lambda w: TcpMove(r, target(w, 0.0), speed=0.12, name="ring_in"),
            ),
            (f"ring_fine_{i}", ring_fine),
            # the stretched, rolled arm sags a few mm under the tool: once more from there
            *([(f"ring_finer_{i}", ring_fine)] if side else []),
            (f"drive_{i}", drive),
            (f"withdraw_{i}", withdraw),
            *up,
            (
                f"tuck_{i}",
                lambda w: JointMove(r, arm_target(r, TUCK), arm_mask(), speed=1.0, name="tuck"),
            ),
        ]


__all__ = [
    "CAM_DRAW",
    "CAM_INSET",
    "DOWN_REACH",
    "RING_STAND_OFF",
    "SCREW_BITE",
    "SCREW_PITCH",
    "Drive",
    "Fasten",
    "Fastener",
]
