"""The ABPL interpreter's world state and term evaluation, independent of any planner."""

from __future__ import annotations

from dataclasses import dataclass

from abpl.sema.model import (
    BoolConst,
    Const,
    InitialValue,
    Instance,
    Member,
    Model,
    NoneConst,
    ObjTerm,
    ObjValue,
    PropValue,
    RelValue,
    Sub,
    TAnd,
    TCompare,
    TCond,
    TExists,
    TNot,
    TOr,
    TValue,
    Var,
    term_str,
)

Env = dict[str, Instance]  # parameter names (`robot`, `leg[2]`) and member symbols -> objects


class Unbound(Exception):
    """A term needs a binding the environment does not have."""


@dataclass
class State:
    values: dict[tuple[str, str], InitialValue]  # (instance path, property) -> value

    @staticmethod
    def initial(model: Model) -> State:
        values = {(i.path, p): v for i in model.all_instances() for p, v in i.values.items()}
        labels = {id(r): r.label for r in model.relations.values()}
        for rel_id, args in model.facts:
            values[fact_key(labels[rel_id], args)] = True
        return State(values)

    def copy(self) -> State:
        return State(dict(self.values))

    def get(self, inst: Instance, prop: str) -> InitialValue:
        return self.values[(inst.path, prop)]

    def key(self) -> frozenset:
        return frozenset(
            (k, v.path if isinstance(v, Instance) else v) for k, v in self.values.items()
        )


def fact_key(label: str, args: tuple[str, ...]) -> tuple[str, str]:
    """Where a relation fact is kept in `State.values` (present: it holds)."""
    return (f"{label}()", ",".join(args))


def relation_key(v: RelValue, env: Env) -> tuple[str, str]:
    return fact_key(v.rel.label, tuple(eval_term(t, env).path for t in v.args))


def eval_term(t: ObjTerm, env: Env) -> Instance:
    if isinstance(t, Const):
        return t.instance
    if isinstance(t, Var):
        if t.name not in env:
            raise Unbound(t.name)
        return env[t.name]
    if isinstance(t, Sub):
        return eval_term(t.base, env).children[t.name]
    key = term_str(t)
    if key not in env:
        raise Unbound(key)
    return env[key]


def eval_value(v: TValue, state: State, env: Env):
    if isinstance(v, BoolConst):
        return v.value
    if isinstance(v, NoneConst):
        return None
    if isinstance(v, RelValue):
        return relation_key(v, env) in state.values
    inst = eval_term(v.term, env)
    if isinstance(v, ObjValue):
        return inst
    assert isinstance(v, PropValue)
    return state.get(inst, v.prop.name)


def holds(c: TCond, state: State, env: Env, model: Model | None = None) -> bool:
    if isinstance(c, TExists):
        if model is None:
            raise Unbound(c.var.name)
        for cand in model.instances_of(c.var.type):
            if holds(c.operand, state, {**env, c.var.name: cand}, model):
                return True
        return False
    if isinstance(c, TCompare):
        left, right = eval_value(c.left, state, env), eval_value(c.right, state, env)
        same = (
            left is right
            if isinstance(left, Instance) or isinstance(right, Instance)
            else left == right
        )
        return same if c.op == "==" else not same
    if isinstance(c, TNot):
        return not holds(c.operand, state, env, model)
    if isinstance(c, TAnd):
        return all(holds(o, state, env, model) for o in c.operands)
    assert isinstance(c, TOr)
    return any(holds(o, state, env, model) for o in c.operands)


def members_of(m: Member, env: Env, model: Model) -> list[Instance]:
    """The objects the symbolic member `m` may stand for."""
    if m.base is None:
        return model.groups[m.group]
    return eval_term(m.base, env).groups[m.group]
