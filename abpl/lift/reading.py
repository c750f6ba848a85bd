"""Reading recipe text back into steps, and checking a recipe against a program."""

from __future__ import annotations

from pathlib import Path

from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.lift.recipe import RecipeStep
from abpl.sema.model import Model
from abpl.syntax import ast
from abpl.syntax.parser import parse_recipe


def steps_of(recipe: ast.Recipe) -> list[RecipeStep]:
    return [
        RecipeStep(
            s.action,
            tuple(str(a) for a in s.args),
            tuple((str(b.symbol), str(b.member)) for b in s.bindings),
        )
        for s in recipe.steps
    ]


def read_recipe(text: str, filename: str, sink: DiagnosticSink) -> list[RecipeStep] | None:
    tree = parse_recipe(SourceFile(filename, text), sink)
    return steps_of(tree) if tree is not None else None


def check_recipe(model: Model, text: str, filename: str, sink: DiagnosticSink) -> bool:
    """Bind every step and replay the recipe; report what fails. True when it reaches the goals."""
    from abpl.interp import Interpreter, State, StepError

    tree = parse_recipe(SourceFile(filename, text), sink)
    if tree is None:
        return False
    interp = Interpreter(model)
    state = State.initial(model)
    ok = True
    for node, step in zip(tree.steps, steps_of(tree)):
        try:
            action, env = interp.bind(step)
        except StepError as err:
            sink.report(err.code, str(err), node.span)
            ok = False
            continue
        if not ok:
            continue  # a step after a broken one cannot be replayed meaningfully
        env = interp.complete(state, action, env) or env
        if interp.open_members(action, env):
            sink.report(
                "E0704",
                f"step {step.action} does not apply here: no choice of the "
                "members it leaves open makes its precondition true",
                node.span,
            )
            ok = False
            continue
        failing = interp.failing_preconditions(state, action, env)
        if failing:
            sink.report(
                "E0704",
                f"step {step.action} does not apply here: a precondition is false",
                node.span,
                labels=(),
                notes=tuple(f"false: {f.span} ({_line(sink, f.span)})" for f in failing[:3]),
            )
            ok = False
            continue
        state = interp.apply(state, action, env)
    if ok and not interp.goals_hold(state):
        end = tree.steps[-1].span if tree.steps else tree.span
        sink.report("E0705", "the recipe ends without reaching the goals", end)
        ok = False
    return ok


def check_recipe_file(model: Model, path: str, sink: DiagnosticSink) -> bool:
    try:
        text = Path(path).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        from abpl.diagnostics import Span

        sink.report("E0703", f"cannot read recipe {path}: {err}", Span(path, 1, 1, 1, 1))
        return False
    return check_recipe(model, text, path, sink)


def _line(sink: DiagnosticSink, span) -> str:
    src = sink.sources.get(span.file)
    return src.line_text(span.line).strip() if src else ""
