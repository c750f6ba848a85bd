"""Lowering goals. A goal without variables (after pinning canonical members and
substituting parameters that have one candidate) becomes the PDDL goal; otherwise the goals
become one bookkeeping action `reach_goal` (cost 0) that must come last."""

from __future__ import annotations

from abpl.lower.ir import Atom, Lit, Schema, consistent, is_var
from abpl.lower.literals import TRUE, LiteralLowering, product
from abpl.lower.nnf import nnf_all
from abpl.lower.rewrite import canonical_members, sub_cond
from abpl.lower.scope import Scope
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import Const, GoalInfo


def lower_goals(vocab: Vocabulary, goals: list[GoalInfo]):
    """Returns (goal literals, schemas, scope) where schemas is [] for a direct goal. The goal
    literals are None when the goals are false in every state ([] means always true)."""
    scope = Scope(vocab)
    group_params: list[list[str]] = []
    alts = TRUE
    for goal in goals:
        subst = {}
        for p in goal.params:
            for v in p.vars():
                cands = vocab.model.instances_of(v.type)
                if p.count is None and len(cands) == 1:
                    subst[v] = Const(cands[0], cands[0].path)
                else:
                    scope.declare(f"{goal.name}.{v.name}", v.type)
        conds = [sub_cond(c, subst) for c in goal.conds]
        conds, _ = canonical_members(vocab.model, conds, [])
        # parameters not substituted are scoped by goal name to keep goals apart
        renamed = {
            v: v.__class__(f"{goal.name}.{v.name}", v.type)
            for p in goal.params
            for v in p.vars()
            if v not in subst
        }
        conds = [sub_cond(c, renamed) for c in conds]
        for p in goal.params:
            if p.count is not None:
                group_params.append(
                    [
                        scope.symbols[f"{goal.name}.{v.name}"]
                        for v in p.vars()
                        if f"{goal.name}.{v.name}" in scope.symbols
                    ]
                )
        alts = product(alts, LiteralLowering(vocab, scope).tree(nnf_all(conds)))
    alts = [alt for alt in alts if consistent(alt)]
    if not alts:
        return None, [], scope
    closed = [scope.closure(alt, [], group_params) for alt in alts]
    if len(closed) == 1 and not closed[0][0]:
        _, static = closed[0]
        return [lit for lit in static + alts[0] if not _is_static_true(vocab, lit)], [], scope
    schemas = []
    for i, ((params, static), alt) in enumerate(zip(closed, alts)):
        schemas.append(
            Schema(
                name="reach_goal" if len(alts) == 1 else f"reach_goal__{i}",
                source="goal",
                params=[(v, scope.vars[v]) for v in params],
                pre=static + alt,
                add=[],
                delete=[],
                cost=0,
                symbols={s: v for s, v in scope.symbols.items() if v in params},
                kinds=dict(scope.kinds),
                bookkeeping=True,
            )
        )
    return [], schemas, scope


def _is_static_true(vocab: Vocabulary, lit: Lit) -> bool:
    a = lit.atom
    return (
        lit.positive
        and isinstance(a, Atom)
        and not any(is_var(x) for x in a.args)
        and a in vocab.static_facts
    )
