"""What each recipe step reads and writes, as the ABPL interpreter sees it.

A step is bound (and its open members completed) by replaying the recipe in the
interpreter; its read set is every fluent `(object path, property)` its preconditions
evaluate, its write set every fluent its effects assign. The partial order is built on these.
"""

from __future__ import annotations

from dataclasses import dataclass

from abpl.interp import Interpreter, State, StepError
from abpl.interp.state import Env, eval_term
from abpl.lift.recipe import RecipeStep
from abpl.sema.model import (
    ActionInfo,
    Instance,
    Model,
    PropValue,
    TAnd,
    TAssign,
    TCompare,
    TCond,
    TNot,
    TOr,
    TValue,
)
from ikeabot.problems import EXIT_BUG, BackendError, Problem

Fluent = tuple[str, str]  # (object path, property)


class DispatchError(BackendError):
    """The recipe cannot be dispatched (it does not replay, or uses no robot...).

    The recipe comes from the planner and the blueprint generator, so this is a bug (exit 70).
    """

    def __init__(self, message: str) -> None:
        super().__init__(Problem(message, "recipe", exit_code=EXIT_BUG))


@dataclass(frozen=True)
class BoundStep:
    """A recipe step bound to its action, with every member chosen and its fluents listed."""

    index: int  # 0-based position in the recipe
    step: RecipeStep  # with every parameter member written out in `bindings`
    action: ActionInfo
    env: Env
    reads: frozenset[Fluent]
    writes: frozenset[Fluent]

    def text(self) -> str:
        return self.step.text()


def _value_reads(v: TValue, env: Env) -> set[Fluent]:
    if isinstance(v, PropValue):
        return {(eval_term(v.term, env).path, v.prop.name)}
    return set()


def cond_reads(c: TCond, env: Env) -> set[Fluent]:
    if isinstance(c, TCompare):
        return _value_reads(c.left, env) | _value_reads(c.right, env)
    if isinstance(c, TNot):
        return cond_reads(c.operand, env)
    assert isinstance(c, (TAnd, TOr))
    out: set[Fluent] = set()
    for o in c.operands:
        out |= cond_reads(o, env)
    return out


def effect_writes(e: TAssign, env: Env) -> Fluent:
    return (eval_term(e.target.term, env).path, e.target.prop.name)


def read_write_sets(action: ActionInfo, env: Env) -> tuple[frozenset[Fluent], frozenset[Fluent]]:
    reads: set[Fluent] = set()
    for c in action.pre:
        reads |= cond_reads(c, env)
    writes: set[Fluent] = set()
    for e in action.post:
        writes.add(effect_writes(e, env))
        reads |= _value_reads(e.value, env)
    return frozenset(reads), frozenset(writes)


def explicit_step(step: RecipeStep, action: ActionInfo, env: Env) -> RecipeStep:
    """The step with every member of its group parameters and every chosen member named in
    `where`, so that renaming an object in it is a matter of rewriting paths."""
    bindings = dict(step.bindings)
    for p in action.params:
        if p.count is not None:
            for v in p.vars():
                bindings[v.name] = env[v.name].path
    for symbol, inst in env.items():
        if "[" in symbol and symbol not in bindings and isinstance(inst, Instance):
            if not any(symbol == v.name for p in action.params for v in p.vars()):
                bindings[symbol] = inst.path
    order = [v.name for p in action.params if p.count is not None for v in p.vars()]
    ordered = [(s, bindings[s]) for s in order] + sorted(
        (s, b) for s, b in bindings.items() if s not in order
    )
    return RecipeStep(step.action, step.args, tuple(ordered))


def bind_recipe(model: Model, steps: list[RecipeStep]) -> tuple[list[BoundStep], list[State]]:
    """Replay the recipe, binding every step; DispatchError if a step does not apply.

    Returns the bound steps and the states along the way (`states[j]` is the state before
    step j; the last one is the final state)."""
    interp = Interpreter(model)
    state = State.initial(model)
    out: list[BoundStep] = []
    states = [state]
    for n, step in enumerate(steps):
        try:
            action, env = interp.bind(step)
        except StepError as err:
            raise DispatchError(f"step {n + 1} `{step.text()}`: {err}") from None
        env = interp.complete(state, action, env) or env
        if interp.open_members(action, env):
            raise DispatchError(f"step {n + 1} `{step.text()}`: no choice of members applies")
        failing = interp.failing_preconditions(state, action, env)
        if failing:
            raise DispatchError(
                f"step {n + 1} `{step.text()}`: a precondition does not hold "
                f"(line {failing[0].span.line})"
            )
        reads, writes = read_write_sets(action, env)
        out.append(BoundStep(n, explicit_step(step, action, env), action, env, reads, writes))
        state = interp.apply(state, action, env)
        states.append(state)
    return out, states
