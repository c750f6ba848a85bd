"""Conditions in negation normal form: a tree of And/Or over relation literals.

A literal `Rel(left, equal, right)` states `left == right` (equal) or `left != right`;
negation is pushed into the relation, so `!(a == b)` becomes `a != b`.
"""

from __future__ import annotations

from dataclasses import dataclass

from abpl.sema.model import TAnd, TCompare, TCond, TExists, TNot, TOr, TValue, Var


@dataclass(frozen=True)
class Rel:
    left: TValue
    equal: bool
    right: TValue


@dataclass(frozen=True)
class All:
    parts: tuple


@dataclass(frozen=True)
class Any:
    parts: tuple


@dataclass(frozen=True)
class Some:
    """`exists var { part }` (never under a negation: quantifiers are statements)."""

    var: Var
    part: object


def nnf(c: TCond, negated: bool = False):
    if isinstance(c, TExists):
        assert not negated, "exists is a statement, never negated"
        return Some(c.var, nnf(c.operand))
    if isinstance(c, TCompare):
        equal = (c.op == "==") != negated
        return Rel(c.left, equal, c.right)
    if isinstance(c, TNot):
        return nnf(c.operand, not negated)
    parts = tuple(nnf(o, negated) for o in c.operands)
    conj = isinstance(c, TAnd) != negated  # De Morgan
    return All(parts) if conj else Any(parts)


def nnf_all(conds: list[TCond]) -> All:
    return All(tuple(nnf(c) for c in conds))


def literals(tree) -> list[Rel]:
    if isinstance(tree, Rel):
        return [tree]
    if isinstance(tree, Some):
        return literals(tree.part)
    out: list[Rel] = []
    for p in tree.parts:
        out += literals(p)
    return out


__all__ = ["All", "Any", "Rel", "Some", "TOr", "literals", "nnf", "nnf_all"]
