"""The robots a blueprint declares: names and standard-library robot types.

`--robots deliverer,assembler,assembler_2` names them; a bare name whose start says its job
(`deliver...`, `assembl...`) gets that type, any other is written `name:Type`.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from abpl.keywords import RESERVED

DELIVERY, ASSEMBLY = "DeliveryRobot", "AssemblyRobot"
ROBOT_TYPES = (DELIVERY, ASSEMBLY)
NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_]*$")
# ABPL's reserved words, and `robot`: the team action's robot parameter is called so.
UNAVAILABLE = RESERVED | {"robot"}


@dataclass(frozen=True)
class RobotDecl:
    """`object name(Type){}`: one robot of the blueprint."""

    name: str
    type: str


DEFAULT_ROBOTS = (RobotDecl("deliverer", DELIVERY), RobotDecl("assembler", ASSEMBLY))


def parse_robots(text: str) -> tuple[RobotDecl, ...]:
    """Robots from `name[:Type],...`; ValueError says what is wrong with the text."""
    robots: list[RobotDecl] = []
    for item in (part.strip() for part in text.split(",")):
        name, _, kind = (s.strip() for s in item.partition(":"))
        if not kind:
            if name.startswith("deliver"):
                kind = DELIVERY
            elif name.startswith("assembl"):
                kind = ASSEMBLY
            else:
                raise ValueError(
                    f"robot '{item}': give its type as {name or 'NAME'}:DeliveryRobot or "
                    f"{name or 'NAME'}:AssemblyRobot"
                )
        robots.append(RobotDecl(name, kind))
    return tuple(robots)


def robot_problem(robots: Sequence[RobotDecl], part_names: Iterable[str]) -> str | None:
    """Why `robots` cannot staff a blueprint of a kit with these part names, or None."""
    parts = set(part_names)
    seen: set[str] = set()
    for robot in robots:
        if not NAME.match(robot.name):
            return f"robot name '{robot.name}' is not an identifier"
        if robot.name in UNAVAILABLE:
            return f"'{robot.name}' cannot name a robot; choose another name"
        if robot.name in parts:
            return f"robot name '{robot.name}' is also a part of the kit; choose another name"
        if robot.name in seen:
            return f"two robots are called '{robot.name}'"
        if robot.type not in ROBOT_TYPES:
            return f"robot '{robot.name}': unknown type '{robot.type}' (DeliveryRobot or AssemblyRobot)"
        seen.add(robot.name)
    kinds = [robot.type for robot in robots]
    if DELIVERY not in kinds or ASSEMBLY not in kinds:
        return (
            "the robots need a DeliveryRobot (to fetch parts) and an AssemblyRobot (to place them)"
        )
    return None
