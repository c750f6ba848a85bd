"""A small model of the ABPL a blueprint needs, and its text in the layout of Listing 2.

Only what the generator emits is modelled: types with properties, sub-objects and groups;
objects and groups; actions with `==` preconditions and `=` effects; goals.
"""

from __future__ import annotations

from dataclasses import dataclass

INDENT = "  "


@dataclass(frozen=True)
class Property:
    kind: str  # bool | Object | a type name
    name: str
    default: str


@dataclass(frozen=True)
class ObjectDecl:
    """`object name(Type){}` when `type` is given, else an inline `object name { ... }`."""

    name: str
    type: str | None = None
    members: tuple[Member, ...] = ()


@dataclass(frozen=True)
class GroupDecl:
    name: str
    type: str
    count: int


Member = Property | ObjectDecl | GroupDecl


@dataclass(frozen=True)
class TypeDecl:
    name: str
    members: tuple[Member, ...]


@dataclass(frozen=True)
class Param:
    """`name(Type)` binds one member; `name(Type)[n]` binds n distinct members."""

    name: str
    type: str
    count: int | None = None


@dataclass(frozen=True)
class Condition:
    left: str
    right: str


@dataclass(frozen=True)
class Assignment:
    target: str
    value: str


@dataclass(frozen=True)
class Action:
    name: str
    params: tuple[Param, ...]
    pre: tuple[Condition, ...]
    post: tuple[Assignment, ...]


@dataclass(frozen=True)
class Goal:
    name: str
    params: tuple[Param, ...]
    conditions: tuple[Condition, ...]


@dataclass(frozen=True)
class Blueprint:
    header: tuple[str, ...]  # comment lines, without the leading //
    imports: tuple[str, ...]
    types: tuple[TypeDecl, ...]
    objects: tuple[ObjectDecl | GroupDecl, ...]
    actions: tuple[Action, ...]
    goals: tuple[Goal, ...]


def format_blueprint(blueprint: Blueprint) -> str:
    """ABPL text: two-space indent, empty bodies as `{}`, a blank line between sections."""
    lines = [f"// {line}" if line else "//" for line in blueprint.header]
    sections: list[list[str]] = []
    if blueprint.imports:
        sections.append([f"import {name};" for name in blueprint.imports])
    declarations: list[str] = []
    for decl in blueprint.types:
        declarations.extend(_type(decl))
    for obj in blueprint.objects:
        declarations.extend(_member(obj, 0))
    sections.append(declarations)
    for action in blueprint.actions:
        sections.append(_action(action))
    for goal in blueprint.goals:
        sections.append(_goal(goal))
    for k, section in enumerate(s for s in sections if s):
        if k:
            lines.append("")
        lines.extend(section)
    return "\n".join(lines) + "\n"


def _type(decl: TypeDecl) -> list[str]:
    body = [line for member in decl.members for line in _member(member, 1)]
    if not body:
        return [f"type {decl.name} {{}}"]
    return [f"type {decl.name} {{", *body, "}"]


def _member(member: Member, depth: int) -> list[str]:
    pad = INDENT * depth
    if isinstance(member, Property):
        return [f"{pad}property({member.kind}) {member.name} = {member.default};"]
    if isinstance(member, GroupDecl):
        return [f"{pad}group {member.name}({member.type})[{member.count}]{{}}"]
    if member.type is not None:
        return [f"{pad}object {member.name}({member.type}){{}}"]
    body = [line for m in member.members for line in _member(m, depth + 1)]
    return [f"{pad}object {member.name} {{", *body, f"{pad}}}"]


def _params(params: tuple[Param, ...]) -> str:
    return ", ".join(
        f"{p.name}({p.type})" + (f"[{p.count}]" if p.count is not None else "") for p in params
    )


def _action(action: Action) -> list[str]:
    lines = [f"action {action.name}({_params(action.params)}) {{", f"{INDENT}pre {{"]
    lines.extend(f"{INDENT * 2}{c.left} == {c.right};" for c in action.pre)
    lines.extend([f"{INDENT}}}", f"{INDENT}post {{"])
    lines.extend(f"{INDENT * 2}{a.target} = {a.value};" for a in action.post)
    lines.extend([f"{INDENT}}}", "}"])
    return lines


def _goal(goal: Goal) -> list[str]:
    lines = [f"goal {goal.name}({_params(goal.params)}) {{"]
    lines.extend(f"{INDENT}{c.left} == {c.right};" for c in goal.conditions)
    lines.append("}")
    return lines
