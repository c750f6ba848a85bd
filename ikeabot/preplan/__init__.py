"""The geometric preplanner (paper, section IV): a kit in, the assembled configuration out."""

from __future__ import annotations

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
from ikeabot.preplan.search import preplan

__all__ = [
    "Assembly",
    "HoleRef",
    "Join",
    "Mating",
    "PlacedPart",
    "PreplanParams",
    "PreplanResult",
    "SearchStats",
    "preplan",
]
