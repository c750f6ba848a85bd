"""`--planner NAME`: any installed unified-planning engine, under a hard deadline.

Engines differ in how they honour a timeout (pyperplan ignores it) and some start their
planner in a session of their own, so the engine runs in a forked child process
(`processes.run_forked`): the deadline and the memory bound hold for every engine, and the
child's whole process tree is killed when the wait ends.
"""

from __future__ import annotations

import contextlib
import pickle
import tempfile
import time
import warnings

from abpl.lower.problem import Lowered
from abpl.solve.limits import Deadline
from abpl.solve.processes import run_forked, scratch_folder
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


def available_planners() -> list[str]:
    """Installed unified-planning engines that produce plans (meta-engines such as
    `oversubscription[...]` left out: they need problems of another kind)."""
    from unified_planning.environment import get_environment

    factory = get_environment().factory
    return sorted(
        n for n in factory.engines if "[" not in n and factory.engine(n).is_oneshot_planner()
    )


def solve_with_engine(
    lowered: Lowered,
    name: str,
    *,
    optimal: bool,
    deadline: Deadline,
    memory: int | None,
) -> SolveResult:
    from unified_planning.engines import OptimalityGuarantee
    from unified_planning.environment import get_environment

    from abpl.lower.to_up import to_up

    env = get_environment()
    env.credits_stream = None
    env.error_used_name = False
    planners = available_planners()
    if name not in planners:
        what = "is not a planner" if name in env.factory.engines else "is not installed"
        raise UnknownPlanner(f"planner `{name}` {what}", planners)
    up = to_up(lowered.task, optimal_metric=optimal)
    engine_cls = env.factory.engine(name)
    if optimal and not engine_cls.satisfies(OptimalityGuarantee.SOLVED_OPTIMALLY):
        raise PlannerUnavailable(f"planner `{name}` gives no optimality guarantee")
    if not engine_cls.supports(up.problem.kind):
        features = frozenset(f.lower() for f in up.problem.kind.features)
        raise PlannerUnavailable(
            f"planner `{name}` does not support this problem ({', '.join(sorted(features))})",
            features,
        )
    with scratch_folder() as scratch:
        answer = scratch / "result.pickle"

        def work() -> None:
            # FD via UP writes output.sas to the cwd, and UP's own temporary files go to
            # tempfile's folder: both inside our scratch folder, removed however this ends
            tempfile.tempdir = str(scratch)
            with contextlib.chdir(scratch):
                result = _solve_in_child(up.problem, name, deadline)
            answer.write_bytes(pickle.dumps(result))

        outcome = run_forked(work, deadline=deadline.at, memory=memory)
        if outcome.timed_out:
            why = f"the planner ran out of time ({deadline.seconds:g} s)"
            return SolveResult(NO_ANSWER, name, outcome.elapsed_s, detail=why, via=_VIA)
        if outcome.returncode != 0 or not answer.exists():
            why = f"the planner failed (its process exited with code {outcome.returncode})"
            if memory is not None:
                why += f"; it may have run out of memory (limit {memory // 2**20} MB, --memory)"
            return SolveResult(NO_ANSWER, name, outcome.elapsed_s, detail=why, via=_VIA)
        return pickle.loads(answer.read_bytes())


_VIA = "unified-planning"


def _solve_in_child(problem, name: str, deadline: Deadline) -> SolveResult:
    from unified_planning.engines import PlanGenerationResultStatus as S
    from unified_planning.shortcuts import OneshotPlanner

    start = time.perf_counter()
    with OneshotPlanner(name=name) as engine, warnings.catch_warnings():
        # "Pyperplan does not support timeout": the deadline is enforced from outside
        warnings.simplefilter("ignore", UserWarning)
        result = engine.solve(problem, timeout=deadline.remaining())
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
        return SolveResult(ours, name, elapsed, steps, expanded, status.name, log, _VIA)
    if status == S.UNSOLVABLE_PROVEN:
        return SolveResult(UNSOLVABLE, name, elapsed, [], expanded, status.name, log, _VIA)
    why = {
        S.TIMEOUT: "the planner ran out of time",
        S.MEMOUT: "the planner ran out of memory",
        S.UNSOLVABLE_INCOMPLETELY: "the planner found no plan, but it is not complete, so "
        "the problem may still be solvable",
        S.UNSUPPORTED_PROBLEM: "the planner does not support this problem",
        S.INTERNAL_ERROR: "the planner failed",
    }.get(status, status.name)
    return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, log, _VIA)


def _expanded(log: str) -> int | None:
    import re

    found = re.findall(r"Expanded (\d+) state", log)
    return int(found[-1]) if found else None
