"""The blueprint phase: an assembly in; poses.json, the ABPL blueprint and a picture out."""

from __future__ import annotations

from ikeabot.blueprint.cli import cli_main
from ikeabot.blueprint.generate import (
    Generated,
    build_blueprint,
    generate,
    generate_abpl,
    witness_recipe,
)
from ikeabot.blueprint.poses import poses_document, poses_json
from ikeabot.blueprint.robots import DEFAULT_ROBOTS, RobotDecl, parse_robots

__all__ = [
    "DEFAULT_ROBOTS",
    "Generated",
    "RobotDecl",
    "build_blueprint",
    "cli_main",
    "generate",
    "generate_abpl",
    "poses_document",
    "parse_robots",
    "poses_json",
    "witness_recipe",
]
