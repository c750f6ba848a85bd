"""Warnings: things that compile but probably do not do what the author meant."""

from __future__ import annotations

from abpl.diagnostics import DiagnosticSink, Span
from abpl.sema.model import (
    Deref,
    Model,
    PropValue,
    RelValue,
    TAnd,
    TCompare,
    TCond,
    TExists,
    TNot,
    TOr,
)


def lint(model: Model, sink: DiagnosticSink, root: Span) -> None:
    _never_applicable(model, sink)
    _unused_actions(model, sink, root.file)
    if not model.goals:
        sink.report(
            "W0003",
            "the program has no goal: every plan is empty",
            root,
            help="add `goal name() { condition; }`",
        )


def _never_applicable(model: Model, sink: DiagnosticSink) -> None:
    for action in model.actions.values():
        for p in action.params:
            if p.count is None:
                continue
            available = len(model.instances_of(p.type))
            if available < p.count:
                sink.report(
                    "W0001",
                    f"action `{action.name}` can never apply: parameter "
                    f"`{p.name}` needs {p.count} distinct `{p.type.name}` objects, and "
                    f"there {'is' if available == 1 else 'are'} {available}",
                    p.span,
                    notes=("the problem may then be unsolvable; the planner decides",),
                )


def _unused_actions(model: Model, sink: DiagnosticSink, root_file: str) -> None:
    """An action is useful when it changes a property that matters: one a goal reads, or one
    the precondition of a useful action reads (a fixpoint, working back from the goals).
    Only the checked file's own actions are reported: a library offers more than one
    program uses."""
    if not model.goals:
        return  # W0003 says it; every action would be flagged otherwise
    relevant: set[tuple[str, str]] = set()
    for goal in model.goals.values():
        for c in goal.conds:
            relevant |= props_read(c)
    useful: set[str] = set()
    changed = True
    while changed:
        changed = False
        for action in model.actions.values():
            if action.name in useful or not any(
                _prop_key(e.target) in relevant for e in action.post
            ):
                continue
            useful.add(action.name)
            for c in action.pre:
                relevant |= props_read(c)
            for e in action.post:  # `e.to.visited = True` reads `e.to`
                t = getattr(e.target, "term", None)
                while t is not None:
                    if isinstance(t, Deref):
                        relevant.add((t.prop.owner.name, t.prop.name))
                    t = getattr(t, "base", None)
            changed = True
    for action in model.actions.values():
        if action.name not in useful and action.span.file == root_file:
            why = (
                "it has no effects"
                if not action.post
                else "it changes nothing that a goal needs, directly or through other actions"
            )
            sink.report("W0002", f"action `{action.name}` is never useful: {why}", action.span)


def _prop_key(v: PropValue | RelValue) -> tuple[str, str]:
    if isinstance(v, RelValue):
        return ("relation", v.rel.label)
    return (v.prop.owner.name, v.prop.name)


def props_read(c: TCond) -> set[tuple[str, str]]:
    if isinstance(c, TCompare):
        return {_prop_key(v) for v in (c.left, c.right) if isinstance(v, (PropValue, RelValue))}
    if isinstance(c, (TNot, TExists)):
        return props_read(c.operand)
    if isinstance(c, (TAnd, TOr)):
        out: set[tuple[str, str]] = set()
        for o in c.operands:
            out |= props_read(o)
        return out
    return set()
