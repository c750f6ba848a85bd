"""The Python API: parse text to an AST, check it to a typed model plus diagnostics."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from abpl.diagnostics import Diagnostic, DiagnosticSink, SourceFile
from abpl.sema import check_items, load_program
from abpl.sema.model import Model
from abpl.syntax import ast
from abpl.syntax.parser import parse_program, parse_recipe


@dataclass
class CheckResult:
    model: Model | None
    sink: DiagnosticSink = field(repr=False)

    @property
    def diagnostics(self) -> list[Diagnostic]:
        return self.sink.sorted()

    @property
    def ok(self) -> bool:
        return self.model is not None and not self.sink.has_errors


def parse(text: str, filename: str = "<input>") -> tuple[ast.Program | None, DiagnosticSink]:
    sink = DiagnosticSink()
    return parse_program(SourceFile(filename, text), sink), sink


def parse_recipe_text(
    text: str, filename: str = "<recipe>"
) -> tuple[ast.Recipe | None, DiagnosticSink]:
    sink = DiagnosticSink()
    return parse_recipe(SourceFile(filename, text), sink), sink


def check_text(
    text: str,
    filename: str = "<input>",
    base_dir: Path | None = None,
    sink: DiagnosticSink | None = None,
    *,
    confine_imports: bool = False,
) -> CheckResult:
    """Parse and check ABPL source; imports resolve relative to `base_dir`.

    `confine_imports` (use it for services: a language server, a web form) lets file
    imports read only inside `base_dir` and the standard library (E0608 otherwise).
    """
    sink = sink or DiagnosticSink()
    items = load_program(
        SourceFile(filename, text), sink, base_dir, confine_imports=confine_imports
    )
    model = check_items(items, sink, filename) if items is not None else None
    return CheckResult(model if not sink.has_errors else None, sink)


def check_file(
    path: str | Path, sink: DiagnosticSink | None = None, *, confine_imports: bool = False
) -> CheckResult:
    path = Path(path)
    sink = sink or DiagnosticSink()
    return check_text(
        path.read_text(encoding="utf-8-sig"),
        str(path),
        path.parent,
        sink,
        confine_imports=confine_imports,
    )


def action_costs(model: Model) -> dict[str, int]:
    """Each action's declared cost (`action place(...) cost 13 { ... }`; 1 when none is
    given): the numbers `abpl solve --optimal` minimises, for a dispatcher to read too."""
    return {name: action.cost for name, action in model.actions.items()}


def recipe_cost(model: Model, steps) -> int | None:
    """What a recipe costs under the program's action costs (`action_costs`, and for
    `cost travel(a, b)` the number read for the step's arguments): the figure every
    planner's `plan_cost` reports. None when a step reads a number that has no value
    (the lowering forbids such steps, so only for a recipe from elsewhere)."""
    total = 0
    for step in steps:
        action = model.actions[step.action]
        if action.cost_number is None:
            total += action.cost
            continue
        num, names = action.cost_number
        args = dict(zip((p.name for p in action.params), step.args))
        value = model.number_values.get((id(num), tuple(args[n] for n in names)))
        if value is None:
            return None
        total += value
    return total
