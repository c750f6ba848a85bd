"""Compiling negative preconditions away, for readers that take positive STRIPS only
(pyperplan, many classical planners): `abpl compile --strips`.

A negated fluent `(not (p x))` becomes `(not_p x)`, kept true exactly when `p` is false; a
negated equality `(not (= a b))` becomes the static `(different a b)`, and an equality
`(= a b)` (`r == target`, `a == b || ...`) the static `(same a b)`: STRIPS readers such as
pyperplan know no `=` either.

Plain STRIPS has no action costs either (pyperplan rejects `:functions`), so the zero-cost
bookkeeping steps (the final goal check, the leading parts of a split action) cost 1 here
like every action: the goal check adds exactly one step to every plan, and each use of a
split action counts as its number of parts. A cost read from a static number is dropped
too (its `has_<number>` guard stays: a binding without a value still cannot apply).
"""

from __future__ import annotations

from itertools import product

from abpl.lower.ir import Atom, Lit, Schema


def make_positive(lowered) -> None:
    task, vocab = lowered.task, lowered.vocab
    complements: dict[str, str] = {}
    different = same = None  # static (in)equality, for `(not (= a b))` and `(= a b)`
    pairs: set[tuple[str, str]] = set()
    same_pairs: set[tuple[str, str]] = set()

    def complement(pred: str) -> str:
        if pred not in complements:
            complements[pred] = vocab.extra(f"not_{pred}", vocab.predicates[pred])
        return complements[pred]

    def rewrite(lits: list[Lit], params: dict[str, str]) -> list[Lit]:
        nonlocal different, same
        out = []
        for lit in lits:
            a = lit.atom
            if isinstance(a, Atom):
                out.append(lit if lit.positive else Lit(Atom(complement(a.pred), a.args)))
                continue
            pair = (_type_of(a.left, params, task), _type_of(a.right, params, task))
            root = vocab.tname(lowered.model.object_type)
            if lit.positive:
                same = same or vocab.extra("same", (root, root))
                same_pairs.add(pair)
                out.append(Lit(Atom(same, (a.left, a.right))))
            else:
                different = different or vocab.extra("different", (root, root))
                pairs.add(pair)
                out.append(Lit(Atom(different, (a.left, a.right))))
        return out

    for s in task.schemas:
        s.pre = rewrite(s.pre, dict(s.params))
    task.goal = rewrite(task.goal, {})
    for s in task.schemas:
        _maintain(s, complements)
    for pred, comp in complements.items():
        for args in _tuples(task, vocab.predicates[pred]):
            if Atom(pred, args) not in task.init:
                task.init.add(Atom(comp, args))
    for ta, tb in pairs:
        for x, y in product(_objects(task, ta), _objects(task, tb)):
            if x != y:
                task.init.add(Atom(different, (x, y)))
    for ta, tb in same_pairs:
        for x in set(_objects(task, ta)) & set(_objects(task, tb)):
            task.init.add(Atom(same, (x, x)))
    if complements or different or same:
        lowered.notes.append("negative preconditions and equality compiled to predicates")
    if any(s.cost != 1 for s in task.schemas):
        for s in task.schemas:
            s.cost = 1
        lowered.notes.append(
            "positive STRIPS has no action costs: every action costs 1 (goal checks and "
            "the parts of split actions count as plan steps, `cost` is dropped)"
        )


def _maintain(s: Schema, complements: dict[str, str]) -> None:
    adds = [Atom(complements[a.pred], a.args) for a in s.delete if a.pred in complements]
    dels = [Atom(complements[a.pred], a.args) for a in s.add if a.pred in complements]
    s.add = s.add + adds
    s.delete = s.delete + dels


def _type_of(arg: str, params: dict[str, str], task) -> str:
    return params[arg] if arg.startswith("?") else task.objects[arg]


def _objects(task, type_name: str) -> list[str]:
    def below(t):
        while t is not None:
            if t == type_name:
                return True
            t = task.types.get(t)
        return False

    return sorted(o for o, t in task.objects.items() if below(t))


def _tuples(task, arg_types: tuple[str, ...]):
    return product(*[_objects(task, t) for t in arg_types])
