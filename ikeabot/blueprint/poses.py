"""poses.json: every part's pose in the assembly frame, every join, the score."""

from __future__ import annotations

import json

from ikeabot.preplan.model import Assembly, HoleRef

DIGITS = 6


def _number(value: float) -> float:
    rounded = round(float(value), DIGITS)
    return 0.0 if rounded == 0 else rounded


def _hole(ref: HoleRef) -> dict[str, object]:
    return {"part": ref.part, "hole": ref.hole, "end": ref.end}


def poses_document(assembly: Assembly) -> dict[str, object]:
    """The JSON-ready content of poses.json (transforms row-major 4x4, meters)."""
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
                "a": _hole(join.a),
                "b": _hole(join.b),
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
