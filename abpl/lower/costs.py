"""Action costs read from a static number: `action up(f1(Floor), f2(Floor)) cost
travel(f1, f2)` lowers, as an IPC domain is written, to one schema whose effect is
`(increase (total-cost) (travel ?f1 ?f2))` (`Schema.cost` is a `CostTerm`), with
`(travel ?f1 ?f2 - floor) - number` among the domain's functions and `(= (travel f1 f2) 6)`
in the problem's init (`Task.numbers`).

A binding whose tuple has no value cannot apply. When the number is not given for every
tuple of its argument types, and no static precondition of the schema already confines the
binding to tuples that have a value (elevators' `above(f1, f2)`), the schema also gets the
static precondition `(has_travel ?f1 ?f2)` (Fast Downward's translator, for one, stops on
an undefined function value). A domain for several instances always has the guard: it
must not depend on which tuples one instance gives."""

from __future__ import annotations

from dataclasses import replace
from math import prod

from abpl.lower.ir import Atom, CostTerm, Lit, Schema, is_var
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import ActionInfo, Model


def cost_variants(
    vocab: Vocabulary, model: Model, action: ActionInfo, made: list[Schema], fixed: dict
) -> list[Schema]:
    """`made` with the action's cost: a constant, or a term of its static number."""
    if action.cost_number is None:
        return [_copy(s, action.cost) for s in made]
    num, params = action.cost_number
    func = _function(vocab, model, num)
    out = []
    for s in made:
        args = tuple(s.symbols.get(p) or fixed[p] for p in params)
        out.append(_copy(s, CostTerm(func, args)))
    return out


def guard_costs(
    vocab: Vocabulary, schemas: list[Schema], init: set[Atom], always: bool = False
) -> None:
    """Give each schema whose cost term may be undefined the `has_<number>` precondition
    (in place; with `always`, every schema with a cost term: a domain for several
    instances); see the module docstring."""
    changed = {a.pred for s in schemas for a in s.add + s.delete}
    facts: dict[str, list[tuple[str, ...]]] = {}
    for atom in init | vocab.static_facts:
        if atom.pred not in changed:
            facts.setdefault(atom.pred, []).append(atom.args)
    defined: dict[str, set[tuple[str, ...]]] = {}
    for atom in vocab.number_values:
        defined.setdefault(atom.pred, set()).add(atom.args)
    guards: dict[str, str] = {}
    for s in schemas:
        term = s.cost
        if not isinstance(term, CostTerm):
            continue
        have = defined.get(term.func, set())
        if not always and (
            term.func in vocab.total_functions
            or any(_confines(lit, term, facts, have) for lit in s.pre)
        ):
            continue
        if term.func not in guards:
            guards[term.func] = vocab.extra(f"has_{term.func}", vocab.functions[term.func])
            vocab.static_facts.update(Atom(guards[term.func], t) for t in have)
        s.pre.append(Lit(Atom(guards[term.func], term.args)))


def _confines(
    lit: Lit, term: CostTerm, facts: dict[str, list[tuple[str, ...]]], have: set[tuple]
) -> bool:
    """Whether the static precondition `lit` holds only for bindings whose `term` is defined."""
    atom = lit.atom
    if not lit.positive or not isinstance(atom, Atom) or atom.pred not in facts:
        return False
    if any(is_var(a) and a not in atom.args for a in term.args):
        return False
    for fact in facts[atom.pred]:
        env: dict[str, str] = {}
        if any(
            (env.setdefault(a, v) != v) if is_var(a) else a != v for a, v in zip(atom.args, fact)
        ):
            continue  # the fact does not match the literal's objects (it never holds for it)
        if tuple(env.get(a, a) for a in term.args) not in have:
            return False
    return True


def _function(vocab: Vocabulary, model: Model, num) -> str:
    """The PDDL function of a static number (declared once, with its values)."""
    if id(num) in vocab.number_functions:
        return vocab.number_functions[id(num)]
    types = tuple(vocab.tname(t) for t in num.arg_types)
    func = vocab.names.fresh(num.name)
    vocab.number_functions[id(num)] = func
    vocab.functions[func] = types
    paths = {inst.path: inst for inst in model.all_instances()}
    count = 0
    for (num_id, args), value in model.number_values.items():
        if num_id == id(num):
            vocab.number_values[Atom(func, tuple(vocab.obj(paths[p]) for p in args))] = value
            count += 1
    if count == prod(len(model.instances_of(t)) for t in num.arg_types):
        vocab.total_functions.add(func)
    return func


def _copy(s: Schema, cost: int | CostTerm) -> Schema:
    return replace(
        s, pre=list(s.pre), add=list(s.add), delete=list(s.delete), cost=cost, kinds=dict(s.kinds)
    )
