"""Kit loading, the first phase of the robot back end: a kit file in, a checked `Kit` out."""

from __future__ import annotations

from ikeabot.kit.errors import KitError
from ikeabot.kit.loader import load_kit
from ikeabot.kit.model import Fastener, Hole, Kit, PartInstance, PartType, Shape

__all__ = ["Fastener", "Hole", "Kit", "KitError", "PartInstance", "PartType", "Shape", "load_kit"]
