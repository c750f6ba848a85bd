"""Lowering one ABPL action to STRIPS schemas.

Each disjunct of the precondition is a variant. An effect `x.p = v` on a reference
property must delete the old value: where the variant's precondition fixes it (as in
`holding == None` ... `holding = leg`) that atom is deleted; otherwise the variant splits in
two, one for an old value of None and one binding the old value to a fresh parameter.
That keeps the output STRIPS, where unified-planning's own compilation would produce a
conditional effect for every candidate value.
"""

from __future__ import annotations

from abpl.lower.ir import Atom, Lit, Schema, consistent
from abpl.lower.literals import LiteralLowering, TooComplex
from abpl.lower.nnf import nnf_all
from abpl.lower.relations import relation_atom
from abpl.lower.scope import Scope
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import ActionInfo, BoolConst, NoneConst, RelValue, TAssign


class ActionLowering:
    def __init__(
        self, vocab: Vocabulary, action: ActionInfo, pinned: set[str] = frozenset()
    ) -> None:
        self.vocab = vocab
        self.action = action
        self.scope = Scope(vocab)
        self.group_params: list[list[str]] = []
        for p in action.params:
            if p.name in pinned:
                continue
            vars_ = [self.scope.declare(v.name, v.type) for v in p.vars()]
            if p.count is not None:
                self.group_params.append(vars_)
        self.scope.mark_params()
        self.lits = LiteralLowering(vocab, self.scope)

    def schemas(self) -> list[Schema]:
        """Raises TooComplex when the precondition has too many disjuncts."""
        variants = self.lits.tree(nnf_all(self.action.pre))
        # make every effect's terms known before variants are closed over their variables
        for e in self.action.post:
            for t in e.target.args if isinstance(e.target, RelValue) else (e.target.term,):
                self.scope.arg(t)
            if not isinstance(e.value, (BoolConst, NoneConst)):
                self.scope.arg(e.value.term)
        out: list[Schema] = []
        for pre in variants:
            for full_pre, add, delete, extra in self._effects(pre, list(self.action.post)):
                if not consistent(full_pre):
                    continue  # a variant that can never apply
                args = [a for e in add + delete for a in e.args] + extra
                params, static = self.scope.closure(full_pre, args, self.group_params)
                out.append(
                    Schema(
                        name=self.action.name,
                        source=self.action.name,
                        params=[(v, self.scope.vars[v]) for v in params],
                        pre=_dedup(static + full_pre),
                        add=_dedup(add),
                        delete=_dedup(delete),
                        symbols={s: v for s, v in self.scope.symbols.items() if v in params},
                        kinds=dict(self.scope.kinds),
                    )
                )
        if len(out) > 1:
            for i, s in enumerate(out):
                s.name = f"{self.action.name}__{i}"
        return out

    def _effects(self, pre: list[Lit], effects: list[TAssign]):
        """Yield (precondition, add, delete, extra args) per way of knowing the old values."""
        if not effects:
            yield pre, [], [], []
            return
        first, rest = effects[0], effects[1:]
        for pre1, add1, del1 in self._effect(pre, first):
            for pre2, add2, del2, extra in self._effects(pre1, rest):
                yield pre2, add1 + add2, del1 + del2, extra

    def _effect(self, pre: list[Lit], e: TAssign):
        if isinstance(e.target, RelValue):  # a relation: add or delete its atom
            atom = relation_atom(
                self.vocab, e.target.rel, tuple(map(self.scope.arg, e.target.args))
            )
            yield pre, ([atom] if e.value.value else []), ([] if e.value.value else [atom])
            return
        preds = self.vocab.of(e.target.prop)
        x = self.scope.arg(e.target.term)
        if e.target.prop.is_bool:
            truth = e.value.value
            value = Atom(preds.value, (x,))
            comp = Atom(preds.complement, (x,)) if preds.complement else None
            add, delete = ([value], [comp]) if truth else ([comp], [value])
            yield pre, [a for a in add if a], [d for d in delete if d]
            return
        new = (
            Atom(preds.none, (x,))
            if isinstance(e.value, NoneConst)
            else Atom(preds.value, (x, self.scope.arg(e.value.term)))
        )
        old = _known_value(pre, preds, x)
        if old is not None:
            yield pre, ([] if old == new else [new]), ([] if old == new else [old])
            return
        if preds.none is not None:
            none = Atom(preds.none, (x,))
            yield pre + [Lit(none)], ([] if none == new else [new]), ([] if none == new else [none])
        t = e.target.prop.value_type
        old_var = self.scope.temp("old", t)
        old_atom = Atom(preds.value, (x, old_var))
        yield pre + [Lit(old_atom)], [new], [old_atom]


def _known_value(pre: list[Lit], preds, x: str) -> Atom | None:
    for lit in pre:
        a = lit.atom
        if not lit.positive or not isinstance(a, Atom) or not a.args or a.args[0] != x:
            continue
        if a.pred == preds.value or (preds.none and a.pred == preds.none):
            return a
    return None


def _dedup(items: list) -> list:
    seen, out = set(), []
    for i in items:
        if i not in seen:
            seen.add(i)
            out.append(i)
    return out


__all__ = ["ActionLowering", "TooComplex"]
