"""The lowered task as PDDL text, written straight from the IR: the one PDDL writer.

`abpl compile` writes these files and `abpl solve` hands them to Fast Downward. No
unified-planning model is built (any use of it builds its `Environment`, which imports the
engines package: about 1 s), and the IR's names are already valid, unique PDDL names, so a
plan names the IR's schemas and objects directly. Output is sorted and deterministic.

Forms every reader accepts (Fast Downward's optimal configurations too, pyperplan, the
`pddl` package, VAL): an empty goal is written as one static initial fact (Fast Downward
turns `(and)` into an axiom, which `astar(lmcut())` refuses), or a nullary `abpl_true` set
in the initial state; a domain without actions gets one that never applies (VAL rejects a
domain without actions).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from abpl.lower.ir import Atom, CostTerm, Eq, Lit, Schema, Task, is_var

_NAME = re.compile(r"\??[a-z][a-z0-9_-]*\Z")


class UnwritableName(Exception):
    """An IR name is not a PDDL name (a bug in the lowering's name table)."""


@dataclass(frozen=True)
class TaskText:
    domain: str
    problem: str


def task_pddl(
    task: Task, domain_name: str | None = None, problem_name: str | None = None
) -> TaskText:
    """Domain and problem text for `task` (named `domain_name` and `problem_name`, by
    default after the task); costs become `:action-costs` when it uses them: a constant as
    `(increase (total-cost) 13)`, a static number as `(increase (total-cost) (travel ?f1
    ?f2))` with `(= (travel f1 f2) 6)` in the problem's init, as IPC domains write it."""
    task = _root_last(_readable(task))
    constants = _constants(task)
    domain = _domain(task, constants, domain_name or task.name)
    problem = _problem(task, constants, domain_name or task.name, problem_name or task.name)
    return TaskText(domain, problem)


ROOT = "object"


def written_order(types: tuple[str, ...] | list[str]) -> list[int]:
    """The positions of a parameter list in the order the writer writes them: typed ones
    first, then those of the root type, written untyped. PDDL types a run of names by the
    `- type` after it, so untyped names can only come last; and `- object` on a variable
    is refused by the `pddl` parser and unified-planning's reader."""
    return [i for i, t in enumerate(types) if t != ROOT] + [
        i for i, t in enumerate(types) if t == ROOT
    ]


def plan_args(task: Task, action: str, args: tuple[str, ...]) -> tuple[str, ...]:
    """A plan step's arguments (in written order) in the order of the schema's parameters."""
    schema = next((s for s in task.schemas if s.name == action), None)
    if schema is None or len(args) != len(schema.params):
        return args
    out = [""] * len(args)
    for arg, i in zip(args, written_order([t for _, t in schema.params])):
        out[i] = arg
    return tuple(out)


def _root_last(task: Task) -> Task:
    """`task` with every predicate's and schema's root-typed parameters moved last."""
    from dataclasses import replace

    orders = {p: written_order(ts) for p, ts in {**task.predicates, **task.functions}.items()}
    moved = {p for p, o in orders.items() if o != sorted(o)}
    schemas_moved = [s for s in task.schemas if _moves([t for _, t in s.params])]
    if not moved and not schemas_moved:
        return task

    def atom(a: Atom) -> Atom:
        return Atom(a.pred, tuple(a.args[i] for i in orders[a.pred])) if a.pred in moved else a

    def cost(c: int | CostTerm) -> int | CostTerm:
        if isinstance(c, CostTerm) and c.func in moved:
            return CostTerm(c.func, tuple(c.args[i] for i in orders[c.func]))
        return c

    def lit(x: Lit) -> Lit:
        return Lit(atom(x.atom), x.positive) if isinstance(x.atom, Atom) else x

    schemas = [
        replace(
            s,
            params=[s.params[i] for i in written_order([t for _, t in s.params])],
            pre=[lit(x) for x in s.pre],
            add=[atom(a) for a in s.add],
            delete=[atom(a) for a in s.delete],
            cost=cost(s.cost),
        )
        for s in task.schemas
    ]
    return replace(
        task,
        predicates={p: tuple(ts[i] for i in orders[p]) for p, ts in task.predicates.items()},
        functions={f: tuple(ts[i] for i in orders[f]) for f, ts in task.functions.items()},
        numbers={atom(a): v for a, v in task.numbers.items()},
        init={atom(a) for a in task.init},
        goal=[lit(x) for x in task.goal],
        schemas=schemas,
    )


def _moves(types: list[str]) -> bool:
    order = written_order(types)
    return order != sorted(order)


def _readable(task: Task) -> Task:
    """`task`, with a goal and an action where it has none (see the module docstring)."""
    from dataclasses import replace

    if task.goal and task.schemas:
        return task
    predicates, init, goal, schemas = dict(task.predicates), set(task.init), task.goal, task.schemas
    if not goal:
        changed = {a.pred for s in task.schemas for a in s.add + s.delete}
        static = sorted((a for a in init if a.pred not in changed), key=str)
        if not static:
            predicates["abpl_true"] = ()
            static = [Atom("abpl_true", ())]
            init.add(static[0])
        goal = [Lit(static[0])]
    if not schemas:
        predicates["abpl_never"] = ()
        never = Atom("abpl_never", ())
        schemas = [Schema("abpl_no_action", "", [], [Lit(never)], [never], [])]
    return replace(task, predicates=predicates, init=init, goal=goal, schemas=schemas)


def _constants(task: Task) -> set[str]:
    """Objects that actions name directly must be domain constants."""
    named: set[str] = set()
    for s in task.schemas:
        for lit in s.pre:
            named.update(_args(lit.atom))
        for atom in s.add + s.delete:
            named.update(atom.args)
        if isinstance(s.cost, CostTerm):
            named.update(s.cost.args)
    return {a for a in named if not is_var(a) and a in task.objects}


def _args(atom: Atom | Eq) -> tuple[str, ...]:
    return (atom.left, atom.right) if isinstance(atom, Eq) else atom.args


def _requirements(task: Task) -> str:
    lits = [lit for s in task.schemas for lit in s.pre] + list(task.goal)
    reqs = [":strips", ":typing"]
    if any(not lit.positive and isinstance(lit.atom, Atom) for lit in lits):
        reqs.append(":negative-preconditions")
    if any(isinstance(lit.atom, Eq) for lit in lits):
        reqs.append(":equality")
    if task.uses_costs:
        reqs.append(":action-costs")
    return " ".join(reqs)


def _domain(task: Task, constants: set[str], name: str) -> str:
    out = [f"(define (domain {_n(name)})", f" (:requirements {_requirements(task)})"]
    types = {t: (p if p is not None else "object") for t, p in task.types.items() if t != "object"}
    if types:
        out.append(" (:types")
        # parents before children: unified-planning's reader needs a type declared before
        # it is used as a parent
        for parent, children in sorted(_grouped(types), key=lambda g: (_depth(types, g[0]), g[0])):
            out.append(f"    {' '.join(_n(c) for c in children)} - {_n(parent, root_ok=True)}")
        out.append(" )")
    if constants:
        out.append(" (:constants")
        out += _typed_objects(task, constants)
        out.append(" )")
    out.append(" (:predicates")
    for pred, arg_types in task.predicates.items():
        params = " ".join(_typed(v, t) for v, t in zip(_param_names(arg_types), arg_types))
        out.append(f"    ({_n(pred)}{' ' + params if params else ''})")
    out.append(" )")
    if task.uses_costs and not task.functions:
        out.append(" (:functions (total-cost) - number)")
    elif task.uses_costs:
        out.append(" (:functions")
        for func, arg_types in task.functions.items():
            params = " ".join(_typed(v, t) for v, t in zip(_param_names(arg_types), arg_types))
            out.append(f"    ({_n(func)}{' ' + params if params else ''}) - number")
        out.append("    (total-cost) - number")
        out.append(" )")
    for s in task.schemas:
        out += _action(s, task.uses_costs)
    out.append(")")
    return "\n".join(out) + "\n"


def _action(s: Schema, costs: bool) -> list[str]:
    params = " ".join(_typed(_n(v), t) for v, t in s.params)
    effects = [f"(not {_atom(a)})" for a in s.delete] + [_atom(a) for a in s.add]
    if costs:
        amount = _atom(Atom(s.cost.func, s.cost.args)) if isinstance(s.cost, CostTerm) else s.cost
        effects.append(f"(increase (total-cost) {amount})")
    return [
        f" (:action {_n(s.name)}",
        f"  :parameters ({params})",
        f"  :precondition (and {' '.join(_lit(lit) for lit in s.pre)})",
        f"  :effect (and {' '.join(effects)}))",
    ]


def _problem(task: Task, constants: set[str], domain: str, name: str) -> str:
    out = [f"(define (problem {_n(name)})", f" (:domain {_n(domain)})"]
    rest = set(task.objects) - constants
    if rest:
        out.append(" (:objects")
        out += _typed_objects(task, rest)
        out.append(" )")
    out.append(" (:init")
    out += [f"    {_atom(a)}" for a in sorted(task.init, key=str)]
    if task.uses_costs:
        out += [f"    (= {_atom(a)} {v})" for a, v in sorted(task.numbers.items(), key=_by_atom)]
        out.append("    (= (total-cost) 0)")
    out.append(" )")
    out.append(f" (:goal (and {' '.join(_lit(lit) for lit in task.goal)}))")
    if task.uses_costs:
        out.append(" (:metric minimize (total-cost))")
    out.append(")")
    return "\n".join(out) + "\n"


def _by_atom(item: tuple[Atom, int]) -> str:
    return str(item[0])


def _typed_objects(task: Task, names: set[str]) -> list[str]:
    return [
        f"    {_typed(' '.join(_n(o) for o in objs), t)}"
        for t, objs in sorted(
            _grouped({o: task.objects[o] for o in names}), key=lambda g: g[0] == ROOT
        )
    ]


def _depth(types: dict[str, str], t: str) -> int:
    depth = 0
    while t in types:
        t, depth = types[t], depth + 1
    return depth


def _typed(names: str, t: str) -> str:
    """`names - t`; names of the root type stay untyped, which means `object` (see
    `written_order`: they come last)."""
    return names if t == ROOT else f"{names} - {_n(t)}"


def _param_names(arg_types: tuple[str, ...]) -> list[str]:
    """A predicate's parameters named after their types: `(on ?block - block ?obj -
    object)`; a type that comes twice is numbered (`?place1 ?place2`)."""
    twice = {t for t in arg_types if arg_types.count(t) > 1}
    seen: dict[str, int] = {}
    out = []
    for t in arg_types:
        seen[t] = seen.get(t, 0) + 1
        base = "obj" if t == "object" else t  # `?object`: a keyword to the `pddl` parser
        out.append(f"?{base}{seen[t]}" if t in twice else f"?{base}")
    return out


def _grouped(kind: dict[str, str]) -> list[tuple[str, list[str]]]:
    """(type, sorted names of that type), types sorted: deterministic output."""
    by: dict[str, list[str]] = {}
    for name, t in kind.items():
        by.setdefault(t, []).append(name)
    return [(t, sorted(by[t])) for t in sorted(by)]


def _lit(lit: Lit) -> str:
    atom = lit.atom
    text = f"(= {_n(atom.left)} {_n(atom.right)})" if isinstance(atom, Eq) else _atom(atom)
    return text if lit.positive else f"(not {text})"


def _atom(atom: Atom) -> str:
    return f"({' '.join(_n(x) for x in (atom.pred, *atom.args))})"


def _n(name: str, root_ok: bool = False) -> str:
    if (root_ok and name == "object") or _NAME.match(name):
        return name
    raise UnwritableName(f"`{name}` is not a PDDL name")
