"""The default planner: the Fast Downward that up-fast-downward installs, run directly.

No unified-planning engine is involved (importing them costs about 1 s). We write the
lowered task as PDDL (`pddl_text`), run FD's two components as the driver would -- the
translator (`python -m fast_downward.translate`) and the search binary on its SAS output --
each as a bounded child process (`processes.run_child`), and read the plan file and the
statistics. The search configurations are the driver's own: its `lama-first` alias, and
`astar(lmcut())` for optimal plans. Exit codes follow FD's documentation
(https://www.fast-downward.org/latest/documentation/exit-codes/, `driver/returncodes.py`).
"""

from __future__ import annotations

import importlib.util
import os
import re
import sys
from dataclasses import dataclass
from pathlib import Path

from abpl.lower.ir import Task
from abpl.solve.limits import Deadline
from abpl.solve.pddl_text import plan_args, task_pddl
from abpl.solve.processes import ChildOutcome, run_child, scratch_folder
from abpl.solve.result import (
    NO_ANSWER,
    SOLVED,
    SOLVED_OPTIMALLY,
    UNSOLVABLE,
    PlannerUnavailable,
    PlanStep,
    SolveResult,
)

NAME, OPTIMAL_NAME = "fast-downward", "fast-downward-opt"
SATISFICING_ALIAS = "lama-first"
OPTIMAL_SEARCH = ["--search", "astar(lmcut())"]

# FD exit codes (driver/returncodes.py)
_PROVEN = {10: "TRANSLATE_UNSOLVABLE", 11: "SEARCH_UNSOLVABLE"}
_NO_ANSWER = {
    12: "the planner found no plan, but it is not complete, so the problem may still be solvable",
    13: "no plan within the search's cost bound",
    20: "the planner ran out of memory (translator)",
    21: "the planner ran out of time (translator)",
    22: "the planner ran out of memory",
    23: "the planner ran out of time",
    24: "the planner ran out of memory and time",
}
_MEMOUT, _TIMEOUT = {20, 22, 24}, {21, 23}


@dataclass(frozen=True)
class Installation:
    """Where up-fast-downward keeps FD: the translator's package folder and the search."""

    root: Path  # .../up_fast_downward/downward
    bin: Path  # builds/release/bin (holds `downward` and the `fast_downward` package)

    @property
    def search(self) -> Path:
        return self.bin / ("downward.exe" if os.name == "nt" else "downward")

    def search_options(self, optimal: bool) -> list[str]:
        if optimal:
            return list(OPTIMAL_SEARCH)
        return list(_driver_aliases(self.root)[SATISFICING_ALIAS])


def find_installation() -> Installation:
    """The FD bundled with up-fast-downward, found through the import system."""
    spec = importlib.util.find_spec("up_fast_downward")
    if spec is None or not spec.submodule_search_locations:
        raise PlannerUnavailable(
            "Fast Downward is not installed: install up-fast-downward "
            "(`pip install up-fast-downward`), or choose a planner with --planner"
        )
    root = Path(next(iter(spec.submodule_search_locations))) / "downward"
    inst = Installation(root, root / "builds" / "release" / "bin")
    if not inst.search.exists() or not (inst.bin / "fast_downward" / "translate").is_dir():
        raise PlannerUnavailable(f"the Fast Downward build in {root} is incomplete")
    return inst


def solve_task(
    task: Task,
    *,
    optimal: bool,
    deadline: Deadline,
    memory: int | None,
) -> SolveResult:
    """Plan for `task` with FD; the plan's steps name the task's own schemas and objects."""
    inst = find_installation()
    name = OPTIMAL_NAME if optimal else NAME
    if not task.goal:  # FD's optimal configurations refuse `(:goal (and))`
        return SolveResult(
            SOLVED_OPTIMALLY if optimal else SOLVED,
            name,
            0.0,
            [],
            0,
            "SOLVED_OPTIMALLY" if optimal else "SOLVED_SATISFICING",
            "the goal is empty: the empty plan reaches it",
            cost=0,
        )
    text = task_pddl(task)
    with scratch_folder() as scratch:
        (scratch / "domain.pddl").write_text(text.domain, encoding="utf-8")
        (scratch / "problem.pddl").write_text(text.problem, encoding="utf-8")
        try:
            result = _run(inst, scratch, name, optimal, deadline, memory)
            # the writer puts root-typed parameters last: back to the schema's order
            result.plan = [
                PlanStep(p.action, plan_args(task, p.action, p.args)) for p in result.plan
            ]
            return result
        except OSError as err:  # the child could not start (e.g. too little --memory)
            why = f"the planner could not start: {err.strerror or err}"
            return SolveResult(NO_ANSWER, name, 0.0, [], None, why)


@dataclass(frozen=True)
class Translation:
    """What FD's translator made of a PDDL pair."""

    returncode: int | None  # None: killed at the timeout
    operators: int | None  # its "Translator operators: N" line
    sas_bytes: int  # size of the SAS file it wrote (0: none)
    output: str  # its stdout and stderr
    elapsed_s: float

    @property
    def ok(self) -> bool:
        return self.returncode == 0 and self.sas_bytes > 0


def translate(
    domain: Path, problem: Path, *, timeout: float, memory: int | None = None
) -> Translation:
    """Run FD's translator alone on PDDL files, in a scratch folder removed afterwards,
    the child killed at `timeout` seconds (and bounded to `memory` bytes)."""
    inst = find_installation()
    with scratch_folder() as scratch:
        _copy_pair(domain, problem, scratch)
        log = scratch / "log.txt"
        outcome = _translate(inst, scratch, log, Deadline(timeout), memory)
        sas = scratch / "output.sas"
        output = _read_log(log)
        return Translation(
            None if outcome.timed_out else outcome.returncode,
            _last_int(r"Translator operators: (\d+)", output),
            sas.stat().st_size if sas.exists() else 0,
            output,
            outcome.elapsed_s,
        )


def solve_files(
    domain: Path,
    problem: Path,
    *,
    optimal: bool,
    timeout: float,
    memory: int | None = None,
) -> SolveResult:
    """Plan for PDDL files (written by anyone, e.g. IPC's) as `solve_task` does for a task;
    the plan's steps are as FD prints them."""
    inst = find_installation()
    name = OPTIMAL_NAME if optimal else NAME
    with scratch_folder() as scratch:
        _copy_pair(domain, problem, scratch)
        return _run(inst, scratch, name, optimal, Deadline(timeout), memory)


def _copy_pair(domain: Path, problem: Path, scratch: Path) -> None:
    (scratch / "domain.pddl").write_bytes(Path(domain).read_bytes())
    (scratch / "problem.pddl").write_bytes(Path(problem).read_bytes())


def _translate(
    inst: Installation, scratch: Path, log: Path, deadline: Deadline, memory: int | None
) -> ChildOutcome:
    """The translator on scratch/{domain,problem}.pddl, writing scratch/output.sas."""
    env = {**os.environ, "PYTHONPATH": _path_with(inst.bin)}
    # -S: the translator needs only the standard library and its own package (on
    # PYTHONPATH, as the driver sets it); skipping site-packages' .pth files saves start-up
    return run_child(
        [sys.executable, "-S", "-m", "fast_downward.translate", "domain.pddl", "problem.pddl"]
        + ["--sas-file", "output.sas"],
        cwd=scratch,
        log=log,
        deadline=deadline.at,
        memory=memory,
        env=env,
    )


def _read_log(log: Path) -> str:
    return log.read_text(encoding="utf-8", errors="replace") if log.exists() else ""


def _run(
    inst: Installation,
    scratch: Path,
    name: str,
    optimal: bool,
    deadline: Deadline,
    memory: int | None,
) -> SolveResult:
    log = scratch / "log.txt"
    translate = _translate(inst, scratch, log, deadline, memory)
    elapsed = translate.elapsed_s
    code = None if translate.timed_out else translate.returncode
    if code == 0:
        search = run_child(
            [str(inst.search), *inst.search_options(optimal)]
            + ["--internal-plan-file", "sas_plan"],
            cwd=scratch,
            log=log,
            stdin=scratch / "output.sas",
            deadline=deadline.at,
            memory=memory,
        )
        elapsed += search.elapsed_s
        code = search.returncode
    output = _read_log(log)
    expanded = _last_int(r"Expanded (\d+) state", output)
    if code is None:
        why = f"the planner ran out of time ({deadline.seconds:g} s)"
        return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, output)
    if code == 0 and not (scratch / "sas_plan").exists():
        why = "the planner failed: it reported success but wrote no plan file"
        return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, output)
    if code == 0:
        plan_text = (scratch / "sas_plan").read_text(encoding="utf-8")
        status = SOLVED_OPTIMALLY if optimal else SOLVED
        detail = "SOLVED_OPTIMALLY" if optimal else "SOLVED_SATISFICING"
        cost = _last_int(r"; cost = (\d+)", plan_text)
        return SolveResult(
            status, name, elapsed, _read_plan(plan_text), expanded, detail, output, cost=cost
        )
    if code in _PROVEN:
        return SolveResult(UNSOLVABLE, name, elapsed, [], expanded, "UNSOLVABLE_PROVEN", output)
    if code in _NO_ANSWER:
        why = _NO_ANSWER[code]
        if code in _MEMOUT and memory is not None:
            why += f" (limit {memory // 2**20} MB, --memory)"
        return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, output)
    tail = " | ".join(output.strip().splitlines()[-3:])
    why = f"the planner failed (Fast Downward exit code {code}): {tail}"
    return SolveResult(NO_ANSWER, name, elapsed, [], expanded, why, output)


def _read_plan(text: str) -> list[PlanStep]:
    """FD's plan file: one `(action arg ...)` a line, then `; cost = N (unit cost)`."""
    steps = []
    for line in text.splitlines():
        line = line.strip()
        if not line or line.startswith(";"):
            continue
        words = line.strip("()").split()
        steps.append(PlanStep(words[0], tuple(words[1:])))
    return steps


def _last_int(pattern: str, text: str) -> int | None:
    found = re.findall(pattern, text)
    return int(found[-1]) if found else None


def _path_with(folder: Path) -> str:
    old = os.environ.get("PYTHONPATH")
    return str(folder) if not old else f"{folder}{os.pathsep}{old}"


def _driver_aliases(root: Path) -> dict[str, list[str]]:
    """The FD driver's ALIASES table, loaded from its own source (not copied)."""
    package = "_abpl_fd_driver"
    if package not in sys.modules:
        spec = importlib.util.spec_from_file_location(
            package, root / "driver" / "__init__.py", submodule_search_locations=[]
        )
        module = importlib.util.module_from_spec(spec)
        module.__path__ = [str(root / "driver")]
        sys.modules[package] = module
        spec.loader.exec_module(module)
    return importlib.import_module(f"{package}.aliases").ALIASES
