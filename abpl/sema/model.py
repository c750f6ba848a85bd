"""The checked model: types, instances with initial values, typed actions and goals.

This is what every later phase consumes; nothing here refers to lark or to PDDL.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from abpl.diagnostics import Span

BOOL = "bool"


@dataclass(eq=False)
class TypeInfo:
    """An object type. `Object` is the root; inline `object arm {..}` types are anonymous."""

    name: str
    parent: TypeInfo | None
    span: Span | None
    members: dict[str, MemberInfo] = field(default_factory=dict)
    anonymous: bool = False

    def all_members(self) -> dict[str, MemberInfo]:
        """Own and inherited members, the root's first (iterative: chains may be long)."""
        out: dict[str, MemberInfo] = {}
        for t in reversed([self, *self.ancestors()]):
            out.update(t.members)
        return out

    def member(self, name: str) -> MemberInfo | None:
        t: TypeInfo | None = self
        while t is not None:
            if name in t.members:
                return t.members[name]
            t = t.parent
        return None

    def is_subtype_of(self, other: TypeInfo) -> bool:
        t: TypeInfo | None = self
        while t is not None:
            if t is other:
                return True
            t = t.parent
        return False

    def ancestors(self) -> list[TypeInfo]:
        out, t = [], self.parent
        while t is not None:
            out.append(t)
            t = t.parent
        return out

    def __repr__(self) -> str:
        return f"TypeInfo({self.name})"


ValueType = Union[str, TypeInfo]  # BOOL or an object type


def type_name(vt: ValueType) -> str:
    return vt if isinstance(vt, str) else vt.name


@dataclass(eq=False)
class PropertyInfo:
    name: str
    owner: TypeInfo
    value_type: ValueType
    span: Span
    default_ast: object = None  # the declared default (an ast value), or None

    @property
    def is_bool(self) -> bool:
        return self.value_type == BOOL


@dataclass(eq=False)
class SubObjectInfo:
    name: str
    owner: TypeInfo
    type: TypeInfo
    span: Span
    inits: tuple = ()  # ast.Init, applied to every instance


@dataclass(eq=False)
class GroupInfo:
    name: str
    owner: TypeInfo | None  # None for a top-level group
    type: TypeInfo
    size: int
    span: Span
    inits: tuple = ()


MemberInfo = Union[PropertyInfo, SubObjectInfo, GroupInfo]


@dataclass(eq=False)
class Instance:
    """One concrete object: a top-level object, a sub-object or a group member."""

    path: str
    type: TypeInfo
    parent: Instance | None = None
    group: str | None = None  # the group this instance is a member of (its member name)
    index: int | None = None
    children: dict[str, Instance] = field(default_factory=dict)
    groups: dict[str, list[Instance]] = field(default_factory=dict)
    values: dict[str, InitialValue] = field(default_factory=dict)

    def __repr__(self) -> str:
        return f"<{self.path}>"


InitialValue = Union[bool, Instance, None]


# ---- terms: what a path denotes inside an action or goal ----


@dataclass(frozen=True)
class Var:
    """A parameter (or one member `name[i]` of a group parameter)."""

    name: str
    type: TypeInfo = field(compare=False)


@dataclass(frozen=True)
class Const:
    instance: Instance = field(compare=False)
    path: str = ""

    @property
    def type(self) -> TypeInfo:
        return self.instance.type


@dataclass(frozen=True)
class Sub:
    """The sub-object `name` of `base`."""

    base: ObjTerm
    name: str
    type: TypeInfo = field(compare=False)


@dataclass(frozen=True)
class Member:
    """Symbolic group member: `base.group[index]`, any member, distinct per index.

    `base` is None for a top-level group.
    """

    base: ObjTerm | None
    group: str
    index: int
    type: TypeInfo = field(compare=False)
    size: int = field(compare=False, default=0)

    def group_key(self) -> tuple:
        return (self.base, self.group)


ObjTerm = Union[Var, Const, Sub, Member]


def term_str(t: ObjTerm) -> str:
    if isinstance(t, Var):
        return t.name
    if isinstance(t, Const):
        return t.instance.path
    if isinstance(t, Sub):
        return f"{term_str(t.base)}.{t.name}"
    prefix = f"{term_str(t.base)}." if t.base is not None else ""
    return f"{prefix}{t.group}[{t.index}]"


# ---- typed values and conditions ----


@dataclass(frozen=True)
class ObjValue:
    term: ObjTerm

    @property
    def value_type(self) -> ValueType:
        return self.term.type


@dataclass(frozen=True)
class PropValue:
    """A fluent: property `prop` of the object `term`."""

    term: ObjTerm
    prop: PropertyInfo = field(compare=False)
    name: str = ""

    @property
    def value_type(self) -> ValueType:
        return self.prop.value_type


@dataclass(frozen=True)
class BoolConst:
    value: bool

    @property
    def value_type(self) -> ValueType:
        return BOOL


@dataclass(frozen=True)
class NoneConst:
    @property
    def value_type(self) -> ValueType | None:
        return None


TValue = Union[ObjValue, PropValue, BoolConst, NoneConst]


@dataclass(frozen=True)
class TCompare:
    left: TValue
    op: str  # "==" / "!="
    right: TValue
    span: Span = field(compare=False)


@dataclass(frozen=True)
class TNot:
    operand: TCond
    span: Span = field(compare=False)


@dataclass(frozen=True)
class TAnd:
    operands: tuple[TCond, ...]
    span: Span = field(compare=False)


@dataclass(frozen=True)
class TOr:
    operands: tuple[TCond, ...]
    span: Span = field(compare=False)


TCond = Union[TCompare, TNot, TAnd, TOr]


@dataclass(frozen=True)
class TAssign:
    target: PropValue
    value: TValue  # BoolConst, NoneConst or ObjValue
    span: Span = field(compare=False)


@dataclass(eq=False)
class ParamInfo:
    name: str
    type: TypeInfo
    count: int | None
    span: Span

    def vars(self) -> list[Var]:
        if self.count is None:
            return [Var(self.name, self.type)]
        return [Var(f"{self.name}[{i}]", self.type) for i in range(self.count)]


@dataclass(eq=False)
class ActionInfo:
    name: str
    params: list[ParamInfo]
    pre: list[TCond]
    post: list[TAssign]
    span: Span

    def param(self, name: str) -> ParamInfo | None:
        return next((p for p in self.params if p.name == name), None)


@dataclass(eq=False)
class GoalInfo:
    name: str
    params: list[ParamInfo]
    conds: list[TCond]
    span: Span


@dataclass(eq=False)
class Model:
    types: dict[str, TypeInfo]
    object_type: TypeInfo
    objects: dict[str, Instance]  # top-level objects
    groups: dict[str, list[Instance]]  # top-level groups
    group_infos: dict[str, GroupInfo]
    actions: dict[str, ActionInfo]
    goals: dict[str, GoalInfo]

    def all_instances(self) -> list[Instance]:
        """Every instance, in declaration order, parents before their parts."""
        out: list[Instance] = []

        def walk(inst: Instance) -> None:
            out.append(inst)
            for child in inst.children.values():
                walk(child)
            for members in inst.groups.values():
                for m in members:
                    walk(m)

        for name in self._top_order():
            if name in self.objects:
                walk(self.objects[name])
            else:
                for m in self.groups[name]:
                    walk(m)
        return out

    def _top_order(self) -> list[str]:
        return list(self.top_order)

    top_order: list[str] = field(default_factory=list)

    def instances_of(self, t: TypeInfo) -> list[Instance]:
        return [i for i in self.all_instances() if i.type.is_subtype_of(t)]

    def lookup(self, path: str) -> Instance | None:
        return self.by_path.get(path)

    by_path: dict[str, Instance] = field(default_factory=dict)
