"""The youBot robot description (URDF generated from the published dimensions)."""

from __future__ import annotations

from ikeabot.robot.youbot import (
    ALL_JOINTS,
    ARM_JOINTS,
    BASE_JOINTS,
    FINGER_JOINTS,
    YoubotDims,
    finger_for_opening,
    finger_opening,
    youbot_urdf,
)

__all__ = [
    "ALL_JOINTS",
    "ARM_JOINTS",
    "BASE_JOINTS",
    "FINGER_JOINTS",
    "YoubotDims",
    "finger_for_opening",
    "finger_opening",
    "youbot_urdf",
]
