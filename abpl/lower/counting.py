"""Counting interchangeable group members instead of naming them (bagged representations,
after Riddle, Douglas, Barley and Franco, ICAPS 2016).

A group qualifies when its members are interchangeable (the symmetry analysis) and every
atom of the STRIPS task mentions at most one of them (a member with its parts). A member's
*state* is then the set of atoms that mention it or its parts, written `*` and `*.hole`:
`(at * rooma)`, and a reference from outside, `(carrying left *)`, is part of the referred
member's state. The task
keeps, instead of the members, how many of them are in each reachable state:
`count_C(state, n)`, with state and number objects and a static `next_count(n, n+1)`. A schema
that binds a member becomes a *move* (from state s to s', with a static table of the allowed
(s, s', other arguments)), or a *stay* when the member's state does not change.
Every rule that rules a group out is recorded; docs/lowering.md has the soundness argument.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from itertools import product

from abpl.lower.ir import Atom, CostTerm, CountedStep, Eq, Lit, Schema, is_var
from abpl.lower.symmetry import interchangeable_classes

STAR = "*"  # the counted member, inside a member state
MAX_STATES = 512  # more reachable member states than this: not worth counting
MAX_GROUNDINGS = 20_000  # bindings of the other arguments of one schema, per member state
# ground atoms of the new predicates over their argument types (what unified-planning's
# PDDL writer enumerates); a larger encoding costs more to write than counting saves
MAX_ENCODING = 50_000
# ground operators a planner may instantiate: a move takes a member from one count and adds it
# to another, so it grounds over both counts (N + 1)**2 times per pair of states; past this
# the named encoding with symmetry breaking is the smaller task (a group of 1,000 members
# would otherwise ground billions of operators)
MAX_OPERATORS = 2_000_000


@dataclass(frozen=True)
class CountedGroup:
    group: str  # `ball`, `robby.gripper`
    members: tuple[str, ...]  # object names, in index order
    units: tuple[tuple[tuple[str, str], ...], ...]  # per member: (place, object), `*.hole`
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
                    "its members are not interchangeable (different initial values, "
                    "referred to from outside in the initial state, or named in an `init` "
                    "block or by a concrete index `[#i]`)"
                )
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
    return [(n, ms) for n, ms in model.all_groups() if len(ms) > 1]


def _args(lit: Lit) -> tuple[str, ...]:
    a = lit.atom
    return a.args if isinstance(a, Atom) else (a.left, a.right)


def _is_place(arg: str) -> bool:
    return arg.startswith(STAR)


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
            self.type = vocab.names.fresh("count", kind="type")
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
    places: dict[str, str]  # the parameters bound to the member or its parts -> their place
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
        # a member with its parts is one unit; `place` names a part inside it (`*.hole`)
        self.units: list[dict[str, str]] = []
        self.owner: dict[str, int] = {}
        self.place: dict[str, str] = {}
        for i, m in enumerate(members):
            unit = {}
            for part in m.subtree():
                obj, place = self.vocab.obj(part), STAR + part.path[len(m.path) :]
                unit[place] = obj
                self.owner[obj], self.place[obj] = i, place
            self.units.append(unit)
        self.set = set(self.owner)
        self.place_types = {p: self.task.objects[o] for p, o in self.units[0].items()}
        self.member_types = set(self.place_types.values())
        self.entangled = entangled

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
        for m in sorted(self.set):
            if m in self.entangled:
                raise _RuledOut(
                    f"`{self._path(m)}` appears in the member states of the counted group "
                    f"`{self.entangled[m]}`"
                )
        changed = {a.pred for s in self.task.schemas for a in s.add + s.delete}
        self.static = set(self.task.predicates) - changed
        self.functional = {p.value for p in self.vocab.props.values() if not p.prop.is_bool}
        self.binders = [b for s in self.task.schemas for b in self._binders(s)]
        self.initial_atoms = self._initial()
        self.goal_rest, self.goal = self._goal()
        self._reach()
        self._check_size()
        return self

    def _check_size(self) -> None:
        size = self._encoding_size()
        if size > MAX_ENCODING:
            raise _RuledOut(
                f"its counted encoding would have at least {size:,} possible ground atoms "
                f"(more than {MAX_ENCODING:,}: {len(self.states)} member states)"
            )
        operators = self._operator_estimate()
        if operators > MAX_OPERATORS:
            raise _RuledOut(
                f"its counted encoding could ground {operators:,} operators (more than "
                f"{MAX_OPERATORS:,}: {len(self.members)} members, {len(self.states)} states)"
            )

    def _operator_estimate(self) -> int:
        n_states, n_counts = len(self.states), len(self.members) + 1
        total = 0
        for b in self.binders:
            others = 1
            for d in b.domains:
                others *= len(d)
            total += (n_states * n_states * n_counts * n_counts if b.moves else 0) * others
            total += (n_states * n_counts if b.stays else 0) * others
        return total

    def _encoding_size(self) -> int:
        n_states, n_counts = len(self.states), len(self.members) + 1
        size = 2 * n_states * n_counts  # count_C and fits_C
        for b in self.binders:
            others = 1
            for d in b.domains:
                others *= len(d)
            size += (n_states * n_states if b.moves else 0) * others
            size += (n_states if b.stays else 0) * others
        return size

    def _plain_objects(self, t: str) -> bool:
        """Whether type `t` has objects outside the group's units."""
        return any(o not in self.set and self._below(ot, t) for o, ot in self.task.objects.items())

    def _binders(self, s: Schema) -> list[_Binder]:
        """One binder per way of placing the schema's member parameters in a member."""
        who = "the goal" if s.source == "goal" else f"action `{s.source}`"
        consts = {a for lit in s.pre for a in _args(lit)} | {
            a for atom in s.add + s.delete for a in atom.args
        }
        term = s.cost.args if isinstance(s.cost, CostTerm) else ()
        named = sorted((consts | set(term)) & self.set)
        if named:
            raise _RuledOut(f"{who} names member `{self._path(named[0])}` concretely")
        vs = [v for v, t in s.params if self._binds(t) and self._may_be_member(s, v)]
        if not vs:
            return []
        if set(vs) & set(term):
            raise _RuledOut(f"{who} reads its cost from a static number of a member")
        types = dict(s.params)
        if len(vs) > 1 and not self._one_unit(s, vs):
            raise _RuledOut(
                f"{who} binds {len(vs)} members of the group at once (a team action, or "
                "members in different roles)"
            )
        pre = [lit for lit in s.pre if set(vs) & set(_args(lit))]
        add = [a for a in s.add if set(vs) & set(a.args)]
        delete = [a for a in s.delete if set(vs) & set(a.args)]
        others: list[str] = []
        mentioned = [x for lit in pre for x in _args(lit)] + [
            x for a in add + delete for x in a.args
        ]
        for x in mentioned:
            if is_var(x) and x not in vs and x not in others:
                others.append(x)
        domains = [  # a static literal keeps them off the group (`_may_be_member`)
            sorted(
                o
                for o, t in self.task.objects.items()
                if o not in self.set and self._below(t, types[x])
            )
            for x in others
        ]
        size = 1
        for d in domains:
            size *= len(d)
        if size > MAX_GROUNDINGS:
            raise _RuledOut(f"{who} has more than {MAX_GROUNDINGS} bindings per member state")
        keep = all(self._plain_objects(types[v]) for v in vs)
        options = [[p for p, t in self.place_types.items() if self._below(t, types[v])] for v in vs]
        return [
            _Binder(s, dict(zip(vs, places)), pre, add, delete, others, domains, keep)
            for places in product(*options)
        ]

    def _one_unit(self, s: Schema, vs: list[str]) -> bool:
        """The member parameters are tied together by static literals among themselves whose
        predicates never relate a member to another object: then in every binding they are
        all one member and its parts, or (for the plain schema) all outside the group."""
        parent = {v: v for v in vs}
        closed = {
            p
            for p in self.static
            if all(
                all(x in self.set for x in a.args) or not any(x in self.set for x in a.args)
                for a in self.task.init
                if a.pred == p
            )
        }

        def find(v: str) -> str:
            while parent[v] != v:
                v = parent[v]
            return v

        for lit in s.pre:
            a = lit.atom
            if lit.positive and isinstance(a, Atom) and a.pred in closed:
                inside = [x for x in a.args if x in parent]
                if len(inside) == len(a.args):
                    for x, y in zip(inside, inside[1:]):
                        parent[find(x)] = find(y)
        return len({find(v) for v in vs}) == 1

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

    def _abstract(self, atom: Atom) -> tuple[int | None, Atom]:
        """The member an atom mentions (None: none) and the atom in that member's terms."""
        hit = {self.owner[x] for x in atom.args if x in self.set}
        if not hit:
            return None, atom
        if len(hit) > 1:
            raise _RuledOut(f"its members refer to each other ({atom})")
        return hit.pop(), Atom(atom.pred, tuple(self.place.get(x, x) for x in atom.args))

    def _initial(self) -> dict[str, frozenset[Atom]]:
        atoms: dict[str, set[Atom]] = {m: set() for m in self.members}
        for a in self.task.init:
            i, abstract = self._abstract(a)
            if i is not None:
                atoms[self.members[i]].add(abstract)
        return {m: frozenset(s) for m, s in atoms.items()}

    def _goal(self) -> tuple[list[Lit], frozenset[Lit]]:
        rest: list[Lit] = []
        per: dict[str, set[Lit]] = {m: set() for m in self.members}
        for lit in self.task.goal:
            if not {x for x in _args(lit) if x in self.set}:
                rest.append(lit)
                continue
            if isinstance(lit.atom, Eq):
                raise _RuledOut("the goal compares members")
            i, abstract = self._abstract(lit.atom)
            per[self.members[i]].add(Lit(abstract, lit.positive))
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
                if len(self.states) % 16 == 0:  # the encoding only grows: give up early
                    self._check_size()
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

    def capacity(self, state: frozenset[Atom]) -> int:
        """How many members can be in `state` at once: one if an outside object's reference
        property points into it (`(carrying left *)`: left carries one ball), else all."""
        for a in state:
            if a.pred in self.functional and not _is_place(a.args[0]):
                if any(_is_place(x) for x in a.args[1:]):
                    return 1
        return len(self.members)

    def mentioned(self) -> set[str]:
        out = {x for s in self.states for a in s for x in a.args if not _is_place(x)}
        for b in self.binders:
            out |= {x for _, _, vs in b.moves for x in vs} | {x for _, vs in b.stays for x in vs}
        return out

    # ---- rewriting the task ----
    def apply(self, numbers: _Numbers) -> CountedGroup:
        task, vocab = self.task, self.vocab
        nums = numbers.upto(len(self.members))
        tag = self.name.replace(".", "_")
        # the domain's names follow the members' type (`count_ball`), not the group
        kind = task.objects[self.members[0]]
        stype = vocab.names.fresh(f"state_{kind}", kind="type")
        task.types[stype] = None
        names = [vocab.names.fresh(f"{tag}_s{i}") for i in range(len(self.states))]
        descriptions = [_describe(s) for s in self.states]
        for obj, text in zip(names, descriptions):
            task.objects[obj] = stype
            task.provenance[obj] = f"<{self.name} in state {text}>"
        count = vocab.extra(f"count_{kind}", (stype, numbers.type))
        fits = vocab.extra(f"fits_{kind}", (stype, numbers.type))
        for i, st in enumerate(self.states):
            task.init |= {Atom(fits, (names[i], n)) for n in nums[: self.capacity(st) + 1]}
        tally = [self.initial.count(i) for i in range(len(self.states))]
        task.init = {a for a in task.init if not any(x in self.set for x in a.args)}
        task.init |= {Atom(count, (names[i], nums[k])) for i, k in enumerate(tally)}
        for obj in self.set:
            del task.objects[obj]
        replaced: dict[int, list[_Binder]] = {}
        for b in self.binders:
            replaced.setdefault(id(b.schema), []).append(b)
        out: list[Schema] = []
        for s in task.schemas:
            bs = replaced.get(id(s))
            if bs is None:
                out.append(s)
                continue
            if bs[0].keep_plain:
                out.append(s)
            for k, b in enumerate(bs):
                tables = (stype, names, count, fits, numbers)
                out += self._counted(b, f"_{k}" if len(bs) > 1 else "", *tables)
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
            tuple(tuple(sorted(u.items())) for u in self.units),
            tuple(self.paths),
            tuple(names),
            tuple(descriptions),
            tuple(self.initial),
        )

    def _counted(
        self, b: _Binder, suffix: str, stype: str, names, count: str, fits: str, numbers
    ) -> list[Schema]:
        task, vocab, s = self.task, self.vocab, b.schema
        types = dict(s.params)
        kept = [(v, t) for v, t in s.params if v not in b.places]
        bound = tuple(b.places.items())
        taken = {v for v, _ in s.params}

        def var(hint: str) -> str:
            v, n = f"?{hint}", 0
            while v in taken:
                n += 1
                v = f"?{hint}{n}"
            taken.add(v)
            return v

        pre_rest = [lit for lit in s.pre if not set(b.places) & set(_args(lit))]
        add_rest = [a for a in s.add if not set(b.places) & set(a.args)]
        del_rest = [a for a in s.delete if not set(b.places) & set(a.args)]
        symbols = {k: v for k, v in s.symbols.items() if v not in b.places}
        ctype, nxt = numbers.type, numbers.next
        xtypes = tuple(types[x] for x in b.others)
        out: list[Schema] = []
        if b.moves:
            table = vocab.extra(f"move_{s.name}{suffix}", (stype, stype, *xtypes))
            task.init |= {Atom(table, (names[i], names[j], *vs)) for i, j, vs in b.moves}
            src, dst = var("from_state"), var("to_state")
            k, k1, j, j1 = var("n_from"), var("n_from_less"), var("n_to"), var("n_to_more")
            out.append(
                replace(
                    s,
                    name=f"{s.name}__count{suffix}",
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
                        Lit(Atom(fits, (src, k))),  # capacities bound the grounding
                        Lit(Atom(fits, (dst, j1))),
                    ],
                    add=add_rest + [Atom(count, (src, k1)), Atom(count, (dst, j1))],
                    delete=del_rest + [Atom(count, (src, k)), Atom(count, (dst, j))],
                    symbols=symbols,
                    counted=CountedStep(s, bound, self.name, tuple(v for v, _ in kept), True),
                )
            )
        if b.stays and (add_rest or del_rest or s.bookkeeping):
            table = vocab.extra(f"stay_{s.name}{suffix}", (stype, *xtypes))
            task.init |= {Atom(table, (names[i], *vs)) for i, vs in b.stays}
            at, k, k1 = var("state"), var("n"), var("n_less")
            out.append(
                replace(
                    s,
                    name=f"{s.name}__count_stay{suffix}",
                    params=kept + [(at, stype), (k, ctype), (k1, ctype)],
                    pre=pre_rest
                    + [
                        Lit(Atom(table, (at, *b.others))),
                        Lit(Atom(count, (at, k))),
                        Lit(Atom(nxt, (k1, k))),
                        Lit(Atom(fits, (at, k))),
                    ],
                    add=add_rest,
                    delete=del_rest,
                    symbols=symbols,
                    counted=CountedStep(s, bound, self.name, tuple(v for v, _ in kept), False),
                )
            )
        return out


def _ground(atom: Atom, env: dict[str, str]) -> Atom:
    return Atom(atom.pred, tuple(env.get(x, x) for x in atom.args))


def _step(b: _Binder, state: frozenset[Atom], values: dict[str, str]) -> frozenset[Atom] | None:
    """The member's state after `b` with these other arguments, or None if it cannot apply."""
    env = {**b.places, **values}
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
