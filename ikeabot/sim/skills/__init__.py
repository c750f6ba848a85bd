"""Skills as state machines: navigate, pick up, hand off, place, screw, press-fit, flip."""

from __future__ import annotations

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.base import Chain, Skill, SkillFailure, SkillResult, SkillStatus, run_skills
from ikeabot.sim.skills.manipulation import LEG, HandOff, PickUp, Place
from ikeabot.sim.skills.navigate import Navigate
from ikeabot.sim.skills.press import DowelFit, PressFit
from ikeabot.sim.skills.screw import DockTool, Screw, ScrewIn, TakeTool
from ikeabot.sim.thread import ThreadState

__all__ = [
    "LEG",
    "BarGeometry",
    "Chain",
    "DockTool",
    "DowelFit",
    "HandOff",
    "Navigate",
    "PickUp",
    "Place",
    "PressFit",
    "Screw",
    "ScrewIn",
    "Skill",
    "SkillFailure",
    "SkillResult",
    "SkillStatus",
    "TakeTool",
    "ThreadState",
    "run_skills",
]
