"""Running cases against an implementation and judging its answers.

Every case gets the `check` question (its diagnostics must be exactly its markers); a solve
case also gets `solve` (the optimal length, or proven unsolvable, and a recipe that *our*
interpreter replays to the goals); a recipe case gets `check-recipe`. Our own compiler is
also held to its PDDL snapshots.
"""

from __future__ import annotations

import fnmatch
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from abpl.conformance.answers import CheckAnswer, ContractError, SolveAnswer
from abpl.conformance.case import Case
from abpl.conformance.implementations import Builtin, Unavailable


@dataclass(frozen=True)
class Check:
    name: str  # check / solve / recipe / snapshot / reader NAME
    status: str  # pass / fail / skip
    detail: str = ""


@dataclass(frozen=True)
class Outcome:
    case: Case
    checks: tuple[Check, ...]
    time_s: float

    @property
    def status(self) -> str:
        """fail if any check failed, else pass if one passed, else skip."""
        states = {c.status for c in self.checks}
        if "fail" in states:
            return "fail"
        return "pass" if "pass" in states else "skip"

    @property
    def problems(self) -> list[str]:
        return [f"{c.name}: {c.detail}" for c in self.checks if c.status == "fail"]

    @property
    def skipped(self) -> list[str]:
        return [f"{c.name}: {c.detail}" for c in self.checks if c.status == "skip"]


def select(cases: Iterable[Case], patterns: list[str]) -> list[Case]:
    """The cases whose name or area contains one of the patterns (or whose name matches
    it as a glob)."""
    if not patterns:
        return list(cases)
    return [
        c
        for c in cases
        if any(p in c.name or p in c.area or fnmatch.fnmatchcase(c.name, p) for p in patterns)
    ]


def run_cases(
    cases: list[Case],
    impl,
    *,
    bless: bool = False,
    on_done: Callable[[Outcome], None] | None = None,
) -> list[Outcome]:
    out = []
    for case in cases:
        outcome = run_case(case, impl, bless=bless)
        out.append(outcome)
        if on_done is not None:
            on_done(outcome)
    return out


def run_case(case: Case, impl, *, bless: bool = False) -> Outcome:
    start = time.perf_counter()
    checks: list[Check] = []
    if case.kind == "recipe":
        checks.append(_guard("recipe", lambda: _judge_recipe(case, impl)))
    else:
        checks.append(_guard("check", lambda: _judge_check(case, impl.check(case.path))))
    if case.kind == "solve" and checks[0].status == "pass":
        checks.append(_guard("solve", lambda: _judge_solve(case, impl.solve(case.path))))
    if case.snapshot and isinstance(impl, Builtin):
        checks.append(_guard("snapshot", lambda: _judge_snapshot(case, impl, bless)))
    if _reads(case, impl) and checks[0].status == "pass":
        from abpl.conformance.readers import read_all

        checks += [Check(*r) for r in read_all(case.path, impl.timeout)]
    return Outcome(case, tuple(checks), time.perf_counter() - start)


def _reads(case: Case, impl) -> bool:
    return (
        isinstance(impl, Builtin) and impl.readers and case.kind != "recipe" and case.expect == "ok"
    )


def _guard(name: str, judge: Callable[[], list[str]]) -> Check:
    try:
        problems = judge()
    except Unavailable as err:
        return Check(name, "skip", str(err))
    except ContractError as err:
        return Check(name, "fail", f"broke the contract: {err}")
    except Exception as err:  # noqa: BLE001 - the built-in compiler crashed on this case
        return Check(name, "fail", f"internal error: {type(err).__name__}: {err}")
    return Check(name, "fail", "; ".join(problems)) if problems else Check(name, "pass")


def _judge_check(case: Case, answer: CheckAnswer, about: Path | None = None) -> list[str]:
    """Diagnostics located in `about` (the case file) must be exactly the markers."""
    about = (about or case.path).resolve()
    got, elsewhere = set(), []
    for d in answer.diagnostics:
        if d.file is None or d.line is None:
            elsewhere.append(f"{d.code} has no location")
        elif _same_file(d.file, about, case.path.parent):
            got.add((d.code, d.line))
        else:
            elsewhere.append(f"{d.code} points into {d.file}")
    problems = [f"missing {c} on line {n}" for c, n in sorted(case.expected - got)]
    problems += [f"unexpected {c} on line {n}" for c, n in sorted(got - case.expected)]
    problems += elsewhere
    has_error = any(d.severity == "error" for d in answer.diagnostics)
    if case.expect == "ok" and (answer.exit_status != 0 or has_error):
        problems.append(f"expected a clean check, got exit status {answer.exit_status}")
    if case.expect == "error" and (answer.exit_status != 1 or not has_error):
        problems.append(f"expected errors (exit status 1), got exit status {answer.exit_status}")
    return problems


def _same_file(name: str, path: Path, cwd: Path) -> bool:
    candidate = Path(name)
    if not candidate.is_absolute():
        candidate = cwd / candidate
    try:
        return candidate.resolve() == path
    except OSError:
        return False


def _judge_recipe(case: Case, impl) -> list[str]:
    assert case.program is not None
    return _judge_check(case, impl.check_recipe(case.program, case.path))


def _judge_solve(case: Case, answer: SolveAnswer) -> list[str]:
    if case.unsolvable:
        if answer.status != "unsolvable":
            return [f"expected proven unsolvable, got {answer.status!r}"]
        return []
    want = case.optimal_length
    if answer.status != "solved-optimally":
        return [f"expected an optimal plan of {want} steps, got {answer.status!r}"]
    problems = []
    if answer.plan_length != want:
        problems.append(f"optimal length {want}, got {answer.plan_length}")
    problems += _replay(case, answer.recipe, want)
    return problems


def _replay(case: Case, recipe: str, want: int | None) -> list[str]:
    """Our interpreter replays the implementation's recipe against the case's program."""
    from abpl.api import check_file
    from abpl.diagnostics import DiagnosticSink
    from abpl.lift.reading import check_recipe, read_recipe

    checked = check_file(case.path)
    if checked.model is None:
        return ["the case does not check clean with the reference compiler"]
    sink = DiagnosticSink()
    steps = read_recipe(recipe, "<recipe>", DiagnosticSink())
    problems = []
    if steps is not None and len(steps) != want:
        problems.append(f"the recipe has {len(steps)} steps, not {want}")
    if not check_recipe(checked.model, recipe, "<recipe>", sink):
        first = sink.sorted()[0] if sink.sorted() else None
        why = f"{first.code} {first.message}" if first else "it does not parse"
        problems.append(f"the recipe does not replay: {why}")
    return problems


def _judge_snapshot(case: Case, impl: Builtin, bless: bool) -> list[str]:
    emitted = impl.emit_pddl(case.path)
    if emitted is None:
        return ["the case does not lower"]
    folder = case.snapshot_dir
    if bless:
        folder.mkdir(exist_ok=True)
        for name, content in emitted.items():
            (folder / name).write_text(content, encoding="utf-8")
        return []
    problems = []
    for name, content in emitted.items():
        stored = folder / name
        if not stored.exists():
            problems.append(f"no snapshot {name} (run with --bless)")
        elif stored.read_text(encoding="utf-8") != content:
            problems.append(f"{name} differs from the emitted PDDL (--bless if meant)")
    return problems


def stale_snapshots(root: Path, cases: Iterable[Case]) -> list[Path]:
    """Snapshot folders without a `snapshot: true` case."""
    wanted = {c.snapshot_dir for c in cases if c.snapshot}
    return sorted(p for p in root.rglob("*.pddl") if p.is_dir() and p not in wanted)
