"""Lowering entry point: a checked `Model` in, a `Lowered` problem (IR + provenance) out."""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field

from abpl.diagnostics import DiagnosticSink
from abpl.lower.actions import ActionLowering, TooComplex
from abpl.lower.analysis import analyse
from abpl.lower.costs import cost_variants, guard_costs
from abpl.lower.counting import CountingReport
from abpl.lower.goals import lower_goals
from abpl.lower.ir import Atom, CostTerm, Lit, Schema, Task
from abpl.lower.names import NameTable
from abpl.lower.relations import declare_relations
from abpl.lower.rewrite import canonical_members, sub_cond, sub_effect
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import ActionInfo, Const, Model, PropertyInfo


@dataclass(frozen=True)
class LowerOptions:
    symmetry: bool = True  # break the symmetry of interchangeable group members
    counting: bool = True  # count interchangeable members instead of naming them (counting.py)
    split: bool = True  # split actions with many independent witnesses (Areces et al. 2014)
    positive: bool = False  # no negative preconditions at all (`abpl compile --strips`)
    pairing: bool = True  # pair member classes an action uses up together (matching.py)
    # a domain that does not depend on the instance (`abpl compile` of several instances):
    # no parameter replaced by its only candidate object, no group member pinned
    general: bool = False
    fold: bool = True  # fold split parts that differ in one object into one schema (fold.py)


@dataclass
class Lowered:
    model: Model
    task: Task
    vocab: Vocabulary
    schemas: dict[str, Schema]
    fixed: dict[str, dict[str, str]]  # ABPL action -> symbol -> object (single-candidate params)
    notes: list[str] = field(default_factory=list)  # what the lowering did, for `--explain`
    counting: CountingReport = field(default_factory=CountingReport)

    def explain(self) -> list[str]:
        """What the lowering did, and why a group was not counted (`abpl compile --explain`)."""
        why = [f"group `{g}` not counted: {r}" for g, r in sorted(self.counting.ruled_out.items())]
        return self.notes + why

    def counted_groups(self) -> list[str]:
        """The groups represented by counts (`abpl solve --json`: `counted_groups`)."""
        return self.counting.counted_groups()

    def object_path(self, name: str) -> str:
        return self.task.provenance[name]


def lower_model(
    model: Model, sink: DiagnosticSink, options: LowerOptions = LowerOptions()
) -> Lowered | None:
    names = NameTable()
    type_names: dict[int, str] = {}
    types: dict[str, str | None] = {}
    for t in model.types.values():
        # ABPL's root type is PDDL's `object` (reserved in the table's type namespace)
        root = t is model.object_type
        type_names[id(t)] = "object" if root else names.fresh(t.name, t.name, kind="type")
    for t in model.types.values():
        types[type_names[id(t)]] = type_names[id(t.parent)] if t.parent else None
    vocab = Vocabulary(model, names, type_names)
    provenance: dict[str, str] = {}
    objects: dict[str, str] = {}
    for inst in model.all_instances():
        name = names.fresh(inst.path, origin=inst.path)
        vocab.object_names[id(inst)] = name
        objects[name] = type_names[id(inst.type)]
        provenance[name] = inst.path

    use = analyse(model)
    counts = Counter(p.name for p in use.props.values())
    for prop in use.props.values():
        vocab.declare_property(
            prop,
            id(prop) in use.nullable,
            id(prop) in use.complement,
            qualified=counts[prop.name] > 1,
        )
    init = _initial_state(model, vocab)
    init |= declare_relations(model, vocab)  # relations: predicates and facts (relations.py)

    notes: list[str] = []
    schemas: list[Schema] = []
    fixed: dict[str, dict[str, str]] = {}
    for action in model.actions.values():
        specialised, pinned = (action, {}) if options.general else _specialise(model, action, notes)
        fixed[action.name] = {sym: vocab.obj(c.instance) for sym, c in pinned.items()}
        try:
            made = ActionLowering(vocab, specialised, set(pinned)).schemas()
        except TooComplex as err:
            sink.report(
                "E0801",
                f"cannot lower action `{action.name}`: its precondition has "
                f"more than {err.args[0]} disjuncts",
                action.span,
                help="split the action into several actions",
            )
            continue
        if not made:
            notes.append(f"action `{action.name}` can never apply (its precondition is false)")
        elif not any(v.add or v.delete for v in made):
            notes.append(f"action `{action.name}` changes nothing: left out of the PDDL")
        # a variant without effects is a no-op, never needed in a plan (and PDDL readers such
        # as Fast Downward's want an `:effect`)
        made = cost_variants(vocab, model, action, made, fixed[action.name])  # costs.py
        schemas += [v for v in made if v.add or v.delete]
    # a binding whose cost has no value cannot apply; the domain of several instances
    # (`general`) must not depend on which tuples one instance gives
    guard_costs(vocab, schemas, init, always=options.general)

    goal_lits, goal_schemas, _ = lower_goals(vocab, list(model.goals.values()))
    if goal_lits is None:  # no disjunct can hold (an empty goal, in contrast, always holds)
        goal_lits = [Lit(Atom(vocab.extra("goal_impossible", ()), ()))]
        notes.append("the goal is false in every state: the problem is unsolvable")
    if goal_schemas:
        playing = vocab.extra("playing", ())
        reached = vocab.extra("goal_reached", ())
        init.add(Atom(playing, ()))
        for s in schemas:
            s.pre.append(Lit(Atom(playing, ())))
        for s in goal_schemas:
            s.pre.append(Lit(Atom(playing, ())))
            s.delete.append(Atom(playing, ()))
            s.add.append(Atom(reached, ()))
        goal_lits = [Lit(Atom(reached, ()))]
        schemas += goal_schemas
        notes.append("goals with free variables: checked by a final `reach_goal` action")

    task = Task(
        name=names.fresh("abpl_problem"),
        types=types,
        objects=objects,
        predicates=vocab.predicates,
        init=init | vocab.static_facts,
        goal=goal_lits,
        schemas=schemas,
        provenance=provenance,
    )
    lowered = Lowered(model, task, vocab, {}, fixed, notes)
    if options.split:
        from abpl.lower.split import split_schemas

        split_schemas(lowered)
    if options.counting:
        from abpl.lower.counting import count_groups

        lowered.counting = count_groups(lowered)
    if options.symmetry:
        from abpl.lower.symmetry import break_symmetry

        break_symmetry(lowered, frozenset(lowered.counted_groups()), options.pairing)
    if options.split and options.fold:
        from abpl.lower.fold import fold_chains

        fold_chains(lowered)
    if options.positive:
        from abpl.lower.positive import make_positive

        make_positive(lowered)
    _finish(lowered)
    return lowered


def _finish(lowered: Lowered) -> None:
    task = lowered.task
    for s in task.schemas:  # action names share the namespace of types, predicates, objects
        s.name = lowered.vocab.names.fresh(s.name)
    task.uses_costs = any(s.cost != 1 for s in task.schemas)
    read = {s.cost.func for s in task.schemas if isinstance(s.cost, CostTerm)}
    vocab = lowered.vocab
    task.functions = {f: ts for f, ts in vocab.functions.items() if f in read}
    task.numbers = {a: v for a, v in vocab.number_values.items() if a.pred in read}
    changed = {a.pred for s in task.schemas for a in s.add + s.delete}
    task.static = set(task.predicates) - changed
    lowered.schemas = {s.name: s for s in task.schemas}


def _specialise(model: Model, action: ActionInfo, notes: list[str]):
    """Substitute parameters that have exactly one candidate object, and pin the members of
    fully used concrete groups (see `rewrite.canonical_members`)."""
    subst, pinned = {}, {}
    for p in action.params:
        if p.count is None:
            cands = model.instances_of(p.type)
            if len(cands) == 1:
                v = p.vars()[0]
                subst[v] = pinned[p.name] = Const(cands[0], cands[0].path)
    pre = [sub_cond(c, subst) for c in action.pre]
    post = [sub_effect(e, subst) for e in action.post]
    pre, members = canonical_members(model, pre, post)
    if members:
        names = sorted((_term_text(m) for m in members), key=_natural)
        shown = ", ".join(names[:3]) + (f", ... ({len(names)} in all)" if len(names) > 3 else "")
        notes.append(
            f"action `{action.name}`: members of fully used groups pinned to their index ({shown})"
        )
        for m, c in members.items():
            pinned[_term_text(m)] = c
    if not subst and not members:
        return action, pinned
    return ActionInfo(action.name, action.params, pre, post, action.span), pinned


def _natural(text: str) -> tuple:
    import re

    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", text))


def _term_text(t) -> str:
    from abpl.sema.model import term_str

    return term_str(t)


def _initial_state(model: Model, vocab: Vocabulary) -> set[Atom]:
    init: set[Atom] = set()
    for inst in model.all_instances():
        x = vocab.obj(inst)
        for name, value in inst.values.items():
            prop: PropertyInfo = inst.type.member(name)
            preds = vocab.of(prop)
            if prop.is_bool:
                if value:
                    init.add(Atom(preds.value, (x,)))
                elif preds.complement:
                    init.add(Atom(preds.complement, (x,)))
            elif value is None:
                init.add(Atom(preds.none, (x,)))
            else:
                init.add(Atom(preds.value, (x, vocab.obj(value))))
    return init
