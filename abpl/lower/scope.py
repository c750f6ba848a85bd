"""Variables of one lowered action or goal: its parameters and the implicit ones.

A sub-object `leg.hole` of a parameter, and a symbolic group member `table_top.hole[0]`,
become implicit parameters tied to their base by a static relation; members of one group
picked by different indices are distinct.
"""

from __future__ import annotations

from itertools import combinations

from abpl.lower.ir import Atom, Eq, Lit, is_var
from abpl.lower.names import mangle
from abpl.lower.vocabulary import Vocabulary
from abpl.sema.model import Const, Deref, Member, ObjTerm, Sub, TypeInfo, Var, term_str


class Scope:
    def __init__(self, vocab: Vocabulary) -> None:
        self.vocab = vocab
        self.vars: dict[str, str] = {}  # variable -> PDDL type
        self.order: list[str] = []
        self.symbols: dict[str, str] = {}  # ABPL symbol (`leg[2]`, `table_top.hole[0]`) -> var
        self.kinds: dict[str, str] = {}  # symbol -> "param", "member" (a choice) or "part"
        self.constraints: dict[str, list[Lit]] = {}  # var -> static literals tying it down
        self._terms: dict[ObjTerm, str] = {}
        self._groups: dict[tuple, list[str]] = {}  # group key -> member vars
        self._fresh = 0
        self._declared_params: set[str] = set()

    def declare(self, symbol: str, t: TypeInfo, kind: str = "param") -> str:
        var = self._new_var(symbol, t)
        self.symbols[symbol] = var
        self.kinds[symbol] = kind
        return var

    def temp(self, hint: str, t: TypeInfo) -> str:
        self._fresh += 1
        return self._new_var(f"{hint}{self._fresh}", t)

    def _new_var(self, hint: str, t: TypeInfo) -> str:
        base = "?" + mangle(hint)
        var, n = base, 0
        while var in self.vars:
            n += 1
            var = f"{base}_{n}"
        self.vars[var] = self.vocab.tname(t)
        self.order.append(var)
        self.constraints.setdefault(var, [])
        return var

    def arg(self, term: ObjTerm) -> str:
        """The PDDL argument (variable or object) denoting `term`."""
        if isinstance(term, Var):
            return self.symbols[term.name]
        if isinstance(term, Const):
            return self.vocab.obj(term.instance)
        if term in self._terms:
            return self._terms[term]
        if isinstance(term, Deref):  # the referred object: a variable tied by the fluent
            base = self.arg(term.base)
            var = self.temp("ref", term.type)
            preds = self.vocab.of(term.prop)
            self.constraints[var].append(Lit(Atom(preds.value, (base, var))))
        elif isinstance(term, Sub):
            base = self.arg(term.base)
            if not is_var(base):
                inst = self._instance(base)
                return self.vocab.obj(inst.children[term.name])
            owner = term.base.type.member(term.name).owner
            var = self.declare(term_str(term), term.type, "part")
            pred = self.vocab.part(owner, term.name, term.type)
            self.constraints[var].append(Lit(Atom(pred, (base, var))))
        else:
            var = self._member(term)
        self._terms[term] = var
        return var

    def _member(self, term: Member) -> str:
        var = self.declare(term_str(term), term.type, "member")
        if term.base is None:
            members = self.vocab.model.groups[term.group]
            if len(members) != len(self.vocab.model.instances_of(term.type)) or any(
                m.type is not term.type for m in members
            ):
                pred = self.vocab.in_group(term.group, term.type)
                self.constraints[var].append(Lit(Atom(pred, (var,))))
            else:
                # the type has exactly the group's members: the variable's type says it all
                self.vars[var] = self.vocab.tname(term.type)
        else:
            base = self.arg(term.base)
            owner = term.base.type.member(term.group).owner
            pred = self.vocab.member(owner, term.group, term.type)
            self.constraints[var].append(Lit(Atom(pred, (base, var))))
        self._groups.setdefault(term.group_key(), []).append(var)
        return var

    def _instance(self, obj_name: str):
        for inst in self.vocab.model.all_instances():
            if self.vocab.obj(inst) == obj_name:
                return inst
        raise KeyError(obj_name)

    def distinct_groups(self, group_params: list[list[str]]) -> list[list[str]]:
        return [vs for vs in self._groups.values() if len(vs) > 1] + [
            vs for vs in group_params if len(vs) > 1
        ]

    def closure(
        self, lits: list[Lit], extra_args: list[str], group_params: list[list[str]]
    ) -> tuple[list[str], list[Lit]]:
        """The variables a variant needs, and the static and distinctness literals for them."""
        needed: list[str] = []

        def need(arg: str) -> None:
            if is_var(arg) and arg not in needed:
                needed.append(arg)
                for c in self.constraints.get(arg, []):
                    for a in _args(c):
                        need(a)

        for var in self.symbols.values():
            if var in self._declared_params:
                need(var)
        for lit in lits:
            for a in _args(lit):
                need(a)
        for a in extra_args:
            need(a)
        out = [c for v in needed for c in self.constraints.get(v, [])]
        for vs in self.distinct_groups(group_params):
            present = [v for v in vs if v in needed]
            out += [Lit(Eq(a, b), False) for a, b in combinations(present, 2)]
        ordered = [v for v in self.order if v in needed]
        return ordered, out

    def mark_params(self) -> None:
        """Everything declared so far is an ABPL parameter: always part of the signature."""
        self._declared_params = set(self.symbols.values())


def _args(lit: Lit) -> tuple[str, ...]:
    a = lit.atom
    return a.args if isinstance(a, Atom) else (a.left, a.right)
