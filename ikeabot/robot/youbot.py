"""Our own KUKA youBot URDF, generated from the published dimensions table.

The numbers come from ``shared/facts/youbot.md``; the geometry is primitive boxes and
cylinders written here. The omnidirectional base is a chain prismatic x -> prismatic y ->
revolute yaw from a fixed, world-anchored dummy link, so pybullet and Pinocchio load the
same file with the same joint order and the base pose is simply (q[0], q[1], q[2]).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

DEG = math.pi / 180.0

#: Height of base_link above the floor (wheel centre -0.034 + radius 0.0475 ~ 0.08 m).
BASE_HEIGHT = 0.08
#: TCP: centre of the finger pads, in the palm frame (approach axis = +z).
TCP_IN_PALM = (0.004, 0.0, 0.071)
#: Finger pad: inner face at the finger joint origin, pad along +z of the palm.
FINGER_SIZE = (0.020, 0.010, 0.050)
FINGER_TRAVEL = 0.030
#: Width between the inner finger faces at q_finger = 0.
FINGER_GAP_CLOSED = 0.016
#: Tool dock on the base plate (base_link frame): reachable top-down by the arm.
TOOL_DOCK_XYZ = (0.02, 0.0, 0.10)


@dataclass(frozen=True)
class ArmJoint:
    name: str
    parent: str
    child: str
    xyz: tuple[float, float, float]
    rpy: tuple[float, float, float]
    axis: tuple[float, float, float]
    lower: float
    upper: float
    effort: float


@dataclass(frozen=True)
class LinkBody:
    """Mass and one primitive collision/visual box, in the link frame."""

    mass: float
    size: tuple[float, float, float]
    center: tuple[float, float, float]
    color: str = "0.95 0.55 0.1 1"


@dataclass(frozen=True)
class YoubotDims:
    """The published youBot numbers (lengths m, angles rad, masses kg, efforts N m)."""

    arm_mount_xyz: tuple[float, float, float] = (0.143, 0.0, 0.046)
    arm_joints: tuple[ArmJoint, ...] = (
        ArmJoint(
            "arm_joint_1",
            "arm_link_0",
            "arm_link_1",
            (0.024, 0, 0.096),
            (0, 0, 170 * DEG),
            (0, 0, -1),
            0.0,
            5.8992,
            9.5,
        ),
        ArmJoint(
            "arm_joint_2",
            "arm_link_1",
            "arm_link_2",
            (0.033, 0, 0.019),
            (0, -65 * DEG, 0),
            (0, 1, 0),
            0.0,
            2.7053,
            9.5,
        ),
        ArmJoint(
            "arm_joint_3",
            "arm_link_2",
            "arm_link_3",
            (0, 0, 0.155),
            (0, 146 * DEG, 0),
            (0, 1, 0),
            -5.1836,
            0.0,
            6.0,
        ),
        ArmJoint(
            "arm_joint_4",
            "arm_link_3",
            "arm_link_4",
            (0, 0, 0.135),
            (0, -102.5 * DEG, 0),
            (0, 1, 0),
            0.0,
            3.5779,
            2.0,
        ),
        ArmJoint(
            "arm_joint_5",
            "arm_link_4",
            "arm_link_5",
            (-0.002, 0, 0.130),
            (0, 0, 167.5 * DEG),
            (0, 0, -1),
            0.0,
            5.8469,
            1.0,
        ),
    )
    arm_velocity: float = math.pi / 2
    arm_bodies: tuple[LinkBody, ...] = (
        LinkBody(0.961, (0.16, 0.14, 0.09), (0.01, 0.0, 0.045)),
        LinkBody(1.390, (0.10, 0.10, 0.07), (0.015, 0.0, -0.01)),
        LinkBody(1.318, (0.06, 0.07, 0.20), (0.0, 0.0, 0.0775)),
        LinkBody(0.821, (0.05, 0.06, 0.17), (0.0, 0.0, 0.0675)),
        LinkBody(0.769, (0.05, 0.06, 0.12), (0.0, 0.0, 0.06)),
        LinkBody(0.687, (0.05, 0.05, 0.02), (0.0, 0.0, -0.01)),
    )
    base_size: tuple[float, float, float] = (0.570, 0.360, 0.100)
    base_mass: float = 22.0
    wheel_xyz: tuple[float, float, float] = (0.228, 0.158, -0.034)
    wheel_radius: float = 0.0475
    plate_xyz: tuple[float, float, float] = (-0.159, 0.0, 0.046)
    base_velocity: float = 0.8
    base_yaw_velocity: float = 1.5
    base_effort: float = 400.0
    palm: LinkBody = LinkBody(0.20, (0.04, 0.10, 0.046), (0.0, 0.0, 0.023), "0.2 0.2 0.2 1")
    finger_mass: float = 0.05
    finger_effort: float = 10.0
    finger_velocity: float = 0.1
    finger_l_xyz: tuple[float, float, float] = (0.004, 0.008, 0.046)
    finger_r_xyz: tuple[float, float, float] = (0.004, -0.008, 0.046)
    candle: tuple[float, ...] = field(default=(2.9496, 1.1345, -2.5482, 1.7890, 2.9234))


def _box_inertia(m: float, size: tuple[float, float, float]) -> tuple[float, float, float]:
    x, y, z = size
    return (m * (y * y + z * z) / 12.0, m * (x * x + z * z) / 12.0, m * (x * x + y * y) / 12.0)


def _v(t: tuple[float, ...]) -> str:
    return " ".join(f"{c:.6g}" for c in t)


def _inertial(
    m: float, size: tuple[float, float, float], center: tuple[float, float, float]
) -> str:
    ixx, iyy, izz = _box_inertia(m, size)
    return (
        f'    <inertial><origin xyz="{_v(center)}" rpy="0 0 0"/><mass value="{m:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/>'
        "</inertial>\n"
    )


def _box(
    size: tuple[float, float, float],
    center: tuple[float, float, float],
    color: str,
    collide: bool = True,
) -> str:
    geo = f'<geometry><box size="{_v(size)}"/></geometry>'
    out = (
        f'    <visual><origin xyz="{_v(center)}" rpy="0 0 0"/>{geo}'
        f'<material name="c"><color rgba="{color}"/></material></visual>\n'
    )
    if collide:
        out += f'    <collision><origin xyz="{_v(center)}" rpy="0 0 0"/>{geo}</collision>\n'
    return out


def _link(name: str, body: str) -> str:
    return f'  <link name="{name}">\n{body}  </link>\n'


def _tiny(name: str) -> str:
    """A massless-in-practice helper link (pybullet would give a bare link 1 kg)."""
    return _link(name, _inertial(0.001, (0.01, 0.01, 0.01), (0, 0, 0)))


def _joint(
    name: str,
    kind: str,
    parent: str,
    child: str,
    xyz: tuple[float, ...],
    rpy: tuple[float, ...] = (0, 0, 0),
    axis: tuple[float, ...] | None = None,
    limit: tuple[float, float, float, float] | None = None,
) -> str:
    out = (
        f'  <joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{_v(xyz)}" rpy="{_v(rpy)}"/>'
    )
    if axis is not None:
        out += f'<axis xyz="{_v(axis)}"/>'
    if limit is not None:
        lo, hi, eff, vel = limit
        out += f'<limit lower="{lo:.6g}" upper="{hi:.6g}" effort="{eff:.6g}" velocity="{vel:.6g}"/>'
    return out + "</joint>\n"


def youbot_urdf(dims: YoubotDims | None = None, name: str = "youbot") -> str:
    """URDF text of one youBot: planar base chain, 5-DOF arm, two fingers, TCP, tool dock."""
    d = dims or YoubotDims()
    parts: list[str] = [f'<?xml version="1.0"?>\n<robot name="{name}">\n']
    parts.append(_tiny("world_anchor"))
    parts.append(_link("base_x_link", _inertial(0.1, (0.05, 0.05, 0.05), (0, 0, 0))))
    parts.append(_link("base_y_link", _inertial(0.1, (0.05, 0.05, 0.05), (0, 0, 0))))
    big = 50.0
    parts.append(
        _joint(
            "base_x_joint",
            "prismatic",
            "world_anchor",
            "base_x_link",
            (0, 0, BASE_HEIGHT),
            axis=(1, 0, 0),
            limit=(-big, big, d.base_effort, d.base_velocity),
        )
    )
    parts.append(
        _joint(
            "base_y_joint",
            "prismatic",
            "base_x_link",
            "base_y_link",
            (0, 0, 0),
            axis=(0, 1, 0),
            limit=(-big, big, d.base_effort, d.base_velocity),
        )
    )
    parts.append(
        _joint(
            "base_yaw_joint",
            "revolute",
            "base_y_link",
            "base_link",
            (0, 0, 0),
            axis=(0, 0, 1),
            limit=(-1000.0, 1000.0, d.base_effort, d.base_yaw_velocity),
        )
    )
    body = _inertial(d.base_mass, d.base_size, (0, 0, 0))
    body += _box(d.base_size, (0, 0, 0), "0.15 0.15 0.15 1")
    wx, wy, wz = d.wheel_xyz
    for sx in (1, -1):
        for sy in (1, -1):
            body += (
                f'    <visual><origin xyz="{_v((sx * wx, sy * wy, wz))}" rpy="1.5708 0 0"/>'
                f'<geometry><cylinder radius="{d.wheel_radius}" length="0.05"/></geometry>'
                '<material name="w"><color rgba="0.05 0.05 0.05 1"/></material></visual>\n'
            )
    parts.append(_link("base_link", body))
    plate = LinkBody(0.5, (0.20, 0.30, 0.01), (0, 0, 0.005), "0.6 0.6 0.6 1")
    parts.append(
        _link(
            "plate_link",
            _inertial(plate.mass, plate.size, plate.center)
            + _box(plate.size, plate.center, plate.color),
        )
    )
    parts.append(_joint("plate_joint", "fixed", "base_link", "plate_link", d.plate_xyz))
    parts.append(_tiny("tool_dock_link"))
    parts.append(_joint("tool_dock_joint", "fixed", "base_link", "tool_dock_link", TOOL_DOCK_XYZ))
    for i, b in enumerate(d.arm_bodies):
        parts.append(
            _link(
                f"arm_link_{i}",
                _inertial(b.mass, b.size, b.center) + _box(b.size, b.center, b.color),
            )
        )
    parts.append(_joint("arm_joint_0", "fixed", "base_link", "arm_link_0", d.arm_mount_xyz))
    for j in d.arm_joints:
        parts.append(
            _joint(
                j.name,
                "revolute",
                j.parent,
                j.child,
                j.xyz,
                j.rpy,
                j.axis,
                (j.lower, j.upper, j.effort, d.arm_velocity),
            )
        )
    p = d.palm
    parts.append(
        _link(
            "gripper_palm_link",
            _inertial(p.mass, p.size, p.center) + _box(p.size, p.center, p.color),
        )
    )
    parts.append(
        _joint("gripper_palm_joint", "fixed", "arm_link_5", "gripper_palm_link", (0, 0, 0))
    )
    # Pad box on the outward side of the finger frame: inner face on the joint origin.
    fc = (0.0, -FINGER_SIZE[1] / 2, FINGER_SIZE[2] / 2)
    for side, xyz, rpy in (
        ("l", d.finger_l_xyz, (0, 0, math.pi)),
        ("r", d.finger_r_xyz, (0, 0, 0)),
    ):
        parts.append(
            _link(
                f"gripper_finger_link_{side}",
                _inertial(d.finger_mass, FINGER_SIZE, fc) + _box(FINGER_SIZE, fc, "0.3 0.3 0.3 1"),
            )
        )
        parts.append(
            _joint(
                f"gripper_finger_joint_{side}",
                "prismatic",
                "gripper_palm_link",
                f"gripper_finger_link_{side}",
                xyz,
                rpy,
                (0, -1, 0),
                (0.0, FINGER_TRAVEL, d.finger_effort, d.finger_velocity),
            )
        )
    parts.append(_tiny("tcp_link"))
    parts.append(_joint("tcp_joint", "fixed", "gripper_palm_link", "tcp_link", TCP_IN_PALM))
    parts.append("</robot>\n")
    return "".join(parts)


#: Joint names in URDF (and pybullet / Pinocchio) order.
BASE_JOINTS = ("base_x_joint", "base_y_joint", "base_yaw_joint")
ARM_JOINTS = tuple(j.name for j in YoubotDims().arm_joints)
FINGER_JOINTS = ("gripper_finger_joint_l", "gripper_finger_joint_r")
ALL_JOINTS = BASE_JOINTS + ARM_JOINTS + FINGER_JOINTS


def finger_opening(q_finger: float) -> float:
    """Width between the finger pads for a finger joint value (both fingers alike)."""
    return FINGER_GAP_CLOSED + 2.0 * q_finger


def finger_for_opening(width: float) -> float:
    """Finger joint value that leaves ``width`` between the pads (clipped to travel)."""
    return min(max((width - FINGER_GAP_CLOSED) / 2.0, 0.0), FINGER_TRAVEL)
