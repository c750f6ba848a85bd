"""A small model of the ABPL a blueprint needs, and its text in `abpl fmt`'s layout.

Only what the generator emits is modelled: imports; types (with a parent) holding properties,
sub-objects and groups; objects and groups; actions with comparisons and bare-bool
preconditions and `=` effects; goals. The layout is that of examples/abpl/lack_assembly.abpl.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

INDENT = "  "


@dataclass(frozen=True)
class Property:
    kind: str  # bool | Object | a type name
    name: str
    default: str


@dataclass(frozen=True)
class ObjectDecl:
    """`object name(Type){}` when `type` is given, else an inline `object name { ... }`;
    `inits` are initial values (`hole[0].fits = leg_fit;`) in its body."""

    name: str
    type: str | None = None
    members: tuple[Member, ...] = ()
    inits: tuple[tuple[str, str], ...] = ()


@dataclass(frozen=True)
class GroupDecl:
    """`group name(Type)[count]{}`; `inits` are applied to every member."""

    name: str
    type: str
    count: int
    inits: tuple[tuple[str, str], ...] = ()


Member = Property | ObjectDecl | GroupDecl


@dataclass(frozen=True)
class TypeDecl:
    name: str
    members: tuple[Member, ...]
    parent: str | None = None


@dataclass(frozen=True)
class Param:
    """`name(Type)` binds one member; `name(Type)[n]` binds n distinct members."""

    name: str
    type: str
    count: int | None = None


@dataclass(frozen=True)
class Condition:
    """`left == right;`, `left != right;`, or a bare bool `left;` (op "")."""

    left: str
    right: str = ""
    op: Literal["==", "!=", ""] = "=="

    def text(self) -> str:
        return f"{self.left};" if not self.op else f"{self.left} {self.op} {self.right};"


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
    cost: int = 1  # written as `cost N` when not 1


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

    def action(self, name: str) -> Action:
        return next(action for action in self.actions if action.name == name)


def format_blueprint(blueprint: Blueprint) -> str:
    """ABPL text: two-space indent, empty bodies as `{}`; a blank line after the imports, the
    types and the objects, and between actions; the goals follow the last action."""
    lines = [f"// {line}" if line else "//" for line in blueprint.header]
    sections: list[list[str]] = [
        [f"import {name};" for name in blueprint.imports],
        [line for decl in blueprint.types for line in _type(decl)],
        [line for obj in blueprint.objects for line in _member(obj, 0)],
    ]
    sections.extend(_action(action) for action in blueprint.actions)
    goals = [line for goal in blueprint.goals for line in _goal(goal)]
    if blueprint.actions:
        sections[-1].extend(goals)
    else:
        sections.append(goals)
    for k, section in enumerate(s for s in sections if s):
        if k:
            lines.append("")
        lines.extend(section)
    return "\n".join(lines) + "\n"


def _type(decl: TypeDecl) -> list[str]:
    head = f"type {decl.name}" + (f" : {decl.parent}" if decl.parent else "")
    body = [line for member in decl.members for line in _member(member, 1)]
    if not body:
        return [f"{head} {{}}"]
    return [f"{head} {{", *body, "}"]


def _member(member: Member, depth: int) -> list[str]:
    pad = INDENT * depth
    if isinstance(member, Property):
        return [f"{pad}property({member.kind}) {member.name} = {member.default};"]
    if isinstance(member, GroupDecl):
        return _with_inits(f"{pad}group {member.name}({member.type})[{member.count}]", member, pad)
    if member.type is not None:
        return _with_inits(f"{pad}object {member.name}({member.type})", member, pad)
    body = [line for m in member.members for line in _member(m, depth + 1)]
    return [f"{pad}object {member.name} {{", *body, f"{pad}}}"]


def _with_inits(head: str, decl: ObjectDecl | GroupDecl, pad: str) -> list[str]:
    if not decl.inits:
        return [head + "{}"]
    body = [f"{pad}{INDENT}{path} = {value};" for path, value in decl.inits]
    return [head + " {", *body, f"{pad}}}"]


def _params(params: tuple[Param, ...]) -> str:
    return ", ".join(
        f"{p.name}({p.type})" + (f"[{p.count}]" if p.count is not None else "") for p in params
    )


def _action(action: Action) -> list[str]:
    cost = f" cost {action.cost}" if action.cost != 1 else ""
    lines = [f"action {action.name}({_params(action.params)}){cost} {{", f"{INDENT}pre {{"]
    lines.extend(f"{INDENT * 2}{c.text()}" for c in action.pre)
    lines.extend([f"{INDENT}}}", f"{INDENT}post {{"])
    lines.extend(f"{INDENT * 2}{a.target} = {a.value};" for a in action.post)
    lines.extend([f"{INDENT}}}", "}"])
    return lines


def _goal(goal: Goal) -> list[str]:
    lines = [f"goal {goal.name}({_params(goal.params)}) {{"]
    lines.extend(f"{INDENT}{c.text()}" for c in goal.conditions)
    lines.append("}")
    return lines
