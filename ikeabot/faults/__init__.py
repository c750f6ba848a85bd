"""The fault model: what can go wrong in the cell, how often, and its seeded injection.

`parse_faults` reads a spec (`drop=0.1,jam=0.1,breakdown=assembler@120`) into a
`FaultSpec`; `FaultPlan` draws, reproducibly from a seed, which step attempts fail and how;
`Injector` makes those faults happen in the simulated world. See docs/faults.md.
"""

from __future__ import annotations

from ikeabot.faults.plan import FaultEvent, FaultPlan
from ikeabot.faults.spec import (
    DEFAULT_FAULTS,
    KINDS,
    Breakdown,
    FaultSpec,
    FaultSpecError,
    parse_faults,
)

__all__ = [
    "DEFAULT_FAULTS",
    "KINDS",
    "Breakdown",
    "FaultEvent",
    "FaultPlan",
    "FaultSpec",
    "FaultSpecError",
    "parse_faults",
]
