"""The geometric preplanner (paper, section IV): a kit in, the assembled configuration out."""

from __future__ import annotations

from ikeabot.preplan.congruence import MergedType, PartClass
from ikeabot.preplan.model import (
    Assembly,
    HoleRef,
    Join,
    Mating,
    PlacedPart,
    PreplanParams,
    PreplanResult,
    SearchStats,
)
from ikeabot.preplan.planner import preplan

__all__ = [
    "Assembly",
    "HoleRef",
    "Join",
    "MergedType",
    "PartClass",
    "Mating",
    "PlacedPart",
    "PreplanParams",
    "PreplanResult",
    "SearchStats",
    "preplan",
]
