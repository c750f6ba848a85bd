"""Folding runs of split parts that differ in one object into one lifted schema.

Splitting `flip_table(robot(Robot)[2], leg(Leg)[N], table_top)` (abpl/lower/split.py)
gives one part per witness: part i finds a leg whose hole is attached to
`table_top.hole[i]`. The N parts are the same schema with a different constant, chained by
N nullary stage predicates: N schemas and N predicates that carry the instance's size, which
Fast Downward's translator pays for per schema (invariant synthesis, the Datalog program).

A run of k >= 3 consecutive parts that are equal up to renaming their variables and one
object c_1 ... c_k (at the same places in each) becomes three schemas over a variable ?c:
`first` (the run's entry stage, `first(?c)`), `next` and `last`, with the static order
`first(c_1)`, `next(c_i, c_i+1)`, `last(c_k)` and a fluent `at(?c)` ("c is the witness to
find next"). Each grounding of a folded schema is exactly one of the original parts (with
its successor named), so the reachable states and plans are those of the chain, step for
step; lifting reads each part's ABPL symbols from the object ?c is bound to.
"""

from __future__ import annotations

import re
from dataclasses import replace

from abpl.lower.ir import Atom, Eq, Folded, Lit, Schema, is_var

MIN_RUN = 3  # shorter runs stay as they are (folding them saves nothing)


def fold_chains(lowered) -> None:
    task = lowered.task
    schemas = task.schemas
    out: list[Schema] = []
    renamed: dict[str, str] = {}  # the stage after a run takes the name of its first inner one
    i = 0
    while i < len(schemas):
        run = _run_from(task, schemas, i)
        if len(run) >= MIN_RUN:
            folded = _fold(lowered, run)
            if folded is not None:
                out += folded
                renamed[run[-1].add[0].pred] = run[0].add[0].pred
                i += len(run)
                continue
        out.append(schemas[i])
        i += 1
    task.schemas[:] = [_renamed(s, renamed) for s in out] if renamed else out
    for old, new in renamed.items():  # `flip_table_stage_64` is `flip_table_stage_1` now
        task.predicates[new] = task.predicates.pop(old)


def _renamed(s: Schema, renamed: dict[str, str]) -> Schema:
    def atom(a: Atom) -> Atom:
        return Atom(renamed[a.pred], a.args) if a.pred in renamed else a

    def lit(x: Lit) -> Lit:
        return Lit(atom(x.atom), x.positive) if isinstance(x.atom, Atom) else x

    return replace(
        s,
        pre=[lit(x) for x in s.pre],
        add=[atom(a) for a in s.add],
        delete=[atom(a) for a in s.delete],
    )


def _stage(s: Schema) -> tuple[str, str] | None:
    """(before, after) stage predicates of a leading part of a split action."""
    if s.completes or s.bookkeeping or s.counted is not None or s.folded is not None:
        return None
    if len(s.add) != 1 or len(s.delete) != 1 or s.add[0].args or s.delete[0].args:
        return None
    before = s.delete[0]
    if Lit(before) not in s.pre:
        return None
    return before.pred, s.add[0].pred


def _template(s: Schema) -> tuple[tuple, list[str]]:
    """The part with variables renamed by position and objects blanked, and its objects."""
    rename = {v: f"?{k}" for k, (v, _) in enumerate(s.params)}
    before = s.delete[0]
    lits, objects = [], []
    for lit in s.pre:
        if lit.atom == before:
            continue
        args = _lit_args(lit)
        shape = []
        for a in args:
            if is_var(a):
                shape.append(rename[a])
            else:
                shape.append("#")
                objects.append(a)
        head = "=" if isinstance(lit.atom, Eq) else lit.atom.pred
        lits.append((lit.positive, head, tuple(shape)))
    key = (s.source, tuple(t for _, t in s.params), tuple(lits), s.cost)
    return key, objects


def _lit_args(lit: Lit) -> tuple[str, ...]:
    a = lit.atom
    return (a.left, a.right) if isinstance(a, Eq) else a.args


def _run_from(task, schemas: list[Schema], i: int) -> list[Schema]:
    """The longest run of chained parts from `schemas[i]` that share one template."""
    first = _stage(schemas[i])
    if first is None:
        return []
    key, _ = _template(schemas[i])
    run = [schemas[i]]
    after = first[1]
    for s in schemas[i + 1 :]:
        stage = _stage(s)
        if stage is None or stage[0] != after or _template(s)[0] != key:
            break
        run.append(s)
        after = stage[1]
    # the inner stages must belong to the run alone (split makes them so; check anyway)
    inner = {_stage(s)[1] for s in run[:-1]}
    for s in schemas:
        if any(s is r for r in run):
            continue
        used = {a.pred for a in s.add + s.delete} | {
            lit.atom.pred for lit in s.pre if isinstance(lit.atom, Atom)
        }
        if used & inner or any(a.pred in inner for a in task.goal if isinstance(a, Atom)):
            return []
    return run


def _fold(lowered, run: list[Schema]) -> list[Schema] | None:
    task, vocab = lowered.task, lowered.vocab
    vectors = [_template(s)[1] for s in run]
    varying = [j for j in range(len(vectors[0])) if len({v[j] for v in vectors}) > 1]
    if not varying:
        return None
    values = []
    for v in vectors:
        chosen = {v[j] for j in varying}
        if len(chosen) != 1:
            return None  # two objects vary in one part: not a chain over one object
        values.append(chosen.pop())
    if len(set(values)) != len(values) or len({task.objects.get(c) for c in values}) != 1:
        return None
    ctype = task.objects[values[0]]
    head = run[0]
    names = _common_names(run)
    rename = dict(zip((v for v, _ in head.params), names))
    base = _group_name(task, values[0])
    cvar = _fresh(f"?{base}", set(names))
    dvar = _fresh(f"?{base}_next", set(names) | {cvar})
    varying_set = set(varying)

    pre, k = [], 0
    before = head.delete[0]
    for lit in head.pre:
        if lit.atom == before:
            continue
        args = []
        for a in _lit_args(lit):
            if is_var(a):
                args.append(rename[a])
            else:
                args.append(cvar if k in varying_set else a)
                k += 1
        if isinstance(lit.atom, Eq):
            pre.append(Lit(Eq(args[0], args[1]), lit.positive))
        else:
            pre.append(Lit(Atom(lit.atom.pred, tuple(args)), lit.positive))

    tag = f"{head.source}_{base}"
    first = vocab.extra(f"{tag}_first", (ctype,))
    nxt = vocab.extra(f"{tag}_next", (ctype, ctype))
    last = vocab.extra(f"{tag}_last", (ctype,))
    at = vocab.extra(f"{tag}_at", (ctype,))
    task.init.add(Atom(first, (values[0],)))
    task.init.add(Atom(last, (values[-1],)))
    task.init |= {Atom(nxt, (a, b)) for a, b in zip(values, values[1:])}

    symbols = {
        c: {
            sym: rename[dict(zip((v for v, _ in s.params), (v for v, _ in head.params)))[var]]
            for sym, var in s.symbols.items()
        }
        for c, s in zip(values, run)
    }
    kinds: dict[str, str] = {}
    for s in run:
        kinds.update(s.kinds)
    params = [(rename[v], t) for v, t in head.params]
    folded = Folded(cvar, symbols)
    entry, exit_ = Atom(before.pred, ()), run[-1].add[0]

    def part(name: str, lits: list[Lit], delete: Atom, add: Atom, extra) -> Schema:
        return replace(
            head,
            name=name,
            params=params + extra,
            pre=lits + pre,
            add=[add],
            delete=[delete],
            symbols={},
            kinds=dict(kinds),
            folded=folded,
        )

    for s in run[1:-1]:  # the inner stages are gone with the parts (the first is reused)
        del task.predicates[s.add[0].pred]
    c_at, d_at = Atom(at, (cvar,)), Atom(at, (dvar,))
    step = [Lit(Atom(nxt, (cvar, dvar)))]
    lowered.notes.append(
        f"action `{head.source}`: {len(run)} split parts that differ only in "
        f"{lowered.object_path(values[0])} ... {lowered.object_path(values[-1])} folded into 3"
    )
    return [
        part(
            f"{head.source}__{base}_first",
            [Lit(entry), Lit(Atom(first, (cvar,)))] + step,
            entry,
            d_at,
            [(cvar, ctype), (dvar, ctype)],
        ),
        part(
            f"{head.source}__{base}", [Lit(c_at)] + step, c_at, d_at, [(cvar, ctype), (dvar, ctype)]
        ),
        part(
            f"{head.source}__{base}_last",
            [Lit(c_at), Lit(Atom(last, (cvar,)))],
            c_at,
            exit_,
            [(cvar, ctype)],
        ),
    ]


def _common_names(run: list[Schema]) -> list[str]:
    """Variable names for the folded schema: the first part's, without the index that
    tells the parts apart (`?leg_0` ... `?leg_63` become `?leg`) where that stays unique."""
    columns = list(zip(*([v for v, _ in s.params] for s in run)))
    out: list[str] = []
    for col in columns:
        name = col[0]
        if len(set(col)) > 1:
            stripped = {re.sub(r"_\d+(?=_|$)", "", v) for v in col}
            if len(stripped) == 1:
                name = stripped.pop()
        out.append(name if name not in out else col[0])
    if len(set(out)) != len(out):
        return [v for v, _ in run[0].params]
    return out


def _group_name(task, obj: str) -> str:
    """`table_top.hole[1]` -> `table_top_hole`: the group the varying object belongs to."""
    path = task.provenance.get(obj, obj)
    name = re.sub(r"\[\d+\]$", "", path)
    return re.sub(r"[^0-9a-z_]", "_", name.lower()).strip("_") or "x"


def _fresh(base: str, taken: set[str]) -> str:
    var, n = base, 0
    while var in taken:
        n += 1
        var = f"{base}{n}"
    return var
