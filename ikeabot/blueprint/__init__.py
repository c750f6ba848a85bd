"""The blueprint phase: an assembly in; poses.json, the ABPL blueprint and a picture out."""

from __future__ import annotations

from ikeabot.blueprint.cli import cli_main
from ikeabot.blueprint.generate import build_blueprint, generate_abpl, witness_recipe
from ikeabot.blueprint.poses import poses_document, poses_json

__all__ = [
    "build_blueprint",
    "cli_main",
    "generate_abpl",
    "poses_document",
    "poses_json",
    "witness_recipe",
]
