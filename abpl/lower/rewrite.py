"""Rewrites of typed conditions before lowering: substituting terms, and canonical members.

Both keep the meaning of the action or goal; see `canonical_members` for the argument.
"""

from __future__ import annotations

from abpl.sema.model import (
    Const,
    Deref,
    Member,
    Model,
    ObjTerm,
    ObjValue,
    PropValue,
    RelValue,
    Sub,
    TAnd,
    TAssign,
    TCompare,
    TCond,
    TExists,
    TNot,
    TValue,
    Var,
)


def sub_term(t: ObjTerm, m: dict[ObjTerm, ObjTerm]) -> ObjTerm:
    if t in m:
        return m[t]
    if isinstance(t, Sub):
        base = sub_term(t.base, m)
        if isinstance(base, Const) and t.name in base.instance.children:
            child = base.instance.children[t.name]
            return Const(child, child.path)
        return Sub(base, t.name, t.type)
    if isinstance(t, Member) and t.base is not None:
        return Member(sub_term(t.base, m), t.group, t.index, t.type, t.size)
    if isinstance(t, Deref):
        return Deref(sub_term(t.base, m), t.prop, t.name, t.type)
    return t


def sub_value(v: TValue, m: dict) -> TValue:
    if isinstance(v, ObjValue):
        return ObjValue(sub_term(v.term, m))
    if isinstance(v, PropValue):
        return PropValue(sub_term(v.term, m), v.prop, v.name)
    if isinstance(v, RelValue):
        return RelValue(v.rel, tuple(sub_term(t, m) for t in v.args), v.key)
    return v


def sub_cond(c: TCond, m: dict) -> TCond:
    if isinstance(c, TCompare):
        return TCompare(sub_value(c.left, m), c.op, sub_value(c.right, m), c.span)
    if isinstance(c, TNot):
        return TNot(sub_cond(c.operand, m), c.span)
    if isinstance(c, TExists):
        return TExists(c.var, sub_cond(c.operand, m), c.span)
    return type(c)(tuple(sub_cond(o, m) for o in c.operands), c.span)


def sub_effect(e: TAssign, m: dict) -> TAssign:
    return TAssign(sub_value(e.target, m), sub_value(e.value, m), e.span)


# ---- which terms a condition mentions ----


def terms_of_term(t: ObjTerm) -> set[ObjTerm]:
    out = {t}
    if isinstance(t, (Sub, Member, Deref)) and t.base is not None:
        out |= terms_of_term(t.base)
    return out


def terms_of_value(v: TValue) -> set[ObjTerm]:
    if isinstance(v, RelValue):
        return set().union(*(terms_of_term(t) for t in v.args))
    return terms_of_term(v.term) if isinstance(v, (ObjValue, PropValue)) else set()


def terms_of_cond(c: TCond) -> set[ObjTerm]:
    if isinstance(c, TCompare):
        return terms_of_value(c.left) | terms_of_value(c.right)
    if isinstance(c, (TNot, TExists)):
        return terms_of_cond(c.operand)
    out: set[ObjTerm] = set()
    for o in c.operands:
        out |= terms_of_cond(o)
    return out


def terms_of_effect(e: TAssign) -> set[ObjTerm]:
    return terms_of_value(e.target) | terms_of_value(e.value)


def flatten(conds: list[TCond]) -> list[TCond]:
    out: list[TCond] = []
    for c in conds:
        out += flatten(list(c.operands)) if isinstance(c, TAnd) else [c]
    return out


# ---- canonical members of a fully used concrete group ----


def canonical_members(
    model: Model, conds: list[TCond], effects: list[TAssign]
) -> tuple[list[TCond], dict[ObjTerm, ObjTerm]]:
    """Pin the members of a concrete group to their index when that loses nothing.

    A concrete group (top-level, or of a constant object) of N members whose N indices all
    appear, each in its own "bundle" of conjuncts, bundles equal up to renaming the index and
    variables private to the bundle, and none of it in an effect: "N distinct members each
    satisfying B" is then "every member satisfies B", so `hole[j]` may be member j.
    Goals and preconditions over k = N members then ground once instead of N! times.
    Returns the rewritten conditions and the substitution used.
    """
    conds = flatten(conds)
    effect_terms: set[ObjTerm] = set()
    for e in effects:
        effect_terms |= terms_of_effect(e)
    keys: dict[tuple, dict[int, Member]] = {}
    for c in conds:
        for t in terms_of_cond(c):
            if isinstance(t, Member) and (t.base is None or isinstance(t.base, Const)):
                keys.setdefault(t.group_key(), {})[t.index] = t
    mapping: dict[ObjTerm, ObjTerm] = {}
    for members in keys.values():
        size = next(iter(members.values())).size
        if set(members) != set(range(size)) or any(m in effect_terms for m in members.values()):
            continue
        bundles = _bundles(conds, members, effect_terms)
        if bundles is None:
            continue
        concrete = _concrete_members(model, next(iter(members.values())))
        for i, m in members.items():
            mapping[m] = Const(concrete[i], concrete[i].path)
    if not mapping:
        return conds, {}
    return [sub_cond(c, mapping) for c in conds], mapping


def _bundles(conds, members: dict[int, Member], effect_terms: set[ObjTerm]):
    """Group the conjuncts into bundles, one per member; None unless the bundles are alike.

    Conjuncts are linked through the variables they share (parameters and symbolic members,
    not constants and not what the effects mention); a bundle is a linked set holding
    exactly one of the members.
    """
    linkable = [
        {t for t in terms_of_cond(c) if isinstance(t, (Var, Member)) and t not in effect_terms}
        for c in conds
    ]
    parent = list(range(len(conds)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    owner: dict[ObjTerm, int] = {}
    for i, ts in enumerate(linkable):
        for t in ts:
            if t in owner:
                parent[find(i)] = find(owner[t])
            else:
                owner[t] = i
    components: dict[int, list[int]] = {}
    for i in range(len(conds)):
        components.setdefault(find(i), []).append(i)
    by_index: dict[int, list[TCond]] = {}
    for idxs in components.values():
        terms = set().union(*(linkable[i] for i in idxs))
        hit = [k for k, m in members.items() if m in terms]
        if len(hit) > 1:
            return None
        if hit:
            by_index[hit[0]] = [conds[i] for i in idxs]
    if set(by_index) != set(members):
        return None
    shapes = set()
    for k, cs in by_index.items():
        ren: dict[ObjTerm, ObjTerm] = {members[k]: Var("<member>", None)}
        for c in cs:
            for t in sorted(terms_of_cond(c), key=_term_order):
                if isinstance(t, (Var, Member)) and t not in effect_terms and t not in ren:
                    ren[t] = Var(f"<private{len(ren)}>", None)
        shapes.add(tuple(sub_cond(c, ren) for c in cs))
    return by_index if len(shapes) == 1 else None


def _term_order(t: ObjTerm) -> str:
    from abpl.sema.model import term_str

    return term_str(t)


def _concrete_members(model: Model, m: Member):
    if m.base is None:
        return model.groups[m.group]
    return m.base.instance.groups[m.group]


__all__ = ["canonical_members", "sub_cond", "sub_effect", "sub_term"]
