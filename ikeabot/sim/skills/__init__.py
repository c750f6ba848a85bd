"""Skills as state machines: navigate, pick up, hand off, place, screw, flip."""

from __future__ import annotations

from ikeabot.sim.skills.base import Skill, SkillFailure, SkillResult, SkillStatus, run_skills
from ikeabot.sim.skills.manipulation import LEG, BarGeometry, HandOff, PickUp, Place
from ikeabot.sim.skills.navigate import Navigate
from ikeabot.sim.skills.screw import Screw, ThreadState

__all__ = [
    "LEG",
    "BarGeometry",
    "HandOff",
    "Navigate",
    "PickUp",
    "Place",
    "Screw",
    "Skill",
    "SkillFailure",
    "SkillResult",
    "SkillStatus",
    "ThreadState",
    "run_skills",
]
