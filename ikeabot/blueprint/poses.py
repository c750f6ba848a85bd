"""poses.json: every part's pose in the assembly frame, every join, the score.

Part names are the blueprint's ABPL object names (`table_top`, `leg[0]`), and each end of a
join names the ABPL spot it is (`table_top.hole[2]`, `leg[0].end`): a step
`place(assembler, leg[3], table_top.hole[2])` puts leg[3] where the join at that hole puts
`b.part`, since parts of one type are interchangeable.
"""

from __future__ import annotations

import json

from ikeabot.blueprint.structure import PartSymbols, part_symbols, spot_path
from ikeabot.preplan.model import Assembly, HoleRef

DIGITS = 6


def _number(value: float) -> float:
    rounded = round(float(value), DIGITS)
    return 0.0 if rounded == 0 else rounded


def _hole(symbols: dict[str, PartSymbols], assembly: Assembly, ref: HoleRef) -> dict[str, object]:
    return {
        "part": ref.part,
        "hole": ref.hole,
        "end": ref.end,
        "spot": spot_path(symbols, assembly, ref),
    }


def poses_document(assembly: Assembly) -> dict[str, object]:
    """The JSON-ready content of poses.json (transforms row-major 4x4, meters)."""
    symbols = part_symbols(assembly)
    return {
        "kit": assembly.kit.path.name,
        "frame": assembly.frame,
        "parts": {
            placed.name: {
                "type": placed.type,
                "transform": [[_number(v) for v in row] for row in placed.transform],
            }
            for placed in assembly.parts
        },
        "joins": [
            {
                "a": _hole(symbols, assembly, join.a),
                "b": _hole(symbols, assembly, join.b),
                "fastener": join.fastener,
                "error": _number(join.error),
            }
            for join in assembly.joins
        ],
        "order": [mating.part for mating in assembly.matings],
        "score": _number(assembly.score),
    }


def poses_json(assembly: Assembly) -> str:
    """poses.json text: sorted keys and fixed rounding, so equal inputs give equal bytes."""
    return json.dumps(poses_document(assembly), sort_keys=True, indent=2) + "\n"
