"""ABPL relation literals to STRIPS literals, as alternatives (a disjunction of conjunctions).

Negative literals appear only where the source negated (`!=` or `!`): `p == False` uses the
complement predicate `not_p`, and `x.p == None` the predicate `p_none`.
"""

from __future__ import annotations

from abpl.lower.ir import Atom, Eq, Lit, is_var
from abpl.lower.nnf import All, Any, Rel, Some
from abpl.lower.relations import relation_atom
from abpl.lower.scope import Scope
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import BoolConst, NoneConst, ObjValue, PropValue, RelValue

Alternatives = list[list[Lit]]
TRUE: Alternatives = [[]]
FALSE: Alternatives = []


class TooComplex(Exception):
    """A condition whose disjunctive normal form has too many variants to lower."""


MAX_VARIANTS = 256


def product(a: Alternatives, b: Alternatives) -> Alternatives:
    out = [x + y for x in a for y in b]
    if len(out) > MAX_VARIANTS:
        raise TooComplex(len(out))
    return out


class LiteralLowering:
    def __init__(self, vocab: Vocabulary, scope: Scope) -> None:
        self.vocab = vocab
        self.scope = scope

    def tree(self, t) -> Alternatives:
        if isinstance(t, Rel):
            return self.rel(t)
        if isinstance(t, Some):  # a fresh variable of the action or goal
            if t.var.name not in self.scope.symbols:
                self.scope.declare(t.var.name, t.var.type, "exists")
            return self.tree(t.part)
        if isinstance(t, All):
            out = TRUE
            for p in t.parts:
                out = product(out, self.tree(p))
            return out
        assert isinstance(t, Any)
        out: Alternatives = []
        for p in t.parts:
            out += self.tree(p)
        if len(out) > MAX_VARIANTS:
            raise TooComplex(len(out))
        return out

    def rel(self, r: Rel) -> Alternatives:
        left, right = r.left, r.right
        if not isinstance(left, (PropValue, RelValue)) and isinstance(right, (PropValue, RelValue)):
            left, right = right, left
        if isinstance(left, RelValue):
            return self._relation(left, r.equal, right)
        if isinstance(left, PropValue):
            if left.prop.is_bool:
                return self._bool(left, r.equal, right)
            return self._ref(left, r.equal, right)
        return self._plain(left, r.equal, right)

    # x.p (bool) against True/False or another bool property
    def _bool(self, left: PropValue, equal: bool, right) -> Alternatives:
        x = self.scope.arg(left.term)
        if isinstance(right, BoolConst):
            return [[self.bool_lit(left, x, right.value == equal, negated=not equal)]]
        y = self.scope.arg(right.term)
        if equal:
            return [
                [self.bool_lit(left, x, True), self.bool_lit(right, y, True)],
                [self.bool_lit(left, x, False), self.bool_lit(right, y, False)],
            ]
        return [
            [self.bool_lit(left, x, True), self.bool_lit(right, y, False, negated=True)],
            [self.bool_lit(left, x, False, negated=True), self.bool_lit(right, y, True)],
        ]

    def bool_lit(self, pv: PropValue, x: str, truth: bool, negated: bool = False) -> Lit:
        preds = self.vocab.of(pv.prop)
        if truth:
            return Lit(Atom(preds.value, (x,)))
        if preds.complement and not negated:
            return Lit(Atom(preds.complement, (x,)))
        return Lit(Atom(preds.value, (x,)), False)

    # x.p (reference) against None, an object, or another reference property
    def _ref(self, left: PropValue, equal: bool, right) -> Alternatives:
        preds = self.vocab.of(left.prop)
        x = self.scope.arg(left.term)
        if isinstance(right, NoneConst):
            if preds.none is None:  # never None
                return FALSE if equal else TRUE
            return [[Lit(Atom(preds.none, (x,)), equal)]]
        if isinstance(right, ObjValue):
            v = self.scope.arg(right.term)
            return [[Lit(Atom(preds.value, (x, v)), equal)]]
        other = self.vocab.of(right.prop)
        y = self.scope.arg(right.term)
        lt, rt = left.prop.value_type, right.prop.value_type
        v = self.scope.temp("v", lt if lt.is_subtype_of(rt) else rt)
        alts: Alternatives = []
        if preds.none is not None:
            if equal and other.none is not None:
                alts.append([Lit(Atom(preds.none, (x,))), Lit(Atom(other.none, (y,)))])
            elif not equal:
                alts.append(
                    [Lit(Atom(preds.none, (x,)))]
                    + ([Lit(Atom(other.none, (y,)), False)] if other.none else [])
                )
        alts.append([Lit(Atom(preds.value, (x, v))), Lit(Atom(other.value, (y, v)), equal)])
        return alts

    # a relation atom against True/False (or another bool fluent)
    def _relation(self, left: RelValue, equal: bool, right) -> Alternatives:
        lit = self.relation_lit(left)
        if isinstance(right, BoolConst):
            return [[lit if right.value == equal else lit.negate()]]
        other = (
            self.relation_lit(right)
            if isinstance(right, RelValue)
            else self.bool_lit(right, self.scope.arg(right.term), True)
        )
        if equal:
            return [[lit, other], [lit.negate(), other.negate()]]
        return [[lit, other.negate()], [lit.negate(), other]]

    def relation_lit(self, v: RelValue) -> Lit:
        return Lit(relation_atom(self.vocab, v.rel, tuple(self.scope.arg(t) for t in v.args)))

    # objects, constants and None compared directly
    def _plain(self, left, equal: bool, right) -> Alternatives:
        if isinstance(left, (BoolConst, NoneConst)) or isinstance(right, (BoolConst, NoneConst)):
            same = _const_key(left) == _const_key(right)
            return TRUE if same == equal else FALSE
        a, b = self.scope.arg(left.term), self.scope.arg(right.term)
        if not is_var(a) and not is_var(b):
            return TRUE if (a == b) == equal else FALSE
        if a == b:
            return TRUE if equal else FALSE
        return [[Lit(Eq(a, b), equal)]]


def _const_key(v) -> object:
    if isinstance(v, BoolConst):
        return v.value
    if isinstance(v, NoneConst):
        return None
    return ("object", id(v))
