"""Counting interchangeable group members instead of naming them (bagged representations,
after Riddle, Douglas, Barley and Franco, ICAPS 2016).

A group qualifies when its members are interchangeable (the symmetry analysis), have no
parts, and every atom of the STRIPS task mentions at most one of them. A member's *state* is
then the set of atoms that mention it, with the member written `*`: `(at * rooma)`, and a
reference from outside, `(carrying left *)`, is part of the referred member's state. The task
keeps, instead of the members, how many of them are in each reachable state:
`count_C(state, n)`, with state and number objects and a static `next_count(n, n+1)`. A schema
that binds a member becomes a *move* (from state s to s', with a static table of the allowed
(s, s', other arguments)), or a *stay* when the member's state does not change.
Every rule that rules a group out is recorded; docs/lowering.md has the soundness argument.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from itertools import product

from abpl.lower.ir import Atom, CountedStep, Eq, Lit, Schema, is_var
from abpl.lower.symmetry import interchangeable_classes

STAR = "*"  # the counted member, inside a member state
MAX_STATES = 512  # more reachable member states than this: not worth counting
MAX_GROUNDINGS = 20_000  # bindings of the other arguments of one schema, per member state


@dataclass(frozen=True)
class CountedGroup:
    group: str  # `ball`, `robby.gripper`
    members: tuple[str, ...]  # object names, in index order
    paths: tuple[str, ...]  # their ABPL paths
    states: tuple[str, ...]  # state object names
    descriptions: tuple[str, ...]  # the atoms of each state, for people
    initial: tuple[int, ...]  # each member's initial state (index into `states`)


@dataclass
class CountingReport:
    counted: list[CountedGroup] = field(default_factory=list)
    ruled_out: dict[str, str] = field(default_factory=dict)  # group -> the rule that ruled it out

    def counted_groups(self) -> list[str]:
        return [g.group for g in self.counted]

    def explain(self) -> list[str]:
        out = [
            f"group `{g.group}` counted: {len(g.members)} members, {len(g.states)} reachable "
            f"member states ({'; '.join(g.descriptions[:4])}"
            f"{'; ...' if len(g.states) > 4 else ''})"
            for g in self.counted
        ]
        out += [f"group `{g}` not counted: {why}" for g, why in sorted(self.ruled_out.items())]
        return out


class _RuledOut(Exception):
    """A group does not qualify; the message says which rule."""


def count_groups(lowered) -> CountingReport:
    """Replace every qualifying group's members by counts, in place; larger groups first."""
    report = CountingReport()
    classes: dict[str, list] = {}
    for cls in interchangeable_classes(lowered.model):
        classes.setdefault(cls.group, []).append(cls)
    numbers = _Numbers(lowered)
    entangled: dict[str, str] = {}  # object -> the counted group whose states mention it
    for name, members in sorted(_groups(lowered.model), key=lambda g: -len(g[1])):
        try:
            found = classes.get(name, [])
            if len(found) != 1 or len(found[0].members) != len(members):
                raise _RuledOut(
                    "its members are not interchangeable (different initial values, or "
                    "referred to from outside in the initial state)"
                )
            if any(m.children or m.groups for m in members):
                raise _RuledOut("its members have parts (counting covers members without parts)")
            plan = _Analysis(lowered, name, members, entangled).run()
        except _RuledOut as why:
            report.ruled_out[name] = str(why)
            continue
        report.counted.append(plan.apply(numbers))
        for obj in plan.mentioned():
            entangled.setdefault(obj, name)
    if report.counted:
        lowered.notes.extend(report.explain()[: len(report.counted)])
    return report


def _groups(model) -> list[tuple[str, list]]:
    out = list(model.groups.items())
    for inst in model.all_instances():
        out += [(f"{inst.path}.{g}", ms) for g, ms in inst.groups.items()]
    return [(n, ms) for n, ms in out if len(ms) > 1]


def _args(lit: Lit) -> tuple[str, ...]:
    a = lit.atom
    return a.args if isinstance(a, Atom) else (a.left, a.right)


def _abstract(atom: Atom, member: str) -> Atom:
    return Atom(atom.pred, tuple(STAR if x == member else x for x in atom.args))


class _Numbers:
    """The number objects `n0 ... nK` and `next_count`, shared by all counted groups."""

    def __init__(self, lowered) -> None:
        self.lowered = lowered
        self.type: str | None = None
        self.next: str | None = None
        self.objects: list[str] = []

    def upto(self, k: int) -> list[str]:
        task, vocab = self.lowered.task, self.lowered.vocab
        if self.type is None:
            self.type = vocab.names.fresh("count")
            task.types[self.type] = None
            self.next = vocab.extra("next_count", (self.type, self.type))
        while len(self.objects) <= k:
            obj = vocab.names.fresh(f"n{len(self.objects)}")
            task.objects[obj] = self.type
            task.provenance[obj] = f"<count {len(self.objects)}>"
            if self.objects:
                task.init.add(Atom(self.next, (self.objects[-1], obj)))
            self.objects.append(obj)
        return self.objects[: k + 1]


@dataclass
class _Binder:
    schema: Schema
    var: str  # the parameter that binds a member
    pre: list[Lit]  # literals about the member
    add: list[Atom]
    delete: list[Atom]
    others: list[str]  # other variables those literals mention
    domains: list[list[str]]
    keep_plain: bool  # the parameter can also bind objects that are not members
    moves: list[tuple[int, int, tuple[str, ...]]] = field(default_factory=list)
    stays: list[tuple[int, tuple[str, ...]]] = field(default_factory=list)


class _Analysis:
    """Whether one group qualifies, and its reachable member states and transitions."""

    def __init__(self, lowered, name: str, members: list, entangled: dict[str, str]) -> None:
        self.lowered, self.task, self.vocab = lowered, lowered.task, lowered.vocab
        self.name = name
        self.members = [self.vocab.obj(m) for m in members]
        self.paths = [m.path for m in members]
        self.set = set(self.members)
        self.entangled = entangled
        self.member_types = {self.task.objects[m] for m in self.members}

    def _below(self, t: str | None, ancestor: str) -> bool:
        while t is not None:
            if t == ancestor:
                return True
            t = self.task.types.get(t)
        return False

    def _binds(self, t: str) -> bool:
        return any(self._below(mt, t) for mt in self.member_types)

    def _path(self, obj: str) -> str:
        return self.task.provenance.get(obj, obj)

    def run(self) -> _Analysis:
        for m in self.members:
            if m in self.entangled:
                raise _RuledOut(
                    f"`{self._path(m)}` appears in the member states of the counted group "
                    f"`{self.entangled[m]}`"
                )
        changed = {a.pred for s in self.task.schemas for a in s.add + s.delete}
        self.static = set(self.task.predicates) - changed
        self.binders = [b for s in self.task.schemas if (b := self._binder(s)) is not None]
        self.initial_atoms = self._initial()
        self.goal_rest, self.goal = self._goal()
        self._reach()
        return self

    def _binder(self, s: Schema) -> _Binder | None:
        who = "the goal" if s.source == "goal" else f"action `{s.source}`"
        consts = {a for lit in s.pre for a in _args(lit)} | {
            a for atom in s.add + s.delete for a in atom.args
        }
        named = sorted(consts & self.set)
        if named:
            raise _RuledOut(f"{who} names member `{self._path(named[0])}` concretely")
        vs = [v for v, t in s.params if self._binds(t) and self._may_be_member(s, v)]
        if not vs:
            return None
        if len(vs) > 1:
            raise _RuledOut(
                f"{who} binds {len(vs)} members of the group at once (a team action, or "
                "members in different roles)"
            )
        v = vs[0]
        pre = [lit for lit in s.pre if v in _args(lit)]
        add = [a for a in s.add if v in a.args]
        delete = [a for a in s.delete if v in a.args]
        others: list[str] = []
        for x in [x for lit in pre for x in _args(lit)] + [x for a in add + delete for x in a.args]:
            if is_var(x) and x != v and x not in others:
                others.append(x)
        types = dict(s.params)
        domains = [
            sorted(o for o, t in self.task.objects.items() if self._below(t, types[x]))
            for x in others
        ]
        size = 1
        for d in domains:
            size *= len(d)
        if size > MAX_GROUNDINGS:
            raise _RuledOut(f"{who} has more than {MAX_GROUNDINGS} bindings per member state")
        keep = any(
            o not in self.set and self._below(t, types[v]) for o, t in self.task.objects.items()
        )
        return _Binder(s, v, pre, add, delete, others, domains, keep)

    def _may_be_member(self, s: Schema, v: str) -> bool:
        """False when a static literal of `s` keeps `v` off the members (`?leg_hole` is
        `part_leg_hole(?leg, ?leg_hole)`, never a hole of the table top)."""
        for lit in s.pre:
            a = lit.atom
            if not lit.positive or not isinstance(a, Atom) or a.pred not in self.static:
                continue
            for i, x in enumerate(a.args):
                if x == v and not any(
                    b.pred == a.pred and b.args[i] in self.set for b in self.task.init
                ):
                    return False
        return True

    def _initial(self) -> dict[str, frozenset[Atom]]:
        atoms: dict[str, set[Atom]] = {m: set() for m in self.members}
        for a in self.task.init:
            hit = {x for x in a.args if x in self.set}
            if not hit:
                continue
            if len(hit) > 1:
                raise _RuledOut(f"its members refer to each other ({a})")
            m = hit.pop()
            atoms[m].add(_abstract(a, m))
        return {m: frozenset(s) for m, s in atoms.items()}

    def _goal(self) -> tuple[list[Lit], frozenset[Lit]]:
        rest: list[Lit] = []
        per: dict[str, set[Lit]] = {m: set() for m in self.members}
        for lit in self.task.goal:
            hit = {x for x in _args(lit) if x in self.set}
            if not hit:
                rest.append(lit)
                continue
            if len(hit) > 1 or isinstance(lit.atom, Eq):
                raise _RuledOut("the goal relates members to each other")
            m = hit.pop()
            per[m].add(Lit(_abstract(lit.atom, m), lit.positive))
        shapes = {frozenset(g) for g in per.values()}
        if len(shapes) > 1:
            raise _RuledOut("the goal asks different things of different members")
        return rest, shapes.pop()

    def _reach(self) -> None:
        self.states: list[frozenset[Atom]] = []
        index: dict[frozenset[Atom], int] = {}

        def intern(s: frozenset[Atom]) -> int:
            if s not in index:
                if len(self.states) >= MAX_STATES:
                    raise _RuledOut(f"its members have more than {MAX_STATES} reachable states")
                index[s] = len(self.states)
                self.states.append(s)
                work.append(s)
            return index[s]

        work: list[frozenset[Atom]] = []
        for m in self.members:
            intern(self.initial_atoms[m])
        self.initial = [index[self.initial_atoms[m]] for m in self.members]
        while work:
            s = work.pop()
            i = index[s]
            for b in self.binders:
                for values in product(*b.domains):
                    after = _step(b, s, dict(zip(b.others, values)))
                    if after is None:
                        continue
                    j = intern(after)
                    if i == j:
                        b.stays.append((i, values))
                    else:
                        b.moves.append((i, j, values))

    def mentioned(self) -> set[str]:
        out = {x for s in self.states for a in s for x in a.args if x != STAR}
        for b in self.binders:
            out |= {x for _, _, vs in b.moves for x in vs} | {x for _, vs in b.stays for x in vs}
        return out

    # ---- rewriting the task ----
    def apply(self, numbers: _Numbers) -> CountedGroup:
        task, vocab = self.task, self.vocab
        nums = numbers.upto(len(self.members))
        tag = self.name.replace(".", "_")
        stype = vocab.names.fresh(f"state_{tag}")
        task.types[stype] = None
        names = [vocab.names.fresh(f"{tag}_s{i}") for i in range(len(self.states))]
        descriptions = [_describe(s) for s in self.states]
        for obj, text in zip(names, descriptions):
            task.objects[obj] = stype
            task.provenance[obj] = f"<{self.name} in state {text}>"
        count = vocab.extra(f"count_{tag}", (stype, numbers.type))
        tally = [self.initial.count(i) for i in range(len(self.states))]
        task.init = {a for a in task.init if not any(x in self.set for x in a.args)}
        task.init |= {Atom(count, (names[i], nums[k])) for i, k in enumerate(tally)}
        for m in self.members:
            del task.objects[m]
        replaced = {id(b.schema): b for b in self.binders}
        out: list[Schema] = []
        for s in task.schemas:
            b = replaced.get(id(s))
            if b is None:
                out.append(s)
                continue
            if b.keep_plain:
                out.append(s)
            out += self._counted(b, stype, names, count, numbers)
        task.schemas[:] = out
        goal = list(self.goal_rest)
        if self.goal:
            happy = [i for i, s in enumerate(self.states) if _satisfies(s, self.goal)]
            goal += [
                Lit(Atom(count, (names[i], nums[0])))
                for i in range(len(self.states))
                if i not in happy
            ]
            if len(happy) == 1:
                goal.append(Lit(Atom(count, (names[happy[0]], nums[-1]))))
        task.goal[:] = goal
        return CountedGroup(
            self.name,
            tuple(self.members),
            tuple(self.paths),
            tuple(names),
            tuple(descriptions),
            tuple(self.initial),
        )

    def _counted(self, b: _Binder, stype: str, names, count: str, numbers) -> list[Schema]:
        task, vocab, s = self.task, self.vocab, b.schema
        types = dict(s.params)
        kept = [(v, t) for v, t in s.params if v != b.var]
        taken = {v for v, _ in s.params}

        def var(hint: str) -> str:
            v, n = f"?{hint}", 0
            while v in taken:
                n += 1
                v = f"?{hint}{n}"
            taken.add(v)
            return v

        pre_rest = [lit for lit in s.pre if b.var not in _args(lit)]
        add_rest = [a for a in s.add if b.var not in a.args]
        del_rest = [a for a in s.delete if b.var not in a.args]
        symbols = {k: v for k, v in s.symbols.items() if v != b.var}
        ctype, nxt = numbers.type, numbers.next
        xtypes = tuple(types[x] for x in b.others)
        out: list[Schema] = []
        if b.moves:
            table = vocab.extra(f"move_{s.name}", (stype, stype, *xtypes))
            task.init |= {Atom(table, (names[i], names[j], *vs)) for i, j, vs in b.moves}
            src, dst = var("from_state"), var("to_state")
            k, k1, j, j1 = var("n_from"), var("n_from_less"), var("n_to"), var("n_to_more")
            out.append(
                replace(
                    s,
                    name=f"{s.name}__count",
                    params=kept
                    + [(src, stype), (dst, stype)]
                    + [(x, ctype) for x in (k, k1, j, j1)],
                    pre=pre_rest
                    + [
                        Lit(Atom(table, (src, dst, *b.others))),
                        Lit(Atom(count, (src, k))),
                        Lit(Atom(nxt, (k1, k))),
                        Lit(Atom(count, (dst, j))),
                        Lit(Atom(nxt, (j, j1))),
                    ],
                    add=add_rest + [Atom(count, (src, k1)), Atom(count, (dst, j1))],
                    delete=del_rest + [Atom(count, (src, k)), Atom(count, (dst, j))],
                    symbols=symbols,
                    counted=CountedStep(s, b.var, self.name, tuple(v for v, _ in kept), True),
                )
            )
        if b.stays and (add_rest or del_rest or s.bookkeeping):
            table = vocab.extra(f"stay_{s.name}", (stype, *xtypes))
            task.init |= {Atom(table, (names[i], *vs)) for i, vs in b.stays}
            at, k, k1 = var("state"), var("n"), var("n_less")
            out.append(
                replace(
                    s,
                    name=f"{s.name}__count_stay",
                    params=kept + [(at, stype), (k, ctype), (k1, ctype)],
                    pre=pre_rest
                    + [
                        Lit(Atom(table, (at, *b.others))),
                        Lit(Atom(count, (at, k))),
                        Lit(Atom(nxt, (k1, k))),
                    ],
                    add=add_rest,
                    delete=del_rest,
                    symbols=symbols,
                    counted=CountedStep(s, b.var, self.name, tuple(v for v, _ in kept), False),
                )
            )
        return out


def _ground(atom: Atom, env: dict[str, str]) -> Atom:
    return Atom(atom.pred, tuple(env.get(x, x) for x in atom.args))


def _step(b: _Binder, state: frozenset[Atom], values: dict[str, str]) -> frozenset[Atom] | None:
    """The member's state after `b` with these other arguments, or None if it cannot apply."""
    env = {b.var: STAR, **values}
    for lit in b.pre:
        a = lit.atom
        if isinstance(a, Eq):
            if (env.get(a.left, a.left) == env.get(a.right, a.right)) != lit.positive:
                return None
        elif (_ground(a, env) in state) != lit.positive:
            return None
    gone = {_ground(a, env) for a in b.delete}
    return frozenset((state - gone) | {_ground(a, env) for a in b.add})


def _satisfies(state: frozenset[Atom], goal: frozenset[Lit]) -> bool:
    return all((lit.atom in state) == lit.positive for lit in goal)


def _describe(state: frozenset[Atom]) -> str:
    return "{" + " ".join(sorted(str(a) for a in state)) + "}"
