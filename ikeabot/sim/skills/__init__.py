"""Skills as state machines: navigate, pick up (a bar, a panel by its edge), hand off, place
(a bar into its hole, any part onto several holes), screw, press-fit, flip."""

from __future__ import annotations

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.base import Chain, Skill, SkillFailure, SkillResult, SkillStatus, run_skills
from ikeabot.sim.skills.manipulation import LEG, HandOff, PickUp, PickUpEdge, Place, PlaceJoins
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
    "PickUpEdge",
    "Place",
    "PlaceJoins",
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
