"""One youBot in a World: joint commands, state read-back, grasping and its Torq tool.

The robot moves only through joint motor commands (position control towards ``q_cmd``
with the published effort limits). A grasp constraint is created only when both finger pads
touch the part (``try_grasp``); releasing removes it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p

from ikeabot.kinematics.model import ARM_SLICE, BASE_SLICE, FINGER_SLICE, finger_mean, frame_pose
from ikeabot.robot.youbot import ALL_JOINTS, FINGER_TRAVEL, finger_for_opening
from ikeabot.transforms import inv, pq_to_pose, rot_axis

if TYPE_CHECKING:
    from ikeabot.sim.world import World

#: Arm pose for driving: folded upright over the base.
TUCK = (2.9496, 0.35, -2.2, 1.9, 2.9234)

#: Torq tool: handle half extents, mass, and the ring centre in the tool (= TCP) frame.
TOOL_HANDLE_HALF = (0.010, 0.012, 0.02)
TOOL_MASS = 0.15
TOOL_RING_CENTER = np.array([0.0, 0.0, 0.07])
TOOL_RING_RADIUS = 0.05


@dataclass(frozen=True)
class GraspInfo:
    part: str
    cid: int
    T_tcp_part: np.ndarray


#: Position gains of the motors (base, arm, fingers) at the reference physics rate: pybullet's
#: position motor removes this fraction of the position error per physics step.
MOTOR_GAINS = (0.4,) * 3 + (0.3,) * 5 + (0.2,) * 2
GAIN_TIMESTEP = 1.0 / 240.0


def motor_gains(timestep: float) -> list[float]:
    """Per-step position gains that remove the same error per second at ``timestep`` as
    `MOTOR_GAINS` do at `GAIN_TIMESTEP` (the same tracking at a coarser physics step)."""
    if abs(timestep - GAIN_TIMESTEP) < 1e-12:
        return list(MOTOR_GAINS)
    k = timestep / GAIN_TIMESTEP
    return [1.0 - (1.0 - g) ** k for g in MOTOR_GAINS]


class SimRobot:
    """A youBot body in a world; skills drive it by setting ``q_cmd``."""

    def __init__(
        self,
        world: World,
        name: str,
        body: int,
        base: tuple[float, float, float],
        effort_scale: float = 1.0,
    ) -> None:
        self.world = world
        self.name = name
        self.body = body
        self.model = world.kinematics
        self.data = self.model.new_data()
        cid = world.client
        self.joint_index: dict[str, int] = {}
        self.link_index: dict[str, int] = {}
        for j in range(p.getNumJoints(body, physicsClientId=cid)):
            info = p.getJointInfo(body, j, physicsClientId=cid)
            self.joint_index[info[1].decode()] = j
            self.link_index[info[12].decode()] = j
        self.joints = [self.joint_index[n] for n in ALL_JOINTS]
        self.tcp_link = self.link_index["tcp_link"]
        self.finger_links = (
            self.link_index["gripper_finger_link_l"],
            self.link_index["gripper_finger_link_r"],
        )
        self.dock_link = self.link_index["tool_dock_link"]
        d = self.model.dims
        efforts = (
            [d.base_effort] * 3
            + [j.effort * effort_scale for j in d.arm_joints]
            + [d.finger_effort] * 2
        )
        self.forces = np.array(efforts, float)
        self.vmax = np.array(
            [d.base_velocity, d.base_velocity, d.base_yaw_velocity]
            + [d.arm_velocity] * 5
            + [d.finger_velocity] * 2
        )
        q0 = self.model.neutral(base)
        q0[ARM_SLICE] = TUCK
        q0[FINGER_SLICE] = FINGER_TRAVEL
        for i, j in enumerate(self.joints):
            p.resetJointState(body, j, float(q0[i]), 0.0, physicsClientId=cid)
        self._read: tuple[list[float], list[float]] | None = None
        self._read_at = -1
        for j in range(p.getNumJoints(body, physicsClientId=cid)):
            p.changeDynamics(body, j, lateralFriction=1.0, physicsClientId=cid)
        self.q_cmd = q0.copy()
        self.qd_cmd = np.zeros_like(q0)
        self.gains = motor_gains(world.timestep)
        #: The targets last sent to the motors (pybullet keeps them until the next send).
        self._sent: tuple[list[float], list[float]] | None = None
        self.grasp: GraspInfo | None = None
        self.tool_body, self.tool_dock_cid = self._make_tool()
        self.tool_held = False

    # -- state ----------------------------------------------------------------------------
    def _joint_states(self) -> tuple[list[float], list[float]]:
        """Joint positions and velocities, read once per physics step (`World.physics_steps`:
        nothing else moves a robot's joints)."""
        if self._read_at != self.world.physics_steps or self._read is None:
            st = p.getJointStates(self.body, self.joints, physicsClientId=self.world.client)
            self._read = ([s[0] for s in st], [s[1] for s in st])
            self._read_at = self.world.physics_steps
        return self._read

    def q(self) -> np.ndarray:
        return np.array(self._joint_states()[0])

    def qd(self) -> np.ndarray:
        return np.array(self._joint_states()[1])

    def base_pose(self) -> tuple[float, float, float]:
        x, y, yaw = self._joint_states()[0][:3]
        return (x, y, math.atan2(math.sin(yaw), math.cos(yaw)))

    def link_pose(self, link: str | int) -> np.ndarray:
        """Measured world pose of a link frame (pybullet forward kinematics)."""
        li = link if isinstance(link, int) else self.link_index[link]
        st = p.getLinkState(
            self.body, li, computeForwardKinematics=True, physicsClientId=self.world.client
        )
        return pq_to_pose(st[4], st[5])

    def tcp_pose(self) -> np.ndarray:
        return self.link_pose(self.tcp_link)

    def fk(self, q: np.ndarray, frame: str = "tcp_link") -> np.ndarray:
        return frame_pose(self.model, self.data, q, frame)

    def finger_q(self) -> float:
        return finger_mean(self._joint_states()[0])

    # -- commands -------------------------------------------------------------------------
    def command(self, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Set the joint targets (fingers untouched unless given in q)."""
        self.q_cmd = self.model.clip(np.asarray(q, float))
        self.qd_cmd = np.zeros_like(self.q_cmd) if qd is None else np.asarray(qd, float)

    def command_fingers(self, q_finger: float) -> None:
        self.q_cmd[FINGER_SLICE] = min(max(q_finger, 0.0), FINGER_TRAVEL)
        self.qd_cmd[FINGER_SLICE] = 0.0

    def open_to(self, width: float) -> None:
        self.command_fingers(finger_for_opening(width))

    def hold_current(self) -> None:
        """Re-seat the arm/base targets at the measured configuration (keeps fingers)."""
        q = self.q()
        q[FINGER_SLICE] = self.q_cmd[FINGER_SLICE]
        self.command(q)

    def retime(self, timestep: float) -> None:
        """The world changed its physics step: gains for it, sent with the next command."""
        self.gains = motor_gains(timestep)
        self._sent = None

    def apply(self) -> None:
        """Send this period's motor commands (called by ``World.step``): only when they
        changed (the motors keep their targets), waking the robot if it slept."""
        q, qd = self.q_cmd.tolist(), self.qd_cmd.tolist()
        sent = self._sent
        if sent is not None and sent[0] == q and sent[1] == qd:  # 0.0 == -0.0, as np's ==
            return
        self._sent = (q, qd)
        self.world.wake(self.body)
        p.setJointMotorControlArray(
            self.body,
            self.joints,
            p.POSITION_CONTROL,
            targetPositions=q,
            targetVelocities=qd,
            forces=list(self.forces),
            positionGains=self.gains,
            velocityGains=[1.0] * 10,
            physicsClientId=self.world.client,
        )

    # -- grasping -------------------------------------------------------------------------
    #: The links inside the Torq tool's housing when the robot holds it.
    HAND_LINKS = (
        "arm_link_5",
        "gripper_palm_link",
        "gripper_finger_link_l",
        "gripper_finger_link_r",
        "tcp_link",
    )

    def hand_collides(self, body: int, enable: bool) -> None:
        """Let the hand pass through `body` or not: with the tool held, only its ring touches
        the part it turns (modelled by the thread), the gripper sits inside the housing."""
        for name in self.HAND_LINKS:
            p.setCollisionFilterPair(
                self.body,
                body,
                self.link_index[name],
                -1,
                int(enable),
                physicsClientId=self.world.client,
            )

    def finger_contacts(self, body: int) -> tuple[bool, bool]:
        w = self.world
        left = bool(
            p.getContactPoints(self.body, body, self.finger_links[0], -1, physicsClientId=w.client)
        )
        right = bool(
            p.getContactPoints(self.body, body, self.finger_links[1], -1, physicsClientId=w.client)
        )
        return left, right

    def try_grasp(self, part: str, max_force: float = 300.0) -> bool:
        """Create the grasp constraint if both finger pads touch ``part``."""
        if self.grasp is not None:
            return False
        body = self.world.part_body(part)
        if not all(self.finger_contacts(body)):
            return False
        T_tcp = self.tcp_pose()
        T_com = self.world.body_com_pose(body)
        rel = inv(T_tcp) @ T_com
        cid = self.world.create_fixed(
            "grasp", (self.body, self.tcp_link), (body, -1), rel, max_force, self.name, part
        )
        T_tcp_part = inv(T_tcp) @ self.world.part_pose(part)
        self.grasp = GraspInfo(part, cid, T_tcp_part)
        return True

    def hold_as_is(self) -> None:
        """Make the grasp hold its part where the part is in the hand now (the constraint's
        target moved onto the present relative pose). Called as a press fit or a thread
        takes a held part: a grasp carries a small lag (2.4 deg about a 16 g mesh leg's
        axis, measured), and two constraints that disagree on one light part turn the
        free body they share: the mesh_stool's seat yawed 20 deg in 0.15 s at 240 Hz."""
        g = self.grasp
        if g is None or g.part not in self.world.parts:
            return
        T_tcp = self.tcp_pose()
        body = self.world.part_body(g.part)
        self.world.move_fixed(g.cid, inv(T_tcp) @ self.world.body_com_pose(body))
        self.grasp = GraspInfo(g.part, g.cid, inv(T_tcp) @ self.world.part_pose(g.part))

    def release(self) -> str | None:
        if self.grasp is None:
            return None
        self.world.remove(self.grasp.cid)
        part = self.grasp.part
        self.grasp = None
        return part

    @property
    def holding(self) -> str | None:
        return None if self.grasp is None else self.grasp.part

    # -- Torq tool ------------------------------------------------------------------------
    def _make_tool(self) -> tuple[int, int]:
        w = self.world
        c = w.client
        cs = p.createCollisionShape(p.GEOM_BOX, halfExtents=TOOL_HANDLE_HALF, physicsClientId=c)
        ring_q = p.getQuaternionFromEuler([0, math.pi / 2, 0])
        vs = p.createVisualShapeArray(
            shapeTypes=[p.GEOM_BOX, p.GEOM_CYLINDER, p.GEOM_BOX],
            halfExtents=[TOOL_HANDLE_HALF, [0, 0, 0], [0.008, 0.008, 0.025]],
            radii=[0, TOOL_RING_RADIUS, 0],
            lengths=[0, 0.02, 0],
            rgbaColors=[[0.8, 0.6, 0.2, 1], [0.85, 0.7, 0.3, 0.6], [0.8, 0.6, 0.2, 1]],
            visualFramePositions=[[0, 0, 0], list(TOOL_RING_CENTER), [0, 0, 0.025]],
            visualFrameOrientations=[[0, 0, 0, 1], list(ring_q), [0, 0, 0, 1]],
            physicsClientId=c,
        )
        T_dock = self.link_pose(self.dock_link)
        T_dock_tool = np.eye(4)
        T_dock_tool[:3, :3] = rot_axis((1, 0, 0), math.pi)
        T_tool = T_dock @ T_dock_tool
        from ikeabot.transforms import pose_to_pq

        pos, quat = pose_to_pq(T_tool)
        tool = p.createMultiBody(TOOL_MASS, cs, vs, pos, quat, physicsClientId=c)
        w.allow_sleep(tool)
        # The tool touches only the fingers of its own robot (no parts, no other links).
        for j in range(-1, p.getNumJoints(self.body, physicsClientId=c)):
            if j not in self.finger_links:
                p.setCollisionFilterPair(self.body, tool, j, -1, 0, physicsClientId=c)
        for pt in w.parts.values():
            p.setCollisionFilterPair(pt.body, tool, -1, -1, 0, physicsClientId=c)
        for s in w.statics.values():
            p.setCollisionFilterPair(s, tool, -1, -1, 0, physicsClientId=c)
        cid = w.create_fixed(
            "dock",
            (self.body, self.dock_link),
            (tool, -1),
            T_dock_tool,
            200.0,
            self.name,
            f"{self.name}.torq",
        )
        return tool, cid

    def tool_pose(self) -> np.ndarray:
        return self.world.body_com_pose(self.tool_body)

    def ring_center(self) -> np.ndarray:
        return (self.tool_pose() @ np.append(TOOL_RING_CENTER, 1.0))[:3]

    def try_grasp_tool(self) -> bool:
        if self.grasp is not None or self.tool_held:
            return False
        if not all(self.finger_contacts(self.tool_body)):
            return False
        rel = inv(self.tcp_pose()) @ self.tool_pose()
        cid = self.world.create_fixed(
            "grasp",
            (self.body, self.tcp_link),
            (self.tool_body, -1),
            rel,
            200.0,
            self.name,
            f"{self.name}.torq",
        )
        self.world.remove(self.tool_dock_cid)
        self.tool_dock_cid = -1
        self.grasp = GraspInfo(f"{self.name}.torq", cid, rel)
        self.tool_held = True
        return True

    def dock_tool(self, tol: float = 0.01) -> bool:
        """Hand the tool back to the dock's magnets if it is close to its rest pose."""
        if not self.tool_held or self.grasp is None:
            return False
        T_dock = self.link_pose(self.dock_link)
        T_rel = inv(T_dock) @ self.tool_pose()
        if np.linalg.norm(T_rel[:3, 3]) > tol:
            return False
        T_dock_tool = np.eye(4)
        T_dock_tool[:3, :3] = rot_axis((1, 0, 0), math.pi)
        self.tool_dock_cid = self.world.create_fixed(
            "dock",
            (self.body, self.dock_link),
            (self.tool_body, -1),
            T_dock_tool,
            200.0,
            self.name,
            f"{self.name}.torq",
        )
        self.world.remove(self.grasp.cid)
        self.grasp = None
        self.tool_held = False
        return True

    def dock_pose_world(self) -> np.ndarray:
        T_dock_tool = np.eye(4)
        T_dock_tool[:3, :3] = rot_axis((1, 0, 0), math.pi)
        return self.link_pose(self.dock_link) @ T_dock_tool

    def arm_q(self) -> np.ndarray:
        return self.q()[ARM_SLICE]

    def base_q(self) -> np.ndarray:
        return self.q()[BASE_SLICE]


def add_robot(world: World, name: str, base: tuple[float, float, float]) -> SimRobot:
    """A youBot in `world` with its base at (x, y, yaw) and its Torq tool in the dock."""
    robot = SimRobot(world, name, world.load_robot_body(), base)
    world.register_robot(robot)
    return robot
