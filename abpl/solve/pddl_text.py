"""The lowered task as PDDL text, written straight from the IR for Fast Downward.

The default solve path must start in well under a second, and any use of unified-planning's
model builds its `Environment`, which imports the engines package (about 1 s). This writer
emits the same task as `abpl.lower.pddl.write_pddl` (same names, types, constants, actions,
initial state and goal; the IR's names are already valid, unique PDDL names) without
unified-planning, so the plan Fast Downward returns names the IR's schemas and objects
directly. `abpl compile` keeps writing through unified-planning's `PDDLWriter`.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from abpl.lower.ir import Atom, Eq, Lit, Schema, Task, is_var

_NAME = re.compile(r"\??[a-z][a-z0-9_-]*\Z")


class UnwritableName(Exception):
    """An IR name is not a PDDL name (a bug in the lowering's name table)."""


@dataclass(frozen=True)
class TaskText:
    domain: str
    problem: str


def task_pddl(task: Task) -> TaskText:
    """Domain and problem text for `task`; costs become `:action-costs` when it uses them."""
    constants = _constants(task)
    domain = _domain(task, constants)
    problem = _problem(task, constants)
    return TaskText(domain, problem)


def _constants(task: Task) -> set[str]:
    """Objects that actions name directly must be domain constants."""
    named: set[str] = set()
    for s in task.schemas:
        for lit in s.pre:
            named.update(_args(lit.atom))
        for atom in s.add + s.delete:
            named.update(atom.args)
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


def _domain(task: Task, constants: set[str]) -> str:
    out = [f"(define (domain {_n(task.name)}-domain)", f" (:requirements {_requirements(task)})"]
    if task.types:
        out.append(" (:types")
        for parent, children in _grouped(
            {t: (p if p is not None else "object") for t, p in task.types.items()}
        ):
            out.append(f"    {' '.join(_n(c) for c in children)} - {_n(parent, root_ok=True)}")
        out.append(" )")
    if constants:
        out.append(" (:constants")
        out += _typed_objects(task, constants)
        out.append(" )")
    out.append(" (:predicates")
    for pred, arg_types in task.predicates.items():
        params = " ".join(f"?x{i} - {_n(t)}" for i, t in enumerate(arg_types))
        out.append(f"    ({_n(pred)}{' ' + params if params else ''})")
    out.append(" )")
    if task.uses_costs:
        out.append(" (:functions (total-cost) - number)")
    for s in task.schemas:
        out += _action(s, task.uses_costs)
    out.append(")")
    return "\n".join(out) + "\n"


def _action(s: Schema, costs: bool) -> list[str]:
    params = " ".join(f"{_n(v)} - {_n(t)}" for v, t in s.params)
    effects = [f"(not {_atom(a)})" for a in s.delete] + [_atom(a) for a in s.add]
    if costs:
        effects.append(f"(increase (total-cost) {int(s.cost)})")
    return [
        f" (:action {_n(s.name)}",
        f"  :parameters ({params})",
        f"  :precondition (and {' '.join(_lit(lit) for lit in s.pre)})",
        f"  :effect (and {' '.join(effects)}))",
    ]


def _problem(task: Task, constants: set[str]) -> str:
    out = [
        f"(define (problem {_n(task.name)}-problem)",
        f" (:domain {_n(task.name)}-domain)",
    ]
    rest = set(task.objects) - constants
    if rest:
        out.append(" (:objects")
        out += _typed_objects(task, rest)
        out.append(" )")
    out.append(" (:init")
    out += [f"    {_atom(a)}" for a in sorted(task.init, key=str)]
    if task.uses_costs:
        out.append("    (= (total-cost) 0)")
    out.append(" )")
    out.append(f" (:goal (and {' '.join(_lit(lit) for lit in task.goal)}))")
    if task.uses_costs:
        out.append(" (:metric minimize (total-cost))")
    out.append(")")
    return "\n".join(out) + "\n"


def _typed_objects(task: Task, names: set[str]) -> list[str]:
    return [
        f"    {' '.join(_n(o) for o in objs)} - {_n(t)}"
        for t, objs in _grouped({o: task.objects[o] for o in names})
    ]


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
