"""What a schema variable can bind, read from the static facts (for the symmetry passes)."""

from __future__ import annotations

from abpl.lower.ir import Atom, Schema, is_var


def static_facts(task) -> dict[str, list[tuple[str, ...]]]:
    """The initial facts of each predicate that no schema changes."""
    changed = {a.pred for s in task.schemas for a in s.add + s.delete}
    facts: dict[str, list[tuple[str, ...]]] = {p: [] for p in task.predicates if p not in changed}
    for atom in task.init:
        if atom.pred in facts:
            facts[atom.pred].append(atom.args)
    return facts


def candidates_of(task, by_name, static, s: Schema, v: str, type_name: str) -> set[str]:
    """The objects `v` can bind in some state: those of its type that every static
    precondition on `v` allows (`part_leg_hole ?leg ?leg_hole` admits only legs' holes)."""
    objs = set(objects_of(task, by_name, type_name))
    for lit in s.pre:
        a = lit.atom
        if not lit.positive or not isinstance(a, Atom) or v not in a.args:
            continue
        if a.pred not in static:
            continue
        for i, x in enumerate(a.args):
            if x != v:
                continue
            objs &= {
                args[i]
                for args in static.get(a.pred, ())
                if all(is_var(y) or args[j] == y for j, y in enumerate(a.args))
            }
    return objs


def objects_of(task, by_name, type_name: str) -> list[str]:
    t = by_name[type_name]
    return [o for o, ot in task.objects.items() if ot in by_name and by_name[ot].is_subtype_of(t)]
