"""The predicates of a lowered problem, and what each one means in ABPL terms.

- a bool property `p` of type T:     `p(x - T)`; its complement `not_p(x)` only where a
  condition tests `p == False` without `!`/`!=` (no negative preconditions otherwise);
- a reference property `p` (values R): `p(x - T, v - R)` for `x.p == v`, and `p_none(x)` for
  `x.p == None` when the property can be None;
- structure (static): `part_T_name(x, sub)`, `member_T_group(x, m)`, `in_group(m)`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.lower.ir import Atom
from abpl.lower.names import NameTable
from abpl.sema.model import BOOL, Instance, Model, PropertyInfo, TypeInfo


@dataclass
class PropertyPredicates:
    prop: PropertyInfo
    value: str  # p(x) for bool, p(x, v) for references
    none: str | None = None
    complement: str | None = None


@dataclass
class Vocabulary:
    model: Model
    names: NameTable
    type_names: dict[int, str]
    predicates: dict[str, tuple[str, ...]] = field(default_factory=dict)
    props: dict[int, PropertyPredicates] = field(default_factory=dict)
    structure: dict[tuple, str] = field(default_factory=dict)
    static_facts: set[Atom] = field(default_factory=set)
    object_names: dict[int, str] = field(default_factory=dict)
    relations: dict[int, str] = field(default_factory=dict)  # id(RelationInfo) -> predicate
    # static numbers read by costs (costs.py): id(NumberInfo) -> PDDL function, the
    # functions' argument types, their values, and those given for every tuple
    number_functions: dict[int, str] = field(default_factory=dict)
    functions: dict[str, tuple[str, ...]] = field(default_factory=dict)
    number_values: dict[Atom, int] = field(default_factory=dict)
    total_functions: set[str] = field(default_factory=set)

    def tname(self, t: TypeInfo) -> str:
        return self.type_names[id(t)]

    def obj(self, inst: Instance) -> str:
        return self.object_names[id(inst)]

    def declare_property(
        self, prop: PropertyInfo, nullable: bool, complement: bool, qualified: bool
    ) -> None:
        base = f"{prop.owner.name}_{prop.name}" if qualified else prop.name
        owner = self.tname(prop.owner)
        if prop.value_type == BOOL:
            preds = PropertyPredicates(prop, self._new(base, (owner,)))
            if complement:
                preds.complement = self._new(f"not_{base}", (owner,))
        else:
            preds = PropertyPredicates(prop, self._new(base, (owner, self.tname(prop.value_type))))
            if nullable:
                preds.none = self._new(f"{base}_none", (owner,))
        self.props[id(prop)] = preds

    def of(self, prop: PropertyInfo) -> PropertyPredicates:
        return self.props[id(prop)]

    def part(self, owner: TypeInfo, name: str, sub_type: TypeInfo) -> str:
        key = ("part", id(owner), name)
        if key not in self.structure:
            pred = self._new(f"part_{owner.name}_{name}", (self.tname(owner), self.tname(sub_type)))
            self.structure[key] = pred
            for inst in self.model.instances_of(owner):
                if name in inst.children:
                    self.static_facts.add(
                        Atom(pred, (self.obj(inst), self.obj(inst.children[name])))
                    )
        return self.structure[key]

    def member(self, owner: TypeInfo, group: str, member_type: TypeInfo) -> str:
        key = ("member", id(owner), group)
        if key not in self.structure:
            pred = self._new(
                f"member_{owner.name}_{group}", (self.tname(owner), self.tname(member_type))
            )
            self.structure[key] = pred
            for inst in self.model.instances_of(owner):
                for m in inst.groups.get(group, []):
                    self.static_facts.add(Atom(pred, (self.obj(inst), self.obj(m))))
        return self.structure[key]

    def in_group(self, group: str, member_type: TypeInfo) -> str:
        key = ("in", group)
        if key not in self.structure:
            pred = self._new(f"in_{group}", (self.tname(member_type),))
            self.structure[key] = pred
            for m in self.model.groups[group]:
                self.static_facts.add(Atom(pred, (self.obj(m),)))
        return self.structure[key]

    def extra(self, wanted: str, arg_types: tuple[str, ...]) -> str:
        """A bookkeeping predicate (goal reached, symmetry order, ...)."""
        return self._new(wanted, arg_types)

    def _new(self, wanted: str, arg_types: tuple[str, ...]) -> str:
        name = self.names.fresh(wanted)
        self.predicates[name] = arg_types
        return name
