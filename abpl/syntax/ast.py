"""ABPL abstract syntax tree: frozen dataclasses, every node carrying its source span."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

from abpl.diagnostics.span import Span


@dataclass(frozen=True)
class Node:
    span: Span = field(compare=False, repr=False)


# ---- paths and values ----


@dataclass(frozen=True)
class Field(Node):
    name: str


@dataclass(frozen=True)
class Index(Node):
    index: int
    concrete: bool = False  # `leg[#2]`: that very member, also inside actions and goals

    def __str__(self) -> str:
        return f"[#{self.index}]" if self.concrete else f"[{self.index}]"


Selector = Union[Field, Index]


@dataclass(frozen=True)
class Path(Node):
    """`root(.name | [i])*`, e.g. `table_top.hole[1].attached_to`."""

    root: str
    selectors: tuple[Selector, ...] = ()

    def __str__(self) -> str:
        out = [self.root]
        for sel in self.selectors:
            out.append(f".{sel.name}" if isinstance(sel, Field) else str(sel))
        return "".join(out)

    @property
    def root_span(self) -> Span:
        return Span(
            self.span.file,
            self.span.line,
            self.span.column,
            self.span.line,
            self.span.column + len(self.root),
        )


@dataclass(frozen=True)
class BoolLit(Node):
    value: bool

    def __str__(self) -> str:
        return "True" if self.value else "False"


@dataclass(frozen=True)
class NoneLit(Node):
    def __str__(self) -> str:
        return "None"


@dataclass(frozen=True)
class Call(Node):
    """`road(a, b)`: a relation applied to objects; `f.above(g)` for a member relation."""

    target: Path
    args: tuple[Value, ...] = ()

    def __str__(self) -> str:
        return f"{self.target}({', '.join(str(a) for a in self.args)})"


Value = Union[Path, Call, BoolLit, NoneLit]


# ---- conditions ----


@dataclass(frozen=True)
class Compare(Node):
    left: Value
    op: str  # "==" or "!="
    right: Value


@dataclass(frozen=True)
class Truth(Node):
    """A bare value used as a condition: `p` means `p == True`."""

    value: Value


@dataclass(frozen=True)
class Not(Node):
    operand: Cond


@dataclass(frozen=True)
class And(Node):
    operands: tuple[Cond, ...]


@dataclass(frozen=True)
class Or(Node):
    operands: tuple[Cond, ...]


Cond = Union[Compare, Truth, Not, And, Or]


# ---- statements (pre/post/goal bodies) ----


@dataclass(frozen=True)
class Assign(Node):
    target: Path | Call
    value: Value


@dataclass(frozen=True)
class CondStmt(Node):
    cond: Cond


@dataclass(frozen=True)
class Quantified(Node):
    """`forall x(T) { ... }`, `exists x(T) { ... }` or `forall x in group { ... }`."""

    kind: str  # "forall" or "exists"
    var: str
    var_span: Span = field(compare=False, repr=False)
    type_name: str | None = None  # over every object of a type
    type_span: Span | None = field(default=None, compare=False, repr=False)
    group: Path | None = None  # over the members of a group
    body: tuple[Statement, ...] = ()


Statement = Union[Assign, CondStmt, Quantified]


# ---- declarations ----


@dataclass(frozen=True)
class Init(Node):
    """`path = value;` inside an object or group body: an initial value."""

    target: Path
    value: Value


@dataclass(frozen=True)
class PropertyDecl(Node):
    name: str
    type_name: str
    type_span: Span = field(compare=False, repr=False)
    default: Value | None = None
    static: bool = False


@dataclass(frozen=True)
class ObjectDecl(Node):
    """`object name(Type){ inits }` or, with `members`, an inline anonymous type."""

    name: str
    type_name: str | None
    type_span: Span | None = field(compare=False, repr=False)
    inits: tuple[Init, ...] = ()
    members: tuple[Member, ...] | None = None


@dataclass(frozen=True)
class GroupDecl(Node):
    name: str
    type_name: str
    type_span: Span = field(compare=False, repr=False)
    size: int
    size_span: Span = field(compare=False, repr=False)
    inits: tuple[Init, ...] = ()


@dataclass(frozen=True)
class RelationDecl(Node):
    """`relation road(City, City);` (top level) or `relation above(Floor);` in a type, whose
    first argument is then the object itself; `static` forbids effects on it."""

    name: str
    arg_types: tuple[str, ...]
    arg_spans: tuple[Span, ...] = field(compare=False, repr=False)
    static: bool = False


@dataclass(frozen=True)
class NumberDecl(Node):
    """`static number travel(Floor, Floor);`: a static whole number per tuple of objects,
    given in `init` blocks (`travel(f0, f1) = 6;`) and read by an action's `cost`."""

    name: str
    arg_types: tuple[str, ...]
    arg_spans: tuple[Span, ...] = field(compare=False, repr=False)


@dataclass(frozen=True)
class NumberFact(Node):
    """`travel(f0, f1) = 6;` in an `init` block."""

    call: Call
    value: int


@dataclass(frozen=True)
class Fact(Node):
    """`road(a, b);` in an `init` block: the relation holds initially."""

    call: Call


@dataclass(frozen=True)
class InitDecl(Node):
    """`init { facts; path = value; }`: initial facts and values, concrete global paths."""

    items: tuple[Init | Fact | NumberFact, ...] = ()


Member = Union[PropertyDecl, ObjectDecl, GroupDecl, RelationDecl]


@dataclass(frozen=True)
class TypeDecl(Node):
    name: str
    parent: str | None
    parent_span: Span | None = field(compare=False, repr=False)
    members: tuple[Member, ...] = ()


@dataclass(frozen=True)
class Param(Node):
    """`name(Type)`, or `name(Type)[N]` for N distinct objects."""

    name: str
    type_name: str
    type_span: Span = field(compare=False, repr=False)
    count: int | None = None
    count_span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class ActionDecl(Node):
    name: str
    params: tuple[Param, ...]
    pre: tuple[Statement, ...] = ()
    post: tuple[Statement, ...] = ()
    pre_span: Span | None = field(default=None, compare=False, repr=False)
    post_span: Span | None = field(default=None, compare=False, repr=False)
    has_pre: bool = False
    has_post: bool = False
    cost: int | Call | None = None  # `cost 13` or `cost travel(a, b)`; None means 1
    cost_span: Span | None = field(default=None, compare=False, repr=False)


@dataclass(frozen=True)
class GoalDecl(Node):
    name: str
    params: tuple[Param, ...]
    body: tuple[Statement, ...] = ()


@dataclass(frozen=True)
class ImportDecl(Node):
    """`import name;` (standard library) or `import "file.abpl";` (relative)."""

    target: str
    is_file: bool


Item = Union[
    ImportDecl,
    TypeDecl,
    ObjectDecl,
    GroupDecl,
    ActionDecl,
    GoalDecl,
    RelationDecl,
    NumberDecl,
    InitDecl,
]


@dataclass(frozen=True)
class Comment:
    text: str
    span: Span


@dataclass(frozen=True)
class Program(Node):
    items: tuple[Item, ...]
    comments: tuple[Comment, ...] = ()


# ---- recipes ----


@dataclass(frozen=True)
class Binding(Node):
    """`where table_top.hole[0] = table_top.hole[2]`: which member a symbolic index chose."""

    symbol: Path
    member: Path


@dataclass(frozen=True)
class Step(Node):
    action: str
    args: tuple[Path, ...]
    bindings: tuple[Binding, ...] = ()


@dataclass(frozen=True)
class Recipe(Node):
    steps: tuple[Step, ...]
    comments: tuple[Comment, ...] = ()
