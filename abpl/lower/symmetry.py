"""Breaking the symmetry of interchangeable group members.

Members of a group are interchangeable when their parts carry the same initial values (up
to renaming the member itself) and nothing outside refers to them: ABPL bodies can only
pick members symbolically, so permuting such members maps plans to plans of the same
length. We therefore may require that they are *first used in index order*: a schema that
binds a fresh member `c_k` needs `c_{k-1}` used already. Any plan can be renamed to meet
that, so solvability and the optimal plan length are kept.

Encoding (STRIPS, positive preconditions): `ready_T(x)` (dynamic; initially the first
member only) and `succ_T(x, y)`, `last_T(x)`, `outside_T(x)` (static), T the members' type:
classes of one type share the predicates, a chain each, so the domain names no group. Binding a member
needs it ready and makes its successor ready, so member k can be bound only after member
k-1 was. A schema with a variable `v` that can bind a member of class C becomes up to three
variants: v outside C; v ready with a successor; v ready and last. Each binding of the
original schema grounds exactly one variant, so the task grows by no more than the
successor facts.

Tracking is optional per schema: let "use" mean a binding by a tracked schema, and rename
the members of any plan by their first *tracked* use; the renamed plan is valid and meets
every constraint. So a schema that binds two members of a class at once (a team action
over `robot(Robot)[2]`), or only a part of a member, or is one link of a split action,
is simply left untracked.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from abpl.lower.bindings import candidates_of, static_facts
from abpl.lower.ir import Atom, Lit, Schema
from abpl.lower.matching import ClassInfo, pair_classes
from abpl.sema.model import Instance, TypeInfo


@dataclass
class MemberClass:
    group: str  # `ball`, `robby.gripper`
    members: list[Instance]


def interchangeable_classes(model) -> list[MemberClass]:
    referenced = _referenced_from_outside(model)
    # members named in an `init` block or by a concrete index (`leg[#2]`) in a body
    referenced |= {id(i) for i in model.all_instances() if i.path in model.distinguished}
    out: list[MemberClass] = []
    for name, members in model.all_groups():
        by_sig: dict[tuple, list[Instance]] = {}
        for m in members:
            if id(m) in referenced:
                continue
            by_sig.setdefault(_signature(m), []).append(m)
        out += [MemberClass(name, ms) for ms in by_sig.values() if len(ms) > 1]
    return out


def _signature(m: Instance) -> tuple:
    inside = {id(i): i.path[len(m.path) :] for i in m.subtree()}
    sig = []
    for i in m.subtree():
        rel = i.path[len(m.path) :]
        for prop, value in sorted(i.values.items()):
            if isinstance(value, Instance):
                value = ("self", inside[id(value)]) if id(value) in inside else value.path
            sig.append((rel, i.type.name, prop, value))
    return tuple(sig)


def _referenced_from_outside(model) -> set[int]:
    """Group members (by id) that some object outside their own subtree refers to."""
    owner: dict[int, Instance] = {}
    for inst in model.all_instances():
        if inst.group is not None:
            for part in inst.subtree():
                owner[id(part)] = inst
    out: set[int] = set()
    for inst in model.all_instances():
        for value in inst.values.values():
            if isinstance(value, Instance) and id(value) in owner:
                m = owner[id(value)]
                if not any(p is inst for p in m.subtree()):
                    out.add(id(m))
    return out


def break_symmetry(lowered, skip: frozenset[str] = frozenset(), pairing: bool = True) -> None:
    """`skip`: groups the counting lowering replaced (their members are no objects any more);
    `pairing`: pair classes that an action uses up together (abpl/lower/matching.py)."""
    vocab, task = lowered.vocab, lowered.task
    by_name: dict[str, TypeInfo] = {
        vocab.type_names[id(t)]: t for t in lowered.model.types.values()
    }
    applied = []
    static = static_facts(task)
    classes = [
        (cls, _class_info(task, vocab, by_name, static, cls))
        for cls in interchangeable_classes(lowered.model)
        if cls.group not in skip
    ]
    paired = pair_classes(lowered, [info for _, info in classes], static) if pairing else set()
    for kind in _by_type(vocab, [cls for cls, _ in classes if cls.group not in paired]):
        # the variants made for earlier kinds are new schemas: look again
        info = _class_info(task, vocab, by_name, static_facts(task), kind.merged)
        members = set(info.members)
        binders = {
            name: [v for v, objs in cands.items() if objs & members]
            for name, cands in info.candidates.items()
        }
        if not any(len(vs) == 1 and _trackable(s) for s, vs in zip(task.schemas, binders.values())):
            continue
        _apply(lowered, kind, members, binders, info.candidates)
        applied += [
            f"{cls.group}: {len(cls.members)} interchangeable members "
            f"({cls.members[0].path} ... {cls.members[-1].path})"
            for cls in kind.classes
        ]
    if applied:
        lowered.notes.append("symmetry broken (first use in index order) for " + "; ".join(applied))


@dataclass
class _Kind:
    """The classes whose members share a type: one set of order predicates, named after the
    type (`ready_gripper`), with one chain per class, so the domain names no instance."""

    type_name: str
    classes: list[MemberClass]

    @property
    def merged(self) -> MemberClass:
        return MemberClass(self.type_name, [m for c in self.classes for m in c.members])


def _by_type(vocab, classes: list[MemberClass]) -> list[_Kind]:
    kinds: dict[str, _Kind] = {}
    for cls in classes:
        name = vocab.tname(_common_type(cls.members))
        kinds.setdefault(name, _Kind(name, [])).classes.append(cls)
    return list(kinds.values())


def _class_info(task, vocab, by_name, static, cls: MemberClass) -> ClassInfo:
    candidates = {
        s.name: {
            v: candidates_of(task, by_name, static, s, v, t)
            for v, t in s.params
            if t in by_name and _can_bind(by_name[t], cls.members)
        }
        for s in task.schemas
    }
    members = tuple(vocab.obj(m) for m in cls.members)
    return ClassInfo(cls.group, members, vocab.tname(_common_type(cls.members)), candidates)


def _can_bind(var_type: TypeInfo, members: list[Instance]) -> bool:
    return any(m.type.is_subtype_of(var_type) for m in members)


def _trackable(s: Schema) -> bool:
    # the parts of a split action only look for witnesses: not worth a variant each
    return s.completes and not s.bookkeeping


def _apply(lowered, kind: _Kind, members: set[str], binders, candidates) -> None:
    vocab, task = lowered.vocab, lowered.task
    tname = kind.type_name
    # the binding variable may have a supertype of the members' (`part(Insert)` binding a
    # `Leg`), so the predicates it appears in take any object
    root = vocab.tname(lowered.model.object_type)
    ready = vocab.extra(f"ready_{tname}", (root,))
    succ = vocab.extra(f"succ_{tname}", (root, tname))
    last = vocab.extra(f"last_{tname}", (root,))
    for cls in kind.classes:  # one chain a class: each is ordered on its own
        names = [vocab.obj(m) for m in cls.members]
        task.init |= {Atom(ready, (names[0],)), Atom(last, (names[-1],))}
        task.init |= {Atom(succ, (a, b)) for a, b in zip(names, names[1:])}
    outside = None
    outsiders: set[str] = set()
    out: list[Schema] = []
    for s in task.schemas:
        vs = binders[s.name]
        if len(vs) != 1 or not _trackable(s):
            out.append(s)  # untracked: see the module docstring
            continue
        v = vs[0]
        others = candidates[s.name][v] - members
        if others:
            if outside is None:
                outside = vocab.extra(f"outside_{tname}", (root,))
            outsiders |= others
            out.append(_variant(s, "o", [Lit(Atom(outside, (v,)))]))
        nxt = _fresh_var(s, "?next")
        out.append(
            _variant(
                s,
                "r",
                [Lit(Atom(ready, (v,))), Lit(Atom(succ, (v, nxt)))],
                add=[Atom(ready, (nxt,))],
                extra=[(nxt, tname)],
            )
        )
        out.append(_variant(s, "l", [Lit(Atom(ready, (v,))), Lit(Atom(last, (v,)))]))
    if outside is not None:  # only the objects an `o` variant can bind
        task.init |= {Atom(outside, (o,)) for o in outsiders}
    task.schemas[:] = out


def _common_type(members: list[Instance]) -> TypeInfo:
    t = members[0].type
    while not all(m.type.is_subtype_of(t) for m in members):
        t = t.parent
    return t


def _fresh_var(s: Schema, base: str) -> str:
    taken = {v for v, _ in s.params}
    var, n = base, 0
    while var in taken:
        n += 1
        var = f"{base}{n}"
    return var


def _variant(s: Schema, tag: str, pre: list[Lit], add=(), delete=(), extra=()) -> Schema:
    return replace(
        s,
        name=f"{s.name}__{tag}",
        params=list(s.params) + list(extra),
        pre=list(s.pre) + pre,
        add=list(s.add) + list(add),
        delete=list(s.delete) + list(delete),
    )
