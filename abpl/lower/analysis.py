"""What the lowering must know before it names predicates: which reference properties can
be None, and which bool properties are tested for False without a source negation."""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.lower.nnf import literals, nnf_all
from abpl.sema.model import BoolConst, Model, NoneConst, PropertyInfo, PropValue


@dataclass
class PropertyUse:
    nullable: set[int] = field(default_factory=set)
    complement: set[int] = field(default_factory=set)
    props: dict[int, PropertyInfo] = field(default_factory=dict)


def analyse(model: Model) -> PropertyUse:
    use = PropertyUse()
    for t in model.types.values():
        for m in t.members.values():
            if isinstance(m, PropertyInfo):
                use.props[id(m)] = m
    for inst in model.all_instances():
        for name, value in inst.values.items():
            prop = inst.type.member(name)
            if value is None and not prop.is_bool:
                use.nullable.add(id(prop))
    conds = [a.pre for a in model.actions.values()] + [g.conds for g in model.goals.values()]
    for cs in conds:
        for rel in literals(nnf_all(cs)):
            _note(rel, use)
    for a in model.actions.values():
        for e in a.post:
            if isinstance(e.value, NoneConst):
                use.nullable.add(id(e.target.prop))
    return use


def _note(rel, use: PropertyUse) -> None:
    left, right = rel.left, rel.right
    if not isinstance(left, PropValue):
        left, right = right, left
    if not isinstance(left, PropValue) or not left.prop.is_bool:
        return
    if isinstance(right, BoolConst) and rel.equal and right.value is False:
        use.complement.add(id(left.prop))
    elif isinstance(right, PropValue) and rel.equal:
        use.complement.update((id(left.prop), id(right.prop)))
