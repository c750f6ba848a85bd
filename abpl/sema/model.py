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
    static: bool = False  # declared `static`: no action may assign it

    @property
    def is_bool(self) -> bool:
        return self.value_type == BOOL


@dataclass(eq=False)
class RelationInfo:
    """A many-to-many relation: `relation road(City, City);` at the top level (owner None),
    or `relation above(Floor);` in a type, whose first argument is the owning object."""

    name: str
    owner: TypeInfo | None
    arg_types: tuple[TypeInfo, ...]  # every argument, the owner's first for a member relation
    span: Span
    static: bool = False  # declared `static`

    @property
    def label(self) -> str:
        return f"{self.owner.name}.{self.name}" if self.owner is not None else self.name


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


@dataclass(eq=False)
class NumberInfo:
    """`static number travel(Floor, Floor);`: a whole number per tuple of objects."""

    name: str
    arg_types: tuple[TypeInfo, ...]
    span: Span

    @property
    def label(self) -> str:
        return self.name


MemberInfo = Union[PropertyInfo, SubObjectInfo, GroupInfo, RelationInfo]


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

    def subtree(self) -> list[Instance]:
        """This instance and its parts (sub-objects and group members), parents first."""
        out: list[Instance] = []
        todo: list[Instance] = [self]
        while todo:  # depth first, children before group members, as declared
            inst = todo.pop()
            out.append(inst)
            below = list(inst.children.values()) + [m for ms in inst.groups.values() for m in ms]
            todo.extend(reversed(below))
        return out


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


@dataclass(frozen=True)
class Deref:
    """The object a reference property refers to, `e.to` in the effect `e.to.visited = True`
    (only in effect targets: the action needs `e.to` set, and affects that object)."""

    base: ObjTerm
    prop: PropertyInfo = field(compare=False)
    name: str = ""  # the property's name (equality by name and base)
    type: TypeInfo = field(compare=False, default=None)


ObjTerm = Union[Var, Const, Sub, Member, Deref]


def term_str(t: ObjTerm) -> str:
    if isinstance(t, Var):
        return t.name
    if isinstance(t, Const):
        return t.instance.path
    if isinstance(t, (Sub, Deref)):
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


@dataclass(frozen=True)
class RelValue:
    """A relation applied to objects, `road(a, b)`: a bool-valued fluent."""

    rel: RelationInfo = field(compare=False)
    args: tuple[ObjTerm, ...] = ()
    key: int = 0  # id(rel): equality and hashing by the relation's identity

    @property
    def value_type(self) -> ValueType:
        return BOOL


def rel_value(rel: RelationInfo, args: tuple[ObjTerm, ...]) -> RelValue:
    return RelValue(rel, tuple(args), id(rel))


TValue = Union[ObjValue, PropValue, BoolConst, NoneConst, RelValue]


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


@dataclass(frozen=True)
class TExists:
    """`exists x(T) { ... }`: some object `x` (a fresh variable) satisfies the conditions."""

    var: Var
    operand: TCond
    span: Span = field(compare=False)


TCond = Union[TCompare, TNot, TAnd, TOr, TExists]


@dataclass(frozen=True)
class TAssign:
    target: PropValue | RelValue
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
    cost: int = 1  # `cost N` in the declaration: what `abpl solve --optimal` minimises
    # `cost travel(a, b)`: the number read, and the parameters (by name) it is read for
    cost_number: tuple[NumberInfo, tuple[str, ...]] | None = None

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
    relations: dict[str, RelationInfo] = field(default_factory=dict)  # by label
    facts: set[tuple[int, tuple[str, ...]]] = field(default_factory=set)  # (id(rel), paths)
    distinguished: frozenset[str] = frozenset()  # member paths named in an init or a goal
    numbers: dict[str, NumberInfo] = field(default_factory=dict)
    number_values: dict[tuple[int, tuple[str, ...]], int] = field(default_factory=dict)

    def all_instances(self) -> list[Instance]:
        """Every instance, in declaration order, parents before their parts."""
        out: list[Instance] = []
        for name in self._top_order():
            tops = [self.objects[name]] if name in self.objects else self.groups[name]
            for inst in tops:
                out += inst.subtree()
        return out

    def all_groups(self) -> list[tuple[str, list[Instance]]]:
        """Every group by its path (`ball`, `robby.gripper`) with its members."""
        out = list(self.groups.items())
        for inst in self.all_instances():
            out += [(f"{inst.path}.{g}", ms) for g, ms in inst.groups.items()]
        return out

    def _top_order(self) -> list[str]:
        return list(self.top_order)

    top_order: list[str] = field(default_factory=list)

    def holds_initially(self, rel: RelationInfo, args: tuple[Instance, ...]) -> bool:
        return (id(rel), tuple(a.path for a in args)) in self.facts

    def static_relations(self) -> list[RelationInfo]:
        """Relations no action changes (declared `static` or inferred)."""
        changed = {
            id(e.target.rel)
            for a in self.actions.values()
            for e in a.post
            if isinstance(e.target, RelValue)
        }
        return [r for r in self.relations.values() if r.static or id(r) not in changed]

    def instances_of(self, t: TypeInfo) -> list[Instance]:
        return [i for i in self.all_instances() if i.type.is_subtype_of(t)]

    def lookup(self, path: str) -> Instance | None:
        return self.by_path.get(path)

    by_path: dict[str, Instance] = field(default_factory=dict)
