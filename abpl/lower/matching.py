"""Pairing two classes of interchangeable members that an action joins once each.

`attach_leg_to_top(robot, leg, table_top)` binds one leg and one hole of the table top,
and uses each up: it needs `leg.hole.attached_to == None` and `table_top.hole[0]
.attached_to == None`, sets both, and no action sets them back. Over any plan the
(leg, hole) pairs of its steps are then a partial injection. Holes are interchangeable, so
permuting them maps plans to plans of the same length; choose the permutation that sends
the hole joined to leg i to hole i. Hence we may require `pair(leg_i, hole_i)` of every such
step: N legs x N holes candidate bindings become N, in the grounding as well as in search
(Fast Downward's relaxed reachability then sees only the paired facts, so the witnesses of
a later `flip_table` ground N ways instead of N^2).

The pairing composes with first-use order on the first class (renaming holes leaves every
leg where it was) but replaces it on the second, which therefore gets no `ready_` tracking.

Conditions, checked per pair of classes (A, B) with |A| <= |B|: every schema that binds
exactly one variable x of A and one y of B (by static typing, abpl/lower/bindings.py, x
can bind only members of A and y only members of B) holds a *consumed* fact of each: a
precondition atom it deletes, of a predicate no schema adds, whose arguments are x (or y)
or parts of it reached through static one-valued relations; the same predicate and path for
all those schemas, so that each member occurs in at most one of their steps altogether.
"""

from __future__ import annotations

from dataclasses import dataclass

from abpl.lower.ir import Atom, Lit, Schema, is_var

Key = tuple[str, tuple[str, ...]]  # consumed predicate, and how each argument is reached


@dataclass(frozen=True)
class ClassInfo:
    group: str
    members: tuple[str, ...]  # object names, index order
    type_name: str
    candidates: dict[str, dict[str, set[str]]]  # schema -> variable -> objects it can bind


def pair_classes(lowered, classes: list[ClassInfo], static) -> set[str]:
    """Add the pairing to the schemas it applies to; the groups paired as second class."""
    task = lowered.task
    added = {a.pred for s in task.schemas for a in s.add}
    functional = _functional(static)
    used: set[str] = set()
    seconds: set[str] = set()
    for a in classes:
        for b in classes:
            if a is b or {a.group, b.group} & used or len(a.members) > len(b.members):
                continue
            joined = _joined(task.schemas, a, b, added, functional)
            if not joined:
                continue
            used |= {a.group, b.group}
            seconds.add(b.group)
            # the variables may have supertypes of the members' types: take any object
            root = lowered.vocab.tname(lowered.model.object_type)
            pred = lowered.vocab.extra(f"pair_{a.type_name}_{b.type_name}", (root, root))
            task.init |= {Atom(pred, (x, y)) for x, y in zip(a.members, b.members)}
            for s, x, y in joined:
                s.pre.append(Lit(Atom(pred, (x, y))))
            names = ", ".join(f"`{src}`" for src in dict.fromkeys(s.source for s, _, _ in joined))
            lowered.notes.append(
                f"symmetry: {b.group} paired with {a.group} by index in {names} "
                "(each step uses up one member of each)"
            )
    return seconds


def _joined(schemas: list[Schema], a: ClassInfo, b: ClassInfo, added, functional):
    """(schema, x, y) for every schema binding one member of each, or [] if one of them
    does not meet the conditions (see the module docstring)."""
    joined = []
    keys_x: set[Key] | None = None
    keys_y: set[Key] | None = None
    mem_a, mem_b = set(a.members), set(b.members)
    for s in schemas:
        xs = [v for v, objs in a.candidates.get(s.name, {}).items() if objs & mem_a]
        ys = [v for v, objs in b.candidates.get(s.name, {}).items() if objs & mem_b]
        if not xs or not ys:
            continue
        if len(xs) != 1 or len(ys) != 1 or not s.completes or s.bookkeeping:
            return []
        x, y = xs[0], ys[0]
        if not a.candidates[s.name][x] <= mem_a or not b.candidates[s.name][y] <= mem_b:
            return []
        kx, ky = _consumed(s, x, added, functional), _consumed(s, y, added, functional)
        keys_x = kx if keys_x is None else keys_x & kx
        keys_y = ky if keys_y is None else keys_y & ky
        if not keys_x or not keys_y:
            return []
        joined.append((s, x, y))
    return joined


def _functional(static) -> set[str]:
    """Binary static predicates that relate each first argument to at most one second."""
    out = set()
    for pred, facts in static.items():
        if facts and all(len(f) == 2 for f in facts):
            firsts = [f[0] for f in facts]
            if len(set(firsts)) == len(firsts):
                out.add(pred)
    return out


def _consumed(s: Schema, v: str, added: set[str], functional: set[str]) -> set[Key]:
    """The keys of the facts about `v` that `s` needs and deletes and no schema adds."""
    reach: dict[str, str] = {v: "*"}  # variable -> how it is reached from v
    for lit in s.pre:
        atom = lit.atom
        if (
            lit.positive
            and isinstance(atom, Atom)
            and atom.pred in functional
            and atom.args[0] == v
            and is_var(atom.args[1])
        ):
            reach.setdefault(atom.args[1], atom.pred)
    deleted = set(s.delete)
    keys: set[Key] = set()
    for lit in s.pre:
        atom = lit.atom
        if not lit.positive or not isinstance(atom, Atom) or atom not in deleted:
            continue
        if atom.pred in added or not atom.args or not all(x in reach for x in atom.args):
            continue
        keys.add((atom.pred, tuple(reach[x] for x in atom.args)))
    return keys
