"""The implementations a run can test: our compiler in process, or any command that follows
the command-line contract of docs/conformance.md."""

from __future__ import annotations

import os
import shlex
import subprocess
from dataclasses import dataclass
from pathlib import Path

from abpl.conformance.answers import (
    CheckAnswer,
    ContractError,
    Diag,
    SolveAnswer,
    diagnostics_from_json,
    solve_from_json,
)

EXIT_CHECK = (0, 1)  # clean (warnings allowed) / errors reported
EXIT_SOLVE = {"solved-optimally": 0, "solved": 0, "unsolvable": 3}


class Unavailable(Exception):
    """This implementation cannot answer this kind of question (the check is skipped)."""


@dataclass(frozen=True)
class Builtin:
    """The ABPL compiler of this package, called through its Python API."""

    timeout: float = 120.0
    readers: bool = False  # also read the emitted PDDL with independent readers
    name: str = "abpl (built in)"

    def check(self, path: Path) -> CheckAnswer:
        from abpl.api import check_file

        result = check_file(path)
        return CheckAnswer(0 if result.ok else 1, _diags(result.diagnostics))

    def check_recipe(self, program: Path, recipe: Path) -> CheckAnswer:
        from abpl.api import check_file
        from abpl.lift.reading import check_recipe_file

        result = check_file(program)
        if result.model is not None:
            check_recipe_file(result.model, str(recipe), result.sink)
        return CheckAnswer(1 if result.sink.has_errors else 0, _diags(result.diagnostics))

    def solve(self, path: Path) -> SolveAnswer:
        from abpl.api import check_file
        from abpl.lift.recipe import recipe_text
        from abpl.pipeline import solve_checked
        from abpl.solve.engine import PlannerUnavailable

        try:
            sol = solve_checked(check_file(path), optimal=True, timeout=self.timeout)
        except PlannerUnavailable as err:
            raise Unavailable(f"no optimal planner installed ({err})") from None
        return SolveAnswer(sol.status, len(sol.steps), recipe_text(sol.steps))

    def emit_pddl(self, path: Path) -> dict[str, str] | None:
        """domain.pddl and problem.pddl as `abpl compile` writes them (for snapshots)."""
        from abpl.api import check_file
        from abpl.lower import lower_model
        from abpl.lower.pddl import pddl_name, write_pddl

        checked = check_file(path)
        if checked.model is None:
            return None
        lowered = lower_model(checked.model, checked.sink)
        if lowered is None or checked.sink.has_errors:
            return None
        name = pddl_name(path.stem)  # as `abpl compile` names them
        text = write_pddl(lowered, name, name)
        return {"domain.pddl": text.domain, "problem.pddl": text.problem}


def _diags(diagnostics) -> tuple[Diag, ...]:
    return tuple(
        Diag(
            d.code,
            d.severity.value,
            d.span.file if d.span else None,
            d.span.line if d.span else None,
        )
        for d in diagnostics
    )


@dataclass(frozen=True)
class Command:
    """Another implementation, run as a command per case. Each template is a command line
    in which `{file}` (and for recipes `{recipe}`) stand for absolute paths; it runs in the
    case's folder. A missing template means the implementation is not asked that question."""

    check_template: str
    solve_template: str | None = None
    recipe_template: str | None = None
    timeout: float = 120.0

    @property
    def name(self) -> str:
        return self.check_template

    def check(self, path: Path) -> CheckAnswer:
        run = self._run(self.check_template, path.parent, file=path)
        return _check_answer(run)

    def check_recipe(self, program: Path, recipe: Path) -> CheckAnswer:
        if self.recipe_template is None:
            raise Unavailable("no --impl-recipe command")
        run = self._run(self.recipe_template, recipe.parent, file=program, recipe=recipe)
        return _check_answer(run)

    def solve(self, path: Path) -> SolveAnswer:
        if self.solve_template is None:
            raise Unavailable("no --impl-solve command")
        run = self._run(self.solve_template, path.parent, file=path)
        answer = solve_from_json(run.stdout)
        wanted = EXIT_SOLVE.get(answer.status)
        if wanted is not None and run.returncode != wanted:
            raise ContractError(
                f"status {answer.status!r} needs exit status {wanted}, got {run.returncode}"
                + _stderr_tail(run)
            )
        return answer

    def _run(self, template: str, cwd: Path, **paths: Path) -> subprocess.CompletedProcess:
        try:
            words = shlex.split(template)
        except ValueError as err:
            raise ContractError(f"cannot split the command {template!r}: {err}") from None
        for key in paths:
            if not any(f"{{{key}}}" in w for w in words):
                raise ContractError(f"the command {template!r} has no {{{key}}}")
        argv = [_substitute(w, paths) for w in words]
        try:
            return subprocess.run(
                argv,
                cwd=cwd,
                capture_output=True,
                text=True,
                timeout=self.timeout,
                stdin=subprocess.DEVNULL,
                env={**os.environ, "NO_COLOR": "1"},
            )
        except subprocess.TimeoutExpired:
            raise ContractError(f"no answer within {self.timeout:g} s") from None
        except OSError as err:
            raise ContractError(f"cannot run {argv[0]!r}: {err.strerror}") from None


def _substitute(word: str, paths: dict[str, Path]) -> str:
    for key, path in paths.items():
        word = word.replace(f"{{{key}}}", str(path))
    return word


def _stderr_tail(run: subprocess.CompletedProcess) -> str:
    tail = run.stderr.strip().splitlines()[-3:]
    return ("; stderr: " + " | ".join(tail)) if tail else ""


def _check_answer(run: subprocess.CompletedProcess) -> CheckAnswer:
    if run.returncode not in EXIT_CHECK:
        raise ContractError(
            f"check must exit with 0 or 1, got {run.returncode}" + _stderr_tail(run)
        )
    return CheckAnswer(run.returncode, diagnostics_from_json(run.stdout))
