"""Action costs read from a static number: `action up(f1(Floor), f2(Floor)) cost
travel(f1, f2)` lowers to one variant per distinct value `c` of `travel`, each with the
static precondition `(travel_c ?f1 ?f2)` and the constant cost `c`. Every binding that has a
value grounds exactly one variant (a binding without a value grounds none), so the grounded
task is the same as with a numeric `(increase (total-cost) (travel ?f1 ?f2))`, and every
later pass (splitting, counting, symmetry, the writers) sees constant costs only."""

from __future__ import annotations

from dataclasses import replace

from abpl.lower.ir import Atom, Lit, Schema
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import ActionInfo, Model


def cost_variants(
    vocab: Vocabulary, model: Model, action: ActionInfo, made: list[Schema], fixed: dict
) -> list[Schema]:
    """`made` with constant costs: as declared, or one variant per value of the number."""
    if action.cost_number is None:
        return [_copy(s, [], action.cost) for s in made]
    num, params = action.cost_number
    by_value: dict[int, list[tuple[str, ...]]] = {}
    paths = {inst.path: inst for inst in model.all_instances()}
    for (num_id, args), value in sorted(model.number_values.items(), key=lambda kv: kv[1]):
        if num_id == id(num):
            by_value.setdefault(value, []).append(tuple(vocab.obj(paths[p]) for p in args))
    types = tuple(vocab.tname(t) for t in num.arg_types)
    preds = vocab.costs.setdefault(id(num), {})
    out: list[Schema] = []
    for value, tuples in sorted(by_value.items()):
        if value not in preds:
            preds[value] = vocab.extra(f"{num.name}_{value}", types)
            vocab.static_facts.update(Atom(preds[value], t) for t in tuples)
        for s in made:
            args = tuple(s.symbols.get(p) or fixed[p] for p in params)
            out.append(_copy(s, [Lit(Atom(preds[value], args))], value))
    return out


def _copy(s: Schema, extra: list[Lit], cost: int) -> Schema:
    return replace(
        s, pre=s.pre + extra, add=list(s.add), delete=list(s.delete), cost=cost, kinds=dict(s.kinds)
    )
