"""Splitting actions with many independent witnesses (after Areces et al., ICAPS 2014).

A team action such as `flip_table(robot(Robot)[2], leg(Leg)[N], table_top)` asks for N
legs, each attached to its own hole. Grounded at once that is N^N candidate bindings. The
legs are independent *witnesses*: variables that no effect mentions and that no literal
ties to another group of variables. Such a schema becomes a chain: one part per witness
group (binding only that group), then a final part with the effects. A lock `idle` keeps
the chain uninterrupted; the parts before the last cost 0, so plan cost (and with an
optimal planner, the number of ABPL steps) is unchanged. Lifting merges the chain back into
one recipe step.

Distinctness literals between witnesses are dropped where other literals imply them: two
variables whose parts hold different constant values of one reference property are
different objects.
"""

from __future__ import annotations

from dataclasses import replace

from abpl.lower.ir import Atom, Eq, Lit, Schema, cost_vars, is_var

GROUNDING_LIMIT = 20_000  # split a schema whose witnesses would ground more bindings than this


def split_schemas(lowered) -> None:
    task, vocab = lowered.task, lowered.vocab
    functional = {p.value for p in vocab.props.values() if not p.prop.is_bool}
    structural = set(vocab.structure.values())
    out: list[Schema] = []
    chained: set[int] = set()
    idle = None
    for s in task.schemas:
        if s.bookkeeping:
            out.append(s)
            continue
        pre = _drop_implied_distinctness(s.pre, functional, structural)
        core, witnesses = _components(s, pre)
        if (
            len(witnesses) < 2
            or _groundings(task, s, witnesses, pre, structural) <= GROUNDING_LIMIT
        ):
            out.append(s)
            continue
        if idle is None:
            idle = vocab.extra("idle", ())
        parts = _chain(vocab, s, pre, core, witnesses, idle)
        chained.update(id(p) for p in parts)
        out += parts
        lowered.notes.append(
            f"action `{s.source}` split into {len(parts)} parts "
            f"({len(witnesses)} independent witness groups)"
        )
    if idle is None:
        return
    task.init.add(Atom(idle, ()))
    for s in out:
        if id(s) not in chained:
            s.pre.append(Lit(Atom(idle, ())))
    if not any(s.bookkeeping for s in out):
        task.goal.append(Lit(Atom(idle, ())))
    task.schemas[:] = out


def _vars(lit: Lit) -> list[str]:
    a = lit.atom
    args = a.args if isinstance(a, Atom) else (a.left, a.right)
    return [x for x in args if is_var(x)]


def _drop_implied_distinctness(
    pre: list[Lit], functional: set[str], structural: set[str]
) -> list[Lit]:
    owner_of: dict[str, str] = {}  # part variable -> the variable it is a part of
    for lit in pre:
        a = lit.atom
        if lit.positive and isinstance(a, Atom) and a.pred in structural and len(a.args) == 2:
            owner_of[a.args[1]] = a.args[0]
    values: dict[str, set[tuple[str, str]]] = {}  # var -> {(pred, constant)} of it or its parts
    for lit in pre:
        a = lit.atom
        if (
            lit.positive
            and isinstance(a, Atom)
            and a.pred in functional
            and len(a.args) == 2
            and not is_var(a.args[1])
        ):
            x = a.args[0]
            while x is not None:
                values.setdefault(x, set()).add((a.pred, a.args[1], a.args[0]))
                x = owner_of.get(x)
    out = []
    for lit in pre:
        a = lit.atom
        if not lit.positive and isinstance(a, Eq) and _differ(values, a.left, a.right):
            continue
        out.append(lit)
    return out


def _differ(values, x: str, y: str) -> bool:
    """Some functional property of corresponding parts of x and y holds different constants."""
    for pred, cx, px in values.get(x, ()):
        for pred2, cy, py in values.get(y, ()):
            if pred == pred2 and cx != cy and _same_path(px, x, py, y):
                return True
    return False


def _same_path(px: str, x: str, py: str, y: str) -> bool:
    # parts named after their owner (`?leg_0_hole` of `?leg_0`) correspond when suffixes match
    return px[len(x) :] == py[len(y) :]


def _components(s: Schema, pre: list[Lit]) -> tuple[set[str], list[set[str]]]:
    parent = {v: v for v, _ in s.params}

    def find(v: str) -> str:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    for lit in pre:
        vs = _vars(lit)
        for a, b in zip(vs, vs[1:]):
            parent[find(a)] = find(b)
    # the cost term's variables stay with the effects (the last part carries the cost)
    effect_vars = {x for a in s.add + s.delete for x in a.args if is_var(x)} | set(
        cost_vars(s.cost)
    )
    groups: dict[str, set[str]] = {}
    for v, _ in s.params:
        groups.setdefault(find(v), set()).add(v)
    core: set[str] = set()
    witnesses: list[set[str]] = []
    for g in groups.values():
        if g & effect_vars:
            core |= g
        else:
            witnesses.append(g)
    witnesses.sort(key=lambda g: min(_order(s, v) for v in g))
    return core, witnesses


def _order(s: Schema, v: str) -> int:
    return [p for p, _ in s.params].index(v)


def _groundings(
    task, s: Schema, witnesses: list[set[str]], pre: list[Lit], structural: set[str]
) -> int:
    """A rough count of the bindings of all witnesses together (parts follow their owner)."""
    determined = {
        lit.atom.args[1]
        for lit in pre
        if lit.positive
        and isinstance(lit.atom, Atom)
        and lit.atom.pred in structural
        and len(lit.atom.args) == 2
    }
    types = dict(s.params)
    total = 1
    for g in witnesses:
        for v in g:
            if v not in determined:
                total *= max(1, _objects_of_type(task, types[v]))
    return total


def _objects_of_type(task, type_name: str) -> int:
    def below(t: str | None) -> bool:
        while t is not None:
            if t == type_name:
                return True
            t = task.types.get(t)
        return False

    return sum(1 for t in task.objects.values() if below(t))


def _chain(
    vocab, s: Schema, pre: list[Lit], core: set[str], witnesses: list[set[str]], idle: str
) -> list[Schema]:
    stages = [vocab.extra(f"{s.name}_stage_{i}", ()) for i in range(len(witnesses))]
    parts: list[Schema] = []
    for i, group in enumerate(witnesses):
        lits = [lit for lit in pre if _vars(lit) and set(_vars(lit)) <= group]
        before = Atom(idle, ()) if i == 0 else Atom(stages[i - 1], ())
        parts.append(
            replace(
                s,
                name=f"{s.name}__w{i}",
                params=[(v, t) for v, t in s.params if v in group],
                pre=[Lit(before)] + lits,
                add=[Atom(stages[i], ())],
                delete=[before],
                cost=0,
                symbols={k: v for k, v in s.symbols.items() if v in group},
                completes=False,
            )
        )
    core_lits = [lit for lit in pre if not _vars(lit) or set(_vars(lit)) <= core]
    last = Atom(stages[-1], ())
    parts.append(
        replace(
            s,
            name=f"{s.name}__do",
            params=[(v, t) for v, t in s.params if v in core],
            pre=[Lit(last)] + core_lits,
            add=list(s.add) + [Atom(idle, ())],
            delete=list(s.delete) + [last],
            cost=s.cost,
            symbols={k: v for k, v in s.symbols.items() if v in core},
            completes=True,
        )
    )
    return parts
