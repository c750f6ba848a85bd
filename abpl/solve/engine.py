"""Solving a lowered problem: Fast Downward run directly by default, any unified-planning
engine by name (`--planner`)."""

from __future__ import annotations

from abpl.lower.problem import Lowered
from abpl.solve.limits import Deadline
from abpl.solve.result import (
    NO_ANSWER,
    SOLVED,
    SOLVED_OPTIMALLY,
    UNSOLVABLE,
    PlannerUnavailable,
    PlanStep,
    SolveResult,
    UnknownPlanner,
)

DEFAULT_PLANNER = "fast-downward"
OPTIMAL_PLANNER = "fast-downward-opt"

__all__ = [
    "DEFAULT_PLANNER",
    "NO_ANSWER",
    "OPTIMAL_PLANNER",
    "SOLVED",
    "SOLVED_OPTIMALLY",
    "UNSOLVABLE",
    "PlanStep",
    "PlannerUnavailable",
    "SolveResult",
    "UnknownPlanner",
    "available_planners",
    "solve",
]


def available_planners() -> list[str]:
    """Planners `--planner` accepts: the installed unified-planning engines that plan."""
    from abpl.solve.up_engines import available_planners as engines

    return engines()


def solve(
    lowered: Lowered,
    planner: str | None = None,
    optimal: bool = False,
    timeout: float | None = None,
    memory: int | None = None,
    deadline: Deadline | None = None,
) -> SolveResult:
    """Plan for `lowered`. Without `planner`, Fast Downward (lama-first, or astar(lmcut())
    when `optimal`) runs directly; a name goes through unified-planning's engines. The
    planner gets `timeout` seconds, or what is left of `deadline`; `memory` bytes bound it."""
    if deadline is None:
        deadline = Deadline(timeout)
    if planner is None:
        from abpl.solve.downward import solve_task

        return solve_task(lowered.task, optimal=optimal, deadline=deadline, memory=memory)
    from abpl.solve.up_engines import solve_with_engine

    return solve_with_engine(lowered, planner, optimal=optimal, deadline=deadline, memory=memory)
