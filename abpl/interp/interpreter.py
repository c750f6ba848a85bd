"""Applying recipe steps to ABPL states: applicability, effects, goals, replay.

The interpreter reads the checked model directly, so it confirms a plan independently of
the lowering, the planner and unified-planning's validator.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.interp.state import (
    Env,
    State,
    Unbound,
    eval_term,
    eval_value,
    holds,
    members_of,
    relation_key,
)
from abpl.lift.recipe import RecipeStep
from abpl.lower.rewrite import canonical_members, terms_of_cond, terms_of_effect
from abpl.sema.model import (
    ActionInfo,
    Deref,
    GoalInfo,
    Instance,
    Member,
    Model,
    ParamInfo,
    RelValue,
    Var,
    term_str,
)


class StepError(Exception):
    """A step that does not fit its action, with the diagnostic code that says how."""

    def __init__(self, message: str, code: str = "E0703") -> None:
        super().__init__(message)
        self.code = code


@dataclass
class Failure:
    step: int  # 1-based; 0 for the goals
    message: str


@dataclass
class ReplayResult:
    ok: bool
    final: State
    failures: list[Failure] = field(default_factory=list)


class Interpreter:
    def __init__(self, model: Model) -> None:
        self.model = model

    # ---- binding a step ----
    def bind(self, step: RecipeStep) -> tuple[ActionInfo, Env]:
        action = self.model.actions.get(step.action)
        if action is None:
            raise StepError(f"no action `{step.action}`", "E0105")
        if len(step.args) != len(action.params):
            raise StepError(
                f"`{action.name}` takes {len(action.params)} arguments, got {len(step.args)}",
                "E0701",
            )
        bound = dict(step.bindings)
        env: Env = {}
        for p, arg in zip(action.params, step.args):
            env.update(self._bind_param(p, arg, bound))
        for symbol, path in bound.items():
            if symbol in env:
                continue
            inst = self._object(path)
            env[symbol] = inst
        self._check_members(action, env)
        return action, env

    def _bind_param(self, p: ParamInfo, arg: str, bound: dict[str, str]) -> Env:
        if p.count is None:
            inst = self._object(arg, "E0702")
            if not inst.type.is_subtype_of(p.type):
                raise StepError(
                    f"`{arg}` is a `{inst.type.name}`, parameter `{p.name}` takes "
                    f"a `{p.type.name}`",
                    "E0702",
                )
            return {p.name: inst}
        group = self.model.groups.get(arg)
        out: Env = {}
        for i, v in enumerate(p.vars()):
            if v.name in bound:
                out[v.name] = self._object(bound[v.name])
            elif group is not None and i < len(group):
                out[v.name] = group[i]
            else:
                raise StepError(
                    f"`{arg}` is not a group of {p.count} for `{p.name}`; name the "
                    f"members with `where {v.name} = ...`",
                    "E0702",
                )
            if not out[v.name].type.is_subtype_of(p.type):
                raise StepError(f"`{out[v.name].path}` is not a `{p.type.name}`", "E0702")
        if len({id(i) for i in out.values()}) != len(out):
            raise StepError(f"the members of group parameter `{p.name}` must be distinct")
        return out

    def _object(self, path: str, code: str = "E0703") -> Instance:
        inst = self.model.lookup(path)
        if inst is None:
            raise StepError(f"no object `{path}`", code)
        return inst

    def _check_members(self, action: ActionInfo, env: Env) -> None:
        terms = set()
        for c in action.pre:
            terms |= terms_of_cond(c)
        for e in action.post:
            terms |= terms_of_effect(e)
        chosen: dict[tuple, list[Instance]] = {}
        for t in sorted((t for t in terms if isinstance(t, Member)), key=term_str):
            key = term_str(t)
            if key not in env:
                continue  # left open: `complete` chooses it
            inst = env[key]
            allowed = members_of(t, env, self.model)
            if not any(inst is m for m in allowed):
                raise StepError(f"`{inst.path}` is not a member of `{key.rsplit('[', 1)[0]}`")
            same = chosen.setdefault(_group_key(t, env), [])
            if any(inst is o for o in same):
                raise StepError(f"`{inst.path}` is chosen twice for `{key.rsplit('[', 1)[0]}`")
            same.append(inst)

    def open_members(self, action: ActionInfo, env: Env) -> list[Member]:
        terms = set()
        for c in action.pre:
            terms |= terms_of_cond(c)
        for e in action.post:
            terms |= terms_of_effect(e)
        return sorted(
            (t for t in terms if isinstance(t, Member) and term_str(t) not in env),
            key=lambda t: (term_str(t).count("."), term_str(t)),
        )

    def complete(self, state: State, action: ActionInfo, env: Env) -> Env | None:
        """Choose the members a step left open (in index order), so that it applies."""
        missing = self.open_members(action, env)
        if not missing:
            return env
        search = _Search(self.model, state, list(action.pre), missing, [], 200_000, dict(env))
        return search.env if search.run() else None

    # ---- applying ----
    def failing_preconditions(self, state: State, action: ActionInfo, env: Env) -> list:
        failing = [c for c in action.pre if not holds(c, state, env, self.model)]
        if self._follow_refs(state, action, env) is None:  # `e.to.p = v` with `e.to` None
            failing += [e for e in action.post if _refs(e.target)]
        return failing

    def _follow_refs(self, state: State, action: ActionInfo, env: Env) -> Env | None:
        """`env` with the objects the effects reach through references (`e.to`), as they are
        before the step; None when one of those references is None."""
        out = dict(env)
        for e in action.post:
            for ref in _refs(e.target):
                value = state.get(eval_term(ref.base, out), ref.prop.name)
                if value is None:
                    return None
                out[term_str(ref)] = value
        return out

    def apply(self, state: State, action: ActionInfo, env: Env) -> State:
        updates = []
        env = self._follow_refs(state, action, env) or env
        for e in action.post:
            if isinstance(e.target, RelValue):
                updates.append((relation_key(e.target, env), e.value.value))
                continue
            target = eval_term(e.target.term, env)
            updates.append(((target.path, e.target.prop.name), eval_value(e.value, state, env)))
        out = state.copy()
        for key, value in updates:
            if key[0].endswith("()") and value is False:  # a relation fact no longer holds
                out.values.pop(key, None)
            else:
                out.values[key] = value
        return out

    # ---- goals ----
    def goals_hold(self, state: State) -> bool:
        return all(self.goal_holds(state, g) for g in self.model.goals.values())

    def goal_holds(self, state: State, goal: GoalInfo, budget: int = 200_000) -> bool:
        conds, pinned = canonical_members(self.model, list(goal.conds), [])
        variables: list = [v for p in goal.params for v in p.vars()]
        members = sorted(
            {t for c in conds for t in terms_of_cond(c) if isinstance(t, Member)},
            key=lambda t: (term_str(t).count("."), term_str(t)),
        )
        distinct = [[v.name for v in p.vars()] for p in goal.params if p.count is not None]
        search = _Search(self.model, state, conds, variables + members, distinct, budget)
        return search.run()

    # ---- recipes ----
    def replay(self, steps: list[RecipeStep], state: State | None = None) -> ReplayResult:
        state = state or State.initial(self.model)
        for n, step in enumerate(steps, start=1):
            try:
                action, env = self.bind(step)
            except StepError as err:
                return ReplayResult(False, state, [Failure(n, str(err))])
            env = self.complete(state, action, env) or env
            if self.open_members(action, env):
                return ReplayResult(
                    False,
                    state,
                    [Failure(n, f"`{step.text()}`: no choice of members makes it apply")],
                )
            failing = self.failing_preconditions(state, action, env)
            if failing:
                return ReplayResult(
                    False,
                    state,
                    [
                        Failure(
                            n,
                            f"`{step.text()}`: precondition "
                            f"does not hold (line "
                            f"{failing[0].span.line})",
                        )
                    ],
                )
            state = self.apply(state, action, env)
        if not self.goals_hold(state):
            return ReplayResult(False, state, [Failure(0, "the goals do not hold at the end")])
        return ReplayResult(True, state)


def _refs(target) -> list[Deref]:
    """The references an effect's target goes through, innermost first."""
    out: list[Deref] = []
    t = getattr(target, "term", None)
    while t is not None:
        if isinstance(t, Deref):
            out.append(t)
        t = getattr(t, "base", None)
    return list(reversed(out))


def _same_group(symbol: str, m: Member) -> bool:
    prefix = term_str(m).rsplit("[", 1)[0]
    return symbol.rsplit("[", 1)[0] == prefix and symbol != term_str(m) and symbol.endswith("]")


def _group_key(t: Member, env: Env) -> tuple:
    base = None if t.base is None else id(eval_term(t.base, env))
    return (base, t.group)


class _Search:
    """Backtracking search for a binding of a goal's existential variables."""

    def __init__(self, model, state, conds, variables, distinct, budget, env=None) -> None:
        self.model, self.state, self.conds = model, state, conds
        self.variables = variables
        self.distinct = distinct
        self.budget = budget
        self.env: Env = env or {}
        self._fixed = dict(self.env)

    def run(self) -> bool:
        return self._extend(self.env, 0)

    def _extend(self, env: Env, k: int) -> bool:
        self.budget -= 1
        if self.budget < 0:
            raise RuntimeError("goal check exceeded its search budget")
        if not self._consistent(env):
            return False
        if k == len(self.variables):
            return True
        v = self.variables[k]
        key = v.name if isinstance(v, Var) else term_str(v)
        for cand in self._candidates(v, env):
            env[key] = cand
            if self._extend(env, k + 1):
                return True
            del env[key]
        return False

    def _candidates(self, v, env: Env) -> list[Instance]:
        if isinstance(v, Var):
            return self.model.instances_of(v.type)
        used = {
            id(env[term_str(o)])
            for o in self.variables[: self.variables.index(v)]
            if isinstance(o, Member) and o.group_key() == v.group_key()
        }
        used |= {id(i) for k, i in self._fixed.items() if _same_group(k, v)}
        return [m for m in members_of(v, env, self.model) if id(m) not in used]

    def _consistent(self, env: Env) -> bool:
        for group in self.distinct:
            bound = [id(env[n]) for n in group if n in env]
            if len(bound) != len(set(bound)):
                return False
        for c in self.conds:
            try:
                if not holds(c, self.state, env, self.model):
                    return False
            except Unbound:
                continue
        return True
