"""Benchmarks of the compiler back end (issue 3). Prints figures; asserts nothing.

    .venv/bin/python bench/bench_solve.py [--quick]

1. cold start: `abpl solve` of Listing 2 (fresh processes; target < 0.5 s median of 5)
   and `abpl check` (< 0.3 s), beside Fast Downward through unified-planning;
2. a Lack-like problem with N legs, N = 4 ... 64, checked, lowered, solved with
   lama-first, lifted and replayed, with the previous encoding and today's side by side
   (issue 9 target: N = 64 at least 5x faster than 7.3 s);
3. IPC gripper prob01-prob20 (4 to 42 balls), generated as ABPL from the IPC problem files
   (bench/ipc_gripper.py): Fast Downward astar(lmcut()) on the IPC PDDL, on our lowering with
   symmetry breaking only (`--no-counting`), and the pipeline with the counting lowering
   (targets: every problem optimal at length 3n-1 within 60 s and replayed; prob07 >= 100x
   fewer expanded states than the symmetry lowering).

`--only cold|lack|gripper` runs one section.
"""

from __future__ import annotations

import argparse
import os
import re
import signal
import statistics
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SHARED = ROOT.parent / "shared"
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from lack_like import lack_like  # noqa: E402


def _cold(args: list[str], env: dict[str, str] | None = None) -> tuple[float, float]:
    """Wall time and CPU time (user + system, the whole process tree) of one fresh
    `abpl ARGS` process. CPU time does not grow with other load on the machine."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        [sys.executable, "-m", "abpl", *args], cwd=ROOT, check=True, capture_output=True, env=env
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


def _bytecode_env(prefix: Path) -> dict[str, str]:
    """The environment with compiled bytecode kept (in `prefix`, not in the tree), as an
    installed package has it: PYTHONDONTWRITEBYTECODE (set on some machines) makes every
    run compile abpl from source, about 0.1 s of CPU (`python -X importtime`, cProfile)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env["PYTHONPYCACHEPREFIX"] = str(prefix)
    return env


def cold_start(runs: int) -> None:
    """Issue 9 item 4: cold `abpl solve` Listing 2 under 0.5 s (median), cold `abpl check`
    under 0.3 s; side by side with the previous path (Fast Downward through
    unified-planning's engines, still reachable as `--planner fast-downward`)."""
    listing2 = str(SHARED / "paper" / "listing2-lack-blueprint.abpl")
    rows = [
        ("abpl check", ["check", listing2], 0.3),
        ("abpl solve (FD direct)", ["solve", listing2], 0.5),
        ("abpl solve --optimal (FD direct)", ["solve", listing2, "--optimal"], 0.5),
        (
            "abpl solve --planner fast-downward",
            ["solve", listing2, "--planner", "fast-downward"],
            None,
        ),
    ]
    import tempfile

    load_before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory(prefix="abpl-pyc-") as pyc:
        modes = {"as this shell runs it": None, "bytecode kept": _bytecode_env(Path(pyc))}
        if "PYTHONDONTWRITEBYTECODE" not in os.environ:
            modes = {"bytecode kept": None}
        for _, args, _ in rows[:2]:  # fill the bytecode cache
            _cold(args, modes.get("bytecode kept"))
        walls = {(m, label): [] for m in modes for label, _, _ in rows}
        cpus = {(m, label): [] for m in modes for label, _, _ in rows}
        for _ in range(runs):  # interleaved, so that load on the machine hits every row alike
            for mode, env in modes.items():
                for label, args, _ in rows:
                    wall, cpu = _cold(args, env)
                    walls[mode, label].append(wall)
                    cpus[mode, label].append(cpu)
    print(f"Cold start, Listing 2, median of {runs} fresh processes (measured in this run):")
    for mode in modes:
        print(f"  {mode}:")
        print(f"    {'':38} {'wall s':>7} {'CPU s':>7}")
        for label, _, target in rows:
            med = statistics.median(walls[mode, label])
            cpu = statistics.median(cpus[mode, label])
            verdict = (
                ""
                if target is None
                else (f"  target < {target} s: {'met' if med < target else 'MISSED'}")
            )
            print(f"    {label:38} {med:7.2f} {cpu:7.2f}{verdict}")
    mode = next(iter(modes))
    walls = {label: walls[mode, label] for label, _, _ in rows}
    direct = statistics.median(walls["abpl solve (FD direct)"])
    via_up = statistics.median(walls["abpl solve --planner fast-downward"])
    print(f"  ratio via unified-planning / direct (wall): {via_up / direct:.1f}x")
    print(
        f"  (load average {load_before:.1f} before and {os.getloadavg()[0]:.1f} after the run, "
        f"on {os.cpu_count()} CPUs)"
    )


def lack_scaling(sizes: list[int]) -> None:
    """Lack-like N legs with Fast Downward lama-first through `solve_checked` (what `abpl
    solve` runs: check, lower, FD direct, lift, replay), two encodings side by side: the
    previous one (`LowerOptions(pairing=False, fold=False)`: every leg may go to every
    hole, one schema per witness of `flip_table`) and today's (legs paired with holes by
    index, the witness chain folded; abpl/lower/matching.py, abpl/lower/fold.py)."""
    import resource

    from abpl.api import check_text
    from abpl.lower import LowerOptions
    from abpl.pipeline import solve_checked

    encodings = {
        "previous": LowerOptions(pairing=False, fold=False),
        "today": LowerOptions(),
    }
    print(
        "\nLack-like table with N legs (check + lower + Fast Downward lama-first + lift + replay):"
    )
    print(
        f"{'N':>4} | {'previous: wall s':>16} {'CPU s':>6} {'schemas':>7} | "
        f"{'today: wall s':>13} {'CPU s':>6} {'schemas':>7} | {'steps':>5} {'replays':>7} "
        f"{'speed-up':>8}"
    )
    last = None
    for n in sizes:
        cells, steps, ok = [], 0, True
        for options in encodings.values():
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            own = time.process_time()
            start = time.perf_counter()
            checked = check_text(lack_like(n), f"lack{n}.abpl")
            sol = solve_checked(checked, options=options, timeout=300)
            wall = time.perf_counter() - start
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = time.process_time() - own
            cpu += (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            schemas = len(sol.lowered.task.schemas) if sol.lowered else 0
            cells.append((wall, cpu, schemas))
            ok &= sol.replayed
            steps = len(sol.steps)
        (w0, c0, s0), (w1, c1, s1) = cells
        print(
            f"{n:>4} | {w0:>16.2f} {c0:>6.2f} {s0:>7} | {w1:>13.2f} {c1:>6.2f} {s1:>7} | "
            f"{steps:>5} {'yes' if ok else 'NO':>7} {w0 / w1:>7.1f}x"
        )
        last = (n, w0, w1, c0, c1)
    if last and last[0] == 64:
        n, w0, w1, c0, c1 = last
        print(
            f"N = 64: previous encoding {w0:.2f} s ({c0:.2f} s CPU), today {w1:.2f} s "
            f"({c1:.2f} s CPU): {w0 / w1:.1f}x wall, {c0 / c1:.1f}x CPU; issue 9 target: "
            f"under {7.3 / 5:.2f} s (5x faster than 7.3 s on an idle machine): wall "
            f"{'met' if w1 < 7.3 / 5 else 'MISSED'}, CPU time (what an idle machine's wall "
            f"time would be) {'met' if c1 < 7.3 / 5 else 'MISSED'}"
            f" (load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)"
        )


def _fd(
    domain: Path, problem: Path, search: str, limit: float = 60
) -> tuple[float, int | None, int | None]:
    """Fast Downward with `--search SEARCH`: (seconds, expanded states, plan length)."""
    t, expanded, plan = _fd_run(domain, problem, [], ["--search", search], limit)
    return t, expanded, (len(plan) if plan is not None else None)


def _fd_run(
    domain: Path, problem: Path, driver_opts: list[str], search_opts: list[str], limit: float
) -> tuple[float, int | None, list[str] | None]:
    """The bundled Fast Downward driver, in a scratch folder of its own (it writes
    output.sas and the plan file there, and deletes an existing plan file first); `limit`
    seconds for the whole run. Returns (seconds, expanded states, plan lines or None)."""
    import tempfile

    import up_fast_downward

    driver = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    with tempfile.TemporaryDirectory(prefix="abpl-bench-") as scratch:
        plan_file = Path(scratch) / "plan"
        start = time.perf_counter()
        # the driver's own limit counts CPU time; on a loaded machine wall time is what we
        # promise, so the whole process group (driver and search) is ended at `limit`
        proc = subprocess.Popen(
            [
                sys.executable,
                str(driver),
                *driver_opts,
                "--overall-time-limit",
                f"{int(limit)}s",
                "--plan-file",
                str(plan_file),
                str(domain.resolve()),
                str(problem.resolve()),
                *search_opts,
            ],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
            cwd=scratch,
            start_new_session=True,
        )
        try:
            stdout, _ = proc.communicate(timeout=limit)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.communicate()
            return time.perf_counter() - start, None, None
        elapsed = time.perf_counter() - start
        plan = None
        if plan_file.exists():
            lines = plan_file.read_text(encoding="utf-8").splitlines()
            plan = [ln for ln in lines if ln.startswith("(")]
    expanded = re.findall(r"Expanded (\d+) state", stdout)
    return elapsed, int(expanded[-1]) if expanded else None, plan


def _lowered_fd(text: str, name: str, counting: bool, limit: float):
    """Fast Downward astar(lmcut()) on our lowering of an ABPL program (symmetry on)."""
    import tempfile

    from abpl.api import check_text
    from abpl.lower import LowerOptions, lower_model
    from abpl.lower.pddl import save_pddl, write_pddl

    checked = check_text(text, name)
    lowered = lower_model(checked.model, checked.sink, LowerOptions(counting=counting))
    pddl = write_pddl(lowered)
    with tempfile.TemporaryDirectory() as tmp:
        save_pddl(pddl, Path(tmp))
        return _fd(Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl", "astar(lmcut())", limit)


def _counted_solve(text: str, name: str, limit: float):
    """The whole pipeline with counting (the default): plan, lift, replay."""
    from abpl.pipeline import solve_text

    start = time.perf_counter()
    sol = solve_text(text, name, optimal=True, timeout=limit)
    wall = time.perf_counter() - start
    return sol, wall


def gripper(problems: list[int], limit: float = 60) -> None:
    """IPC gripper prob01 ... prob20 as ABPL: the IPC PDDL, our lowering with symmetry
    breaking only, and with counting, all with Fast Downward astar(lmcut()), `limit` s each.
    A column stops after its first time-out (the next problems are larger)."""
    from functools import partial

    from ipc_gripper import gripper_abpl, read_problem

    ipc = SHARED / "ipc" / "gripper"
    if not (ipc / "domain.pddl").exists():
        print("\nIPC gripper: skipped (../shared/ipc/gripper is absent)")
        return
    print(
        f"\nIPC gripper, Fast Downward astar(lmcut()), {limit:.0f} s per run, measured in this run"
        " (expanded states / seconds; '-' after a time-out in that column):"
    )
    head = (
        f"{'problem':8} {'balls':>5} {'IPC opt':>7} | {'FD on IPC PDDL':>20} | "
        f"{'symmetry lowering':>20} | {'counting lowering':>20} {'length':>6} {'replays':>7}"
    )
    print(head)
    print("-" * len(head))
    dead = {"ipc": False, "sym": False}
    all_ok, ratios = True, {}

    def cell(key: str, run) -> tuple[str, int | None]:
        if dead[key]:
            return f"{'-':>20}", None
        t, exp, length = run()
        if length is None:
            dead[key] = True
            return f"{'> ' + str(int(limit)) + ' s':>20}", None
        return f"{exp:>11,} {t:>7.2f} s", exp

    for k in problems:
        path = ipc / f"prob{k:02d}.pddl"
        problem = read_problem(path.read_text(encoding="utf-8"))
        n = len(problem.balls)
        text = gripper_abpl(problem)
        name = f"gripper-prob{k:02d}.abpl"
        ipc_cell, _ = cell("ipc", partial(_fd, ipc / "domain.pddl", path, "astar(lmcut())", limit))
        sym_cell, sym_exp = cell("sym", partial(_lowered_fd, text, name, False, limit))
        sol, wall = _counted_solve(text, name, limit)
        ok = sol.status == "solved-optimally" and len(sol.steps) == 3 * n - 1 and sol.replayed
        all_ok &= ok and wall <= limit
        if sym_exp and sol.expanded_states:
            ratios[k] = sym_exp / sol.expanded_states
        counted = (
            f"{sol.expanded_states or 0:>11,} {wall:>7.2f} s"
            if sol.status == "solved-optimally"
            else f"{sol.status:>20}"
        )
        print(
            f"prob{k:02d}   {n:>5} {3 * n - 1:>7} | {ipc_cell} | {sym_cell} | {counted} "
            f"{len(sol.steps):>6} {'yes' if sol.replayed else 'NO':>7}"
        )
    print(
        "counting: every problem solved optimally at the IPC optimal length 3n-1, replayed, "
        f"within {limit:.0f} s: {'met' if all_ok else 'MISSED'}"
    )
    if 7 in ratios:
        print(
            f"prob07: symmetry lowering / counting lowering expanded states = {ratios[7]:.0f}x "
            f"(target >= 100x: {'met' if ratios[7] >= 100 else 'MISSED'})"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="smaller sizes, gripper prob01-prob08 only",
    )
    parser.add_argument("--only", choices=("cold", "lack", "gripper"), help="one section")
    args = parser.parse_args()
    if args.only in (None, "cold"):
        cold_start(3 if args.quick else 5)
    if args.only in (None, "lack"):
        lack_scaling([4, 8, 16] if args.quick else [4, 8, 16, 32, 48, 64])
    if args.only not in (None, "gripper"):
        return
    gripper(list(range(1, 9)) if args.quick else list(range(1, 21)))


if __name__ == "__main__":
    main()
