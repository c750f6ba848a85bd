"""The compile-and-solve pipeline as one API call: check -> lower -> solve -> lift -> replay."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from abpl.api import CheckResult, check_file, check_text, recipe_cost
from abpl.diagnostics import DiagnosticSink
from abpl.lift.recipe import RecipeStep
from abpl.lower import Lowered, LowerOptions, lower_model
from abpl.solve.limits import Deadline


@dataclass
class Solution:
    status: str  # solved / solved-optimally / unsolvable / no-answer / errors
    steps: list[RecipeStep] = field(default_factory=list)
    planner: str = ""
    time_s: float = 0.0
    expanded_states: int | None = None
    detail: str = ""
    replayed: bool = False  # the ABPL interpreter confirmed the recipe
    lowered: Lowered | None = None
    sink: DiagnosticSink | None = None
    via: str = ""  # how the planner ran: "direct" (Fast Downward) or "unified-planning"
    plan_cost: int | None = None  # the recipe's cost under the action costs (`recipe_cost`)

    def as_json(self) -> dict:
        return {
            "status": self.status,
            "steps": [s.as_json() for s in self.steps],
            "plan_length": len(self.steps),
            "planner": self.planner,
            "time_s": round(self.time_s, 4),
            "expanded_states": self.expanded_states,
            "optimal": self.status == "solved-optimally",
            "replayed": self.replayed,
            "detail": self.detail,
            "counted_groups": self.lowered.counted_groups() if self.lowered else [],
            "via": self.via,
            "plan_cost": self.plan_cost,
        }


class ReplayMismatch(Exception):
    """The interpreter rejected a recipe the planner produced: a bug in the lowering."""


def compile_checked(checked: CheckResult, options: LowerOptions = LowerOptions()) -> Lowered | None:
    if checked.model is None:
        return None
    return lower_model(checked.model, checked.sink, options)


def solve_checked(
    checked: CheckResult,
    *,
    planner: str | None = None,
    optimal: bool = False,
    timeout: float | None = None,
    options: LowerOptions = LowerOptions(),
    memory: int | None = None,
    deadline: Deadline | None = None,
) -> Solution:
    """Lower, plan, lift and replay. `timeout` (or an enclosing `deadline`) bounds all of
    it: lowering is interrupted in the main thread, the planner gets what is left.
    `memory` bounds the planner's address space (bytes)."""
    from abpl.solve.limits import TimeLimit, armed

    if deadline is None:
        deadline = Deadline(timeout)
    progress = _Progress()
    try:
        with armed(deadline):
            return _solve(checked, planner, optimal, options, memory, deadline, progress)
    except TimeLimit:
        why = f"the time limit ({deadline.seconds:g} s) ran out while {progress.phase}"
        return Solution("no-answer", planner=planner or "", detail=why, sink=checked.sink)


@dataclass
class _Progress:
    """The phase `solve_checked` is in, for the time-limit message."""

    phase: str = "lowering"


def _solve(checked, planner, optimal, options, memory, deadline, progress: _Progress) -> Solution:
    from dataclasses import replace

    from abpl.interp import Interpreter
    from abpl.lift.lifting import lift_plan
    from abpl.solve.engine import PlannerUnavailable, UnknownPlanner, solve

    lowered = compile_checked(checked, options)
    if lowered is None or checked.sink.has_errors:
        return Solution("errors", sink=checked.sink)
    progress.phase = "planning"
    try:
        result = solve(lowered, planner=planner, optimal=optimal, memory=memory, deadline=deadline)
    except UnknownPlanner:
        raise
    except PlannerUnavailable as err:
        if options.positive or not err.features & {
            "negative_conditions",
            "equalities",
            "actions_cost",
        }:
            raise
        # a positive-STRIPS planner (pyperplan): compile negations and costs away and retry
        progress.phase = "lowering"
        lowered = lower_model(checked.model, checked.sink, replace(options, positive=True))
        progress.phase = "planning"
        result = solve(lowered, planner=planner, optimal=optimal, memory=memory, deadline=deadline)
        if result.status == "solved-optimally" and _has_costs(checked.model):
            # optimal in steps, not in the costs the STRIPS compilation dropped
            result = replace(
                result,
                status="solved",
                detail=f"{result.detail} (costs dropped for a STRIPS planner: fewest steps)".strip(),
            )
    sol = Solution(
        result.status,
        [],
        result.planner,
        result.time_s,
        result.expanded_states,
        result.detail,
        False,
        lowered,
        checked.sink,
        result.via,
    )
    if result.solved:
        progress.phase = "replaying the plan"
        sol.steps = lift_plan(lowered, result.plan)
        sol.plan_cost = recipe_cost(checked.model, sol.steps)
        replay = Interpreter(checked.model).replay(sol.steps)
        if not replay.ok:
            failure = replay.failures[0]
            raise ReplayMismatch(
                f"the planner's plan does not replay in the ABPL interpreter "
                f"(step {failure.step}: {failure.message})"
            )
        sol.replayed = True
    return sol


def _has_costs(model) -> bool:
    """Whether some action costs other than 1 (a constant or a number read)."""
    return any(a.cost != 1 or a.cost_number is not None for a in model.actions.values())


def solve_file(path: str | Path, **kwargs) -> Solution:
    return solve_checked(check_file(path), **kwargs)


def solve_text(
    text: str, filename: str = "<input>", base_dir: Path | None = None, **kwargs
) -> Solution:
    return solve_checked(check_text(text, filename, base_dir), **kwargs)


@dataclass
class CompiledSet:
    """`abpl compile` of one program, or of several instances of one domain (IPC style):
    one domain text and a problem per instance (`problems`: instance file stem -> text)."""

    sink: DiagnosticSink
    domain: str = ""
    problems: dict[str, str] = field(default_factory=dict)
    names: dict[str, dict[str, str]] = field(default_factory=dict)  # stem -> names.json
    explain: list[str] = field(default_factory=list)


def compile_files(
    paths: list[Path], sources: list[str], options: LowerOptions = LowerOptions()
) -> CompiledSet:
    """Check and lower each instance (`sources[i]` is the text of `paths[i]`). Several
    instances must import one domain file; they are lowered without anything specialised
    to an instance (`LowerOptions.general`, no symmetry breaking, counting or splitting) and
    must then give the same domain text."""
    from abpl.lower.pddl import pddl_name, write_pddl

    sink = DiagnosticSink()
    out = CompiledSet(sink)
    domain_file = _shared_domain(paths, sources, sink) if len(paths) > 1 else paths[0]
    if sink.has_errors:
        return out
    domain_name = pddl_name(domain_file.stem)
    if len(paths) > 1:  # one domain for all: nothing specialised to an instance
        from dataclasses import replace

        options = replace(options, general=True, symmetry=False, counting=False, split=False)
    first: tuple[Path, str] | None = None
    for path, text in zip(paths, sources):
        checked = check_text(text, str(path), path.parent, sink)
        lowered = compile_checked(checked, options)
        if lowered is None or sink.has_errors:
            continue
        written = write_pddl(lowered, domain_name, pddl_name(path.stem))
        out.explain += lowered.explain()
        if first is None:
            first = (path, written.domain)
            out.domain = written.domain
        elif written.domain != first[1]:
            sink.report(
                "E0801",
                f"`{path}` lowers to a different domain than `{first[0]}`: "
                f"{_first_difference(first[1], written.domain)}",
                _start(path),
                help="a property can be None, or a bool False, in one instance's initial "
                "state but not in the other's: give it the same default in the domain",
            )
            continue
        out.problems[path.stem] = written.problem
        out.names[path.stem] = written.names
    return out


def _shared_domain(paths: list[Path], sources: list[str], sink: DiagnosticSink) -> Path:
    """The one file every instance imports (E0801 at an instance that does not)."""
    from abpl.diagnostics import SourceFile
    from abpl.syntax import ast
    from abpl.syntax.parser import parse_program

    imports: list[dict[Path, ast.ImportDecl]] = []
    for path, text in zip(paths, sources):
        program = parse_program(SourceFile(str(path), text), sink)
        found = {}
        for item in program.items if program else ():
            if isinstance(item, ast.ImportDecl) and item.is_file:
                found[(path.parent / item.target).resolve()] = item
        imports.append(found)
    if sink.has_errors:
        return paths[0]
    help_ = (
        'each instance imports the same domain file (`import "domain.abpl";`) and declares '
        "its own objects, groups and goals"
    )
    if not imports[0]:
        sink.report(
            "E0801", f"`{paths[0].name}` imports no domain file", _start(paths[0]), help=help_
        )
        return paths[0]
    shared = [p for p in imports[0] if all(p in found for found in imports[1:])]
    for path, found in zip(paths[1:], imports[1:]):
        if not any(p in found for p in shared):
            wanted = next(iter(imports[0])).name
            first_import = next(iter(found.values()), None)
            sink.report(
                "E0801",
                f"the instances do not share one domain file: `{path.name}` does not import "
                f"`{wanted}`, which `{paths[0].name}` imports",
                first_import.span if first_import else _start(path),
                help=help_,
            )
    return shared[0] if shared else paths[0]


def _start(path: Path):
    from abpl.diagnostics.span import Span

    return Span(str(path), 1, 1, 1, 1)


def _first_difference(a: str, b: str) -> str:
    for x, y in zip(a.splitlines(), b.splitlines()):
        if x != y:
            return f"`{x.strip()}` against `{y.strip()}`"
    return "one is longer"
