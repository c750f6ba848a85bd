"""Naming the members of a counted plan again (the counting lowering, abpl/lower/counting.py).

A counted step says "a member of group C in state s" (and for a move, its state after). We
replay the counts on concrete members: the member chosen is the first one, in index order,
that is in state s, which is deterministic and always exists when the plan is valid. Each
step then becomes a step of the schema the counting lowering replaced, with that member bound.
"""

from __future__ import annotations

from abpl.lower.ir import Schema


class CountLiftError(Exception):
    """A counted step whose state no member is in (the plan does not fit the problem)."""


def concrete_steps(lowered, plan) -> list[tuple[Schema, tuple[str, ...]]]:
    """The plan as (schema, object arguments) pairs of schemas that name every member."""
    groups = {g.group: g for g in lowered.counting.counted}
    where = {name: list(g.initial) for name, g in groups.items()}
    index = {name: {s: i for i, s in enumerate(g.states)} for name, g in groups.items()}
    out: list[tuple[Schema, tuple[str, ...]]] = []
    for ps in plan:
        schema = lowered.schemas.get(ps.action)
        if schema is None:
            raise CountLiftError(f"plan step `{ps.action}` is not an action of the problem")
        c = schema.counted
        if c is None:
            out.append((schema, tuple(ps.args)))
            continue
        k = len(c.kept)
        src = index[c.group][ps.args[k]]
        dst = index[c.group][ps.args[k + 1]] if c.moves else src
        states = where[c.group]
        try:
            i = states.index(src)
        except ValueError:
            raise CountLiftError(
                f"plan step `{ps.action}` moves a member of `{c.group}` out of a state "
                "no member is in"
            ) from None
        states[i] = dst
        env = dict(zip(c.kept, ps.args[:k]))
        unit = dict(groups[c.group].units[i])
        env.update({var: unit[place] for var, place in c.member_vars})
        out.append((c.original, tuple(env[v] for v, _ in c.original.params)))
    return out
