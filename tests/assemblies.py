"""Preplanned assemblies of the shipped kits, and their poses standing on the floor (the
blueprint-side tests of supports and jigs share them)."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import numpy as np

from ikeabot.blueprint.support import part_boxes
from ikeabot.kit import load_kit
from ikeabot.preplan import preplan
from ikeabot.transforms import trans

KITS = Path(__file__).resolve().parents[1] / "examples" / "kits"


def assembly(kit: str):
    """The preplanner's assembly of the shipped kit `kit`."""
    return assembly_of(KITS / kit / f"{kit}.yaml")


@cache
def assembly_of(path: Path):
    """The preplanner's assembly of the kit file `path` (once per file)."""
    result = preplan(load_kit(path))
    assert result.assembly is not None, result.failure
    return result.assembly


def on_the_floor(assembly, turn: np.ndarray = np.eye(4)) -> np.ndarray:
    """`turn` (the base part's frame turned), lowered so the lowest corner is on the floor."""
    low = min(float(b[:, 2].min()) for b in part_boxes(assembly, turn).values())
    return trans(0.0, 0.0, -low) @ turn
