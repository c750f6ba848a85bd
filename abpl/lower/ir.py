"""A small typed STRIPS IR between the ABPL model and unified-planning.

Lowering builds this first, so that its decisions (which predicates exist, how an action
splits into variants) are plain data that tests can inspect; `to_up` then builds the
unified-planning `Problem` from it.
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(frozen=True)
class Atom:
    """`pred(args)`; an argument is a variable `?x` or an object name."""

    pred: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"({self.pred} {' '.join(self.args)})" if self.args else f"({self.pred})"


@dataclass(frozen=True)
class Eq:
    left: str
    right: str

    def __str__(self) -> str:
        return f"(= {self.left} {self.right})"


@dataclass(frozen=True)
class Lit:
    atom: Atom | Eq
    positive: bool = True

    def negate(self) -> Lit:
        return Lit(self.atom, not self.positive)

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"(not {self.atom})"


@dataclass(frozen=True)
class CostTerm:
    """A cost read from a static number: `(travel ?f1 ?f2)` in `(increase (total-cost) ...)`;
    its values are the task's `numbers`."""

    func: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"({self.func} {' '.join(self.args)})" if self.args else f"({self.func})"


def cost_vars(cost: int | CostTerm) -> tuple[str, ...]:
    """The variables a schema's cost reads (none for a constant)."""
    return tuple(a for a in cost.args if is_var(a)) if isinstance(cost, CostTerm) else ()


def is_var(arg: str) -> bool:
    return arg.startswith("?")


def consistent(lits: list[Lit]) -> bool:
    """False when the conjunction holds a literal and its negation (it can never hold).

    Such variants arise from splitting on an old value (`x.p != None` ... `x.p = v` gives a
    variant that needs `x.p == None`); they must not reach the writer, which drops actions
    whose precondition simplifies to false and then cannot name them.
    """
    seen = set(lits)
    return not any(lit.negate() in seen for lit in lits)


@dataclass(frozen=True, eq=False)
class CountedStep:
    """How a schema of the counting lowering maps back to the schema it replaced: its first
    parameters are the original's `kept` ones, then the member's state before (and, for a
    move, after) the step; `member_vars` are the original's parameters bound to the member
    or its parts, each with its place in the member (`*`, `*.hole`)."""

    original: Schema
    member_vars: tuple[tuple[str, str], ...]
    group: str
    kept: tuple[str, ...]
    moves: bool


@dataclass(frozen=True, eq=False)
class Folded:
    """A schema standing for a run of split parts that differed in one object: `var` binds
    that object, and `symbols[object]` is the part's own ABPL symbol -> variable table."""

    var: str
    symbols: dict[str, dict[str, str]]


@dataclass
class Schema:
    """One lowered action (an ABPL action may lower to several variants)."""

    name: str
    source: str  # the ABPL action (or a bookkeeping role such as "goal")
    params: list[tuple[str, str]]  # (variable, type)
    pre: list[Lit]
    add: list[Atom]
    delete: list[Atom]
    cost: int | CostTerm = 1  # a constant, or a static number of the parameters
    symbols: dict[str, str] = field(default_factory=dict)  # ABPL symbol -> variable
    kinds: dict[str, str] = field(default_factory=dict)  # symbol -> param / member / part
    bookkeeping: bool = False  # not a recipe step (goal check)
    completes: bool = True  # False for the leading parts of a split action
    counted: CountedStep | None = None  # set on the schemas of the counting lowering
    folded: Folded | None = None  # set on the schemas of `abpl.lower.fold`

    def symbols_for(self, env: dict[str, str]) -> dict[str, str]:
        """ABPL symbol -> variable for a binding `env` (a folded part's depend on it)."""
        if self.folded is None:
            return self.symbols
        return self.folded.symbols.get(env.get(self.folded.var, ""), {})


@dataclass
class Task:
    name: str
    types: dict[str, str | None]  # type -> parent (None: root)
    objects: dict[str, str]  # object -> type
    predicates: dict[str, tuple[str, ...]]  # predicate -> argument types
    init: set[Atom]
    goal: list[Lit]
    schemas: list[Schema]
    static: set[str] = field(default_factory=set)  # predicates no action changes
    provenance: dict[str, str] = field(default_factory=dict)  # object name -> ABPL path
    uses_costs: bool = False
    functions: dict[str, tuple[str, ...]] = field(default_factory=dict)  # number -> arg types
    numbers: dict[Atom, int] = field(default_factory=dict)  # `(= (travel f1 f2) 6)` in init
