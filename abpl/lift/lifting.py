"""Lifting a plan of the lowered problem back to an ABPL recipe."""

from __future__ import annotations

from abpl.lift.counts import CountLiftError, concrete_steps
from abpl.lift.recipe import RecipeStep
from abpl.lower.problem import Lowered
from abpl.sema.model import ActionInfo
from abpl.solve.engine import PlanStep


class LiftError(Exception):
    """The plan does not fit the lowered problem (an internal error)."""


def lift_plan(lowered: Lowered, plan: list[PlanStep]) -> list[RecipeStep]:
    steps: list[RecipeStep] = []
    pending: dict[str, str] = {}  # bindings gathered by the parts of a split action
    try:
        concrete = concrete_steps(lowered, plan)  # counted members named again
    except CountLiftError as err:
        raise LiftError(str(err)) from None
    for schema, plan_args in concrete:
        env = {var: obj for (var, _), obj in zip(schema.params, plan_args)}
        for symbol, var in schema.symbols_for(env).items():
            if var in env:
                pending[symbol] = lowered.object_path(env[var])
        if schema.bookkeeping or not schema.completes:
            if schema.bookkeeping:
                pending = {}
            continue
        action = lowered.model.actions[schema.source]
        steps.append(_step(lowered, action, schema, pending))
        pending = {}
    return steps


def _step(lowered: Lowered, action: ActionInfo, schema, chosen: dict[str, str]) -> RecipeStep:
    fixed = {s: lowered.object_path(o) for s, o in lowered.fixed[action.name].items()}
    values = {**chosen, **fixed}
    kinds = {**schema.kinds, **{s: ("member" if "[" in s or "." in s else "param") for s in fixed}}
    args: list[str] = []
    bindings: list[tuple[str, str]] = []
    for p in action.params:
        if p.count is None:
            if p.name not in values:
                raise LiftError(f"no value for parameter `{p.name}` of `{action.name}`")
            args.append(values[p.name])
            continue
        members = [values.get(v.name) for v in p.vars()]
        if None in members:
            raise LiftError(f"no value for group parameter `{p.name}` of `{action.name}`")
        group = _common_group(lowered, members)
        args.append(group if group else p.name)
        for v, path in zip(p.vars(), members):
            if group is None or path != f"{group}[{v.name.rsplit('[', 1)[1]}":
                bindings.append((v.name, path))
    for symbol in sorted(values, key=_symbol_order):
        if kinds.get(symbol) == "member":
            bindings.append((symbol, values[symbol]))
    return RecipeStep(action.name, tuple(args), tuple(bindings))


def _common_group(lowered: Lowered, paths: list[str]) -> str | None:
    """The top-level group whose members are exactly `paths` (in any order), if any."""
    for name, members in lowered.model.groups.items():
        if sorted(m.path for m in members) == sorted(paths):
            return name
    return None


def _symbol_order(symbol: str) -> tuple:
    import re

    return tuple(int(t) if t.isdigit() else t for t in re.split(r"(\d+)", symbol))
