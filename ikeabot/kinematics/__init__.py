"""Kinematics of the youBot with Pinocchio: model, FK, Jacobians, DLS and whole-body IK."""

from __future__ import annotations

from ikeabot.kinematics.ik import (
    ARM_DOFS,
    WHOLE_BODY_DOFS,
    IkOptions,
    IkResult,
    IkTarget,
    solve_ik,
    solve_ik_multi,
    twist_to_qdot,
    whole_body_ik,
)
from ikeabot.kinematics.model import (
    ARM_SLICE,
    BASE_SLICE,
    FINGER_SLICE,
    TCP_FRAME,
    YoubotModel,
    all_frame_poses,
    frame_jacobian,
    frame_pose,
    joint_index,
)

__all__ = [
    "ARM_DOFS",
    "ARM_SLICE",
    "BASE_SLICE",
    "FINGER_SLICE",
    "TCP_FRAME",
    "WHOLE_BODY_DOFS",
    "IkOptions",
    "IkResult",
    "IkTarget",
    "YoubotModel",
    "all_frame_poses",
    "frame_jacobian",
    "frame_pose",
    "joint_index",
    "solve_ik",
    "solve_ik_multi",
    "twist_to_qdot",
    "whole_body_ik",
]
