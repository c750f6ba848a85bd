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
    Sub,
    TAnd,
    TCompare,
    TCond,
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
        return State({(i.path, p): v for i in model.all_instances() for p, v in i.values.items()})

    def copy(self) -> State:
        return State(dict(self.values))

    def get(self, inst: Instance, prop: str) -> InitialValue:
        return self.values[(inst.path, prop)]

    def key(self) -> frozenset:
        return frozenset(
            (k, v.path if isinstance(v, Instance) else v) for k, v in self.values.items()
        )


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
    inst = eval_term(v.term, env)
    if isinstance(v, ObjValue):
        return inst
    assert isinstance(v, PropValue)
    return state.get(inst, v.prop.name)


def holds(c: TCond, state: State, env: Env) -> bool:
    if isinstance(c, TCompare):
        left, right = eval_value(c.left, state, env), eval_value(c.right, state, env)
        same = (
            left is right
            if isinstance(left, Instance) or isinstance(right, Instance)
            else left == right
        )
        return same if c.op == "==" else not same
    if isinstance(c, TNot):
        return not holds(c.operand, state, env)
    if isinstance(c, TAnd):
        return all(holds(o, state, env) for o in c.operands)
    assert isinstance(c, TOr)
    return any(holds(o, state, env) for o in c.operands)


def members_of(m: Member, env: Env, model: Model) -> list[Instance]:
    """The objects the symbolic member `m` may stand for."""
    if m.base is None:
        return model.groups[m.group]
    return eval_term(m.base, env).groups[m.group]
