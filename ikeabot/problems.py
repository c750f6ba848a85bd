"""The back end's one way of reporting a problem: data, rendered in one place.

Every phase of the robot back end (kit, preplan, blueprint, dispatch, sim, demo) reports what
is wrong as a `Problem`: where (a file and a field, or a part, robot or step), what, and the
exit code it ends the run with. Warnings go to a `ProblemSink`; an error that ends a phase is
raised as `BackendError` carrying its Problem. The CLI renders both with `render()`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

# Exit codes shared by the `ikeabot` commands.
EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_CANNOT_BUILD, EXIT_BUG = 0, 1, 2, 3, 70


@dataclass(frozen=True)
class Problem:
    """What is wrong and where: `where` is e.g. `kit.yaml: leg.holes[0].position` or `leg[2]`."""

    message: str
    where: str = ""
    severity: str = "error"  # "error" | "warning" | "note"
    exit_code: int = EXIT_FAILED
    notes: tuple[str, ...] = ()

    def render(self) -> str:
        head = (
            f"{self.severity}: {self.where}: {self.message}"
            if self.where
            else (f"{self.severity}: {self.message}")
        )
        return "\n".join([head, *(f"  = note: {n}" for n in self.notes)])


def at(file: str, field_path: str = "") -> str:
    """The `where` of a problem in a file, optionally at a field (`lack.yaml: leg.center`)."""
    return f"{file}: {field_path}" if field_path else file


class BackendError(Exception):
    """An error that ends a back-end phase; carries its Problem."""

    def __init__(self, problem: Problem) -> None:
        super().__init__(problem.render())
        self.problem = problem

    @property
    def exit_code(self) -> int:
        return self.problem.exit_code

    def render(self) -> str:
        return self.problem.render()


@dataclass
class ProblemSink:
    """Collects the warnings (and errors) a phase reports without stopping."""

    problems: list[Problem] = field(default_factory=list)

    def warn(self, message: str, where: str = "", notes: tuple[str, ...] = ()) -> None:
        self.problems.append(Problem(message, where, "warning", EXIT_OK, notes))

    def report(self, problem: Problem) -> None:
        self.problems.append(problem)

    @property
    def warnings(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "warning"]

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "error"]

    def render(self) -> str:
        return "\n".join(p.render() for p in self.problems)
