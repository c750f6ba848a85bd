"""Benchmarks of the compiler back end (issue 3). Prints figures; asserts nothing.

    .venv/bin/python bench/bench_solve.py [--quick]

1. cold start: `abpl solve` of Listing 2 (fresh processes; target < 0.5 s median of 5)
   and `abpl check` (< 0.3 s), beside Fast Downward through unified-planning;
2. a Lack-like problem with N legs, N = 4 ... 64, checked, lowered and solved (target: N = 64
   in < 10 s);
3. IPC gripper prob06 (14 balls): Fast Downward astar(lmcut()) on the original PDDL against
   the same planner on our lowering of examples/abpl/gripper.abpl, with and without
   symmetry breaking (targets: >= 100x fewer expanded states, <= 1/10 of the time, length 41).
"""

from __future__ import annotations

import argparse
import os
import re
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


def _cold(args: list[str]) -> tuple[float, float]:
    """Wall time and CPU time (user + system, the whole process tree) of one fresh
    `abpl ARGS` process. CPU time does not grow with other load on the machine."""
    import resource

    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([sys.executable, "-m", "abpl", *args], cwd=ROOT, check=True, capture_output=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu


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
    walls: dict[str, list[float]] = {label: [] for label, _, _ in rows}
    cpus: dict[str, list[float]] = {label: [] for label, _, _ in rows}
    for _ in range(runs):  # interleaved, so that load on the machine hits every row alike
        for label, args, _ in rows:
            wall, cpu = _cold(args)
            walls[label].append(wall)
            cpus[label].append(cpu)
    print(f"Cold start, Listing 2, median of {runs} fresh processes (measured in this run):")
    print(f"  {'':38} {'wall s':>7} {'CPU s':>7}")
    for label, _, target in rows:
        med, cpu = statistics.median(walls[label]), statistics.median(cpus[label])
        verdict = (
            ""
            if target is None
            else (f"  target < {target} s: {'met' if med < target else 'MISSED'}")
        )
        print(f"  {label:38} {med:7.2f} {cpu:7.2f}{verdict}")
    direct = statistics.median(walls["abpl solve (FD direct)"])
    via_up = statistics.median(walls["abpl solve --planner fast-downward"])
    print(f"  ratio via unified-planning / direct (wall): {via_up / direct:.1f}x")
    print(f"  (load average during the run: {os.getloadavg()[0]:.1f} on {os.cpu_count()} CPUs)")


def lack_scaling(sizes: list[int]) -> None:
    from abpl.api import check_text
    from abpl.lower import lower_model
    from abpl.solve.engine import solve

    print("\nLack-like table with N legs (check + lower + Fast Downward lama-first):")
    print(
        f"{'N':>4} {'steps':>6} {'ops(PDDL)':>9} {'check s':>8} {'lower s':>8} {'solve s':>8}"
        f" {'total s':>8} {'expanded':>9}"
    )
    for n in sizes:
        t0 = time.perf_counter()
        checked = check_text(lack_like(n), f"lack{n}.abpl")
        t1 = time.perf_counter()
        lowered = lower_model(checked.model, checked.sink)
        t2 = time.perf_counter()
        result = solve(lowered)
        t3 = time.perf_counter()
        from abpl.lift.lifting import lift_plan

        steps = lift_plan(lowered, result.plan)
        ops = re.findall(r"Translator operators: (\d+)", result.log)
        print(
            f"{n:>4} {len(steps):>6} {ops[-1] if ops else '?':>9} {t1 - t0:>8.2f} "
            f"{t2 - t1:>8.2f} {t3 - t2:>8.2f} {t3 - t0:>8.2f} {result.expanded_states or 0:>9}"
        )
    print("target: N = 64 in < 10 s")


def _fd(domain: Path, problem: Path, search: str) -> tuple[float, int | None, int | None]:
    """The bundled Fast Downward driver, in a scratch folder of its own (it writes
    output.sas and the plan file there, and deletes an existing plan file first)."""
    import tempfile

    import up_fast_downward

    driver = Path(up_fast_downward.__file__).parent / "downward" / "fast-downward.py"
    with tempfile.TemporaryDirectory(prefix="abpl-bench-") as scratch:
        start = time.perf_counter()
        out = subprocess.run(
            [
                sys.executable,
                str(driver),
                "--plan-file",
                str(Path(scratch) / "plan"),
                str(domain.resolve()),
                str(problem.resolve()),
                "--search",
                search,
            ],
            capture_output=True,
            text=True,
            cwd=scratch,
        )
        elapsed = time.perf_counter() - start
    expanded = re.findall(r"Expanded (\d+) state", out.stdout)
    length = re.findall(r"Plan length: (\d+) step", out.stdout)
    return elapsed, int(expanded[-1]) if expanded else None, int(length[-1]) if length else None


def gripper(include_original: bool) -> None:
    import tempfile

    from abpl.api import check_file
    from abpl.lower import LowerOptions, lower_model
    from abpl.lower.pddl import save_pddl, write_pddl

    print("\nIPC gripper prob06 (14 balls), Fast Downward astar(lmcut()), measured in this run:")
    rows = []
    if include_original:
        ipc = SHARED / "ipc" / "gripper"
        rows.append(
            ("original PDDL", *_fd(ipc / "domain.pddl", ipc / "prob06.pddl", "astar(lmcut())"))
        )
    checked = check_file(ROOT / "examples" / "abpl" / "gripper.abpl")
    for label, symmetry in (("ABPL, no symmetry", False), ("ABPL, symmetry", True)):
        lowered = lower_model(checked.model, checked.sink, LowerOptions(symmetry=symmetry))
        text, _ = write_pddl(lowered, optimal=True)
        with tempfile.TemporaryDirectory() as tmp:
            save_pddl(text, Path(tmp))
            rows.append(
                (
                    label,
                    *_fd(Path(tmp) / "domain.pddl", Path(tmp) / "problem.pddl", "astar(lmcut())"),
                )
            )
    print(f"{'':20} {'time s':>8} {'expanded':>10} {'length':>7}")
    for label, t, exp, length in rows:
        print(f"{label:20} {t:>8.2f} {exp or 0:>10} {length or 0:>7}")
    if include_original:
        base, ours = rows[0], rows[-1]
        print(
            f"ratio original / ABPL with symmetry: expanded {base[2] / ours[2]:.0f}x "
            f"(target >= 100x), time {base[1] / ours[1]:.1f}x (target >= 10x)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--quick",
        action="store_true",
        help="smaller sizes and no original gripper run (about 30 s)",
    )
    args = parser.parse_args()
    cold_start(3 if args.quick else 5)
    lack_scaling([4, 8, 16] if args.quick else [4, 8, 16, 32, 48, 64])
    gripper(include_original=not args.quick)


if __name__ == "__main__":
    main()
