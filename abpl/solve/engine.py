"""Solving a lowered problem with any unified-planning engine (Fast Downward by default)."""

from __future__ import annotations

import contextlib
import re
import tempfile
import time
from dataclasses import dataclass, field

from abpl.lower.problem import Lowered
from abpl.lower.to_up import to_up

DEFAULT_PLANNER = "fast-downward"
OPTIMAL_PLANNER = "fast-downward-opt"

# our statuses, as the CLI reports them
SOLVED, SOLVED_OPTIMALLY = "solved", "solved-optimally"
UNSOLVABLE, NO_ANSWER = "unsolvable", "no-answer"


@dataclass
class PlanStep:
    action: str  # the lowered action (schema) name
    args: tuple[str, ...]  # object names, in the schema's parameter order


@dataclass
class SolveResult:
    status: str  # SOLVED, SOLVED_OPTIMALLY, UNSOLVABLE or NO_ANSWER
    planner: str
    time_s: float
    plan: list[PlanStep] = field(default_factory=list)
    expanded_states: int | None = None
    detail: str = ""  # the engine's own status, or why there is no answer
    log: str = ""

    @property
    def solved(self) -> bool:
        return self.status in (SOLVED, SOLVED_OPTIMALLY)


class PlannerUnavailable(Exception):
    """The requested engine is not installed or cannot take this problem."""

    def __init__(self, message: str, features: frozenset[str] = frozenset()) -> None:
        super().__init__(message)
        self.features = features  # the problem's features, when the engine rejected them


def available_planners() -> list[str]:
    """Installed unified-planning engines that produce plans."""
    from unified_planning.environment import get_environment

    engines = get_environment().factory.engines
    return sorted(n for n, cls in engines.items() if cls.is_oneshot_planner())


def solve(
    lowered: Lowered,
    planner: str | None = None,
    optimal: bool = False,
    timeout: float | None = None,
) -> SolveResult:
    from unified_planning.engines import OptimalityGuarantee
    from unified_planning.engines import PlanGenerationResultStatus as S
    from unified_planning.environment import get_environment
    from unified_planning.shortcuts import OneshotPlanner

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False
    name = planner or (OPTIMAL_PLANNER if optimal else DEFAULT_PLANNER)
    if name not in env.factory.engines:
        raise PlannerUnavailable(
            f"planner `{name}` is not installed; available: " + ", ".join(available_planners())
        )
    up = to_up(lowered.task, optimal_metric=optimal)
    engine_cls = env.factory.engine(name)
    if optimal and not engine_cls.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY):
        raise PlannerUnavailable(f"planner `{name}` gives no optimality guarantee")
    if not engine_cls.supports(up.problem.kind):
        features = frozenset(_kind_features(up.problem.kind))
        raise PlannerUnavailable(
            f"planner `{name}` does not support this problem ({', '.join(sorted(features))})",
            features,
        )
    start = time.perf_counter()
    # Fast Downward's driver writes its translation to `output.sas` in the working
    # directory: two solves sharing one (parallel tests, two shells) read each other's task
    with tempfile.TemporaryDirectory(prefix="abpl-solve-") as scratch, contextlib.chdir(scratch):
        with OneshotPlanner(name=name) as engine:
            result = engine.solve(up.problem, timeout=timeout)
    elapsed = time.perf_counter() - start
    log = "\n".join(m.message for m in (result.log_messages or []))
    expanded = _expanded(log)
    status = result.status
    if status in (S.SOLVED_SATISFICING, S.SOLVED_OPTIMALLY):
        steps = [
            PlanStep(ai.action.name, tuple(str(p) for p in ai.actual_parameters))
            for ai in result.plan.actions
        ]
        ours = SOLVED_OPTIMALLY if status == S.SOLVED_OPTIMALLY else SOLVED
        return SolveResult(ours, name, elapsed, steps, expanded, status.name, log)
    if status == S.UNSOLVABLE_PROVEN:
        return SolveResult(UNSOLVABLE, name, elapsed, [], expanded, status.name, log)
    why = {
        S.TIMEOUT: "the planner ran out of time",
        S.MEMOUT: "the planner ran out of memory",
        S.UNSOLVABLE_INCOMPLETELY: "the planner found no plan, but it is not complete, so "
        "the problem may still be solvable",
        S.UNSUPPORTED_PROBLEM: "the planner does not support this problem",
        S.INTERNAL_ERROR: "the planner failed",
    }.get(status, status.name)
    return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, log)


def _expanded(log: str) -> int | None:
    found = re.findall(r"Expanded (\d+) state", log)
    return int(found[-1]) if found else None


def _kind_features(kind) -> set[str]:
    return {f.lower() for f in kind.features}
