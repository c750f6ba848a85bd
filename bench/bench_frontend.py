"""Front-end benchmarks, printed as figures (nothing is asserted).

1. Cold `abpl check` of Listing 2: a fresh interpreter per run, median of N runs, against
   the 0.3 s target, split into interpreter start, imports and parse+check (with the LALR
   tables loaded from the cache, and built from scratch as on the first run after install).
2. Parse+check throughput on a generated 10,000-line program, in lines per second.

    .venv/bin/python bench/bench_frontend.py [--runs N] [--lines N]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
LISTING2 = ROOT / "tests" / "unit" / "data" / "listing2-lack-blueprint.abpl"
TARGET = 0.3  # seconds, cold `abpl check` of Listing 2


PROBE = """
import sys, time
t0 = time.perf_counter()
import abpl.cli, abpl.api
t1 = time.perf_counter()
from abpl.syntax.parser import default_parser
default_parser()
t2 = time.perf_counter()
status = abpl.cli.main(["check", sys.argv[1]])
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2, status)
"""


def probe_runs(env: dict[str, str], runs: int, fresh_cache: bool = False) -> list[list[float]]:
    """Per run: [wall, imports, tables, parse+check]; the rest of the wall time is the
    interpreter's own start and exit."""
    out = []
    for _ in range(runs):
        run_env = dict(env)
        if fresh_cache:
            run_env["ABPL_CACHE_DIR"] = tempfile.mkdtemp(prefix="abpl-bench-cache-")
        start = time.perf_counter()
        proc = subprocess.run(
            [sys.executable, "-c", PROBE, str(LISTING2)],
            env=run_env,
            cwd=ROOT,
            capture_output=True,
            text=True,
        )
        elapsed = time.perf_counter() - start
        if proc.returncode != 0 or not proc.stdout.strip().endswith(" 0"):
            raise SystemExit(f"the probe failed ({proc.returncode}):\n{proc.stderr}")
        imports, tables, check, _ = proc.stdout.split()
        out.append([elapsed, float(imports), float(tables), float(check)])
    return out


def wall(cmd: list[str], env: dict[str, str], runs: int) -> float:
    """Median wall time of `cmd` in a new process, in seconds."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        proc = subprocess.run(cmd, env=env, cwd=ROOT, capture_output=True, text=True)
        times.append(time.perf_counter() - start)
        if proc.returncode != 0:
            raise SystemExit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{proc.stderr}")
    return statistics.median(times)


def cold_check(runs: int) -> None:
    py = sys.executable
    with tempfile.TemporaryDirectory(prefix="abpl-bench-cache-") as cache:
        env = {**os.environ, "PYTHONPATH": str(ROOT), "ABPL_CACHE_DIR": cache}
        subprocess.run([py, "-m", "abpl", "check", str(LISTING2)], env=env, cwd=ROOT, check=True)
        total = wall([py, "-m", "abpl", "check", str(LISTING2)], env, runs)
        bare = wall([py, "-c", "pass"], env, runs)
        warm = [statistics.median(col) for col in zip(*probe_runs(env, runs), strict=True)]
        fresh = probe_runs(env, max(3, runs // 2), fresh_cache=True)
        first = [statistics.median(col) for col in zip(*fresh, strict=True)]
    verdict = "meets" if total < TARGET else "MISSES"
    print(f"cold `abpl check` of Listing 2 (a new process each run, median of {runs})")
    print(
        f"  total                    {total * 1000:7.1f} ms   {verdict} the "
        f"{TARGET * 1000:.0f} ms target ({total / TARGET:.2f} of it)"
    )
    print(
        f"  interpreter start+exit   {(warm[0] - sum(warm[1:])) * 1000:7.1f} ms   "
        f"(`python -c pass`: {bare * 1000:.1f} ms)"
    )
    print(f"  imports (abpl, lark)     {warm[1] * 1000:7.1f} ms")
    print(f"  LALR tables from cache   {warm[2] * 1000:7.1f} ms")
    print(f"  parse + check + report   {warm[3] * 1000:7.1f} ms")
    print(
        f"  first run (no cache)     {first[0] * 1000:7.1f} ms   (building the tables: "
        f"{first[2] * 1000:.1f} ms)"
    )


def generate(lines: int) -> str:
    """A clean program of about `lines` lines: one block of types, objects, an action and a
    goal per `i`, each block referring to the previous one."""
    out = ["// generated for bench/bench_frontend.py", "type Room {}", "object room(Room){}"]
    i = 0
    while len(out) < lines:
        prev = f"Part{i - 1}" if i else "Room"
        out += [
            f"type Spot{i} {{",
            "  property(Object) attached_to = None;",
            "  property(bool) free = True;",
            "}",
            f"type Part{i} : Base{i} {{",
            f"  group hole(Spot{i})[4]{{}}",
            f"  object lid(Spot{i}){{ free = False; }}",
            "  property(bool) done;",
            "}",
            f"type Base{i} {{",
            f"  property({prev}) next;",
            "  property(Room) at = room;",
            "}",
            f"object part{i}(Part{i}){{ hole[1].free = False; at = room; }}",
            f"group spare{i}(Part{i})[2]{{ lid.attached_to = part{i}; }}",
            f"action fit{i}(p(Part{i}), s(Spot{i}), r(Room)) {{",
            "  pre {",
            "    p.hole[0].free && s.attached_to == None;",
            "    p.at == r || !(p.done);",
            "  }",
            "  post {",
            "    p.hole[0].attached_to = s;",
            "    p.hole[0].free = False;",
            "    p.done = True;",
            "  }",
            "}",
            f"goal fitted{i}() {{",
            f"  part{i}.done;",
            "}",
        ]
        i += 1
    return "\n".join(out) + "\n"


def throughput(lines: int, repeats: int = 3) -> None:
    from abpl.api import check_text, parse
    from abpl.syntax.parser import default_parser

    default_parser()  # tables loaded once, as in any process
    text = generate(lines)
    n = text.count("\n")
    result = check_text(text, "generated.abpl")
    if not result.ok or result.diagnostics:
        raise SystemExit(
            f"the generated program does not check clean: "
            f"{[d.message for d in result.diagnostics[:3]]}"
        )
    parse_times, check_times = [], []
    for _ in range(repeats):
        start = time.perf_counter()
        parse(text, "generated.abpl")
        parse_times.append(time.perf_counter() - start)
        start = time.perf_counter()
        check_text(text, "generated.abpl")
        check_times.append(time.perf_counter() - start)
    p, c = statistics.median(parse_times), statistics.median(check_times)
    print(f"parse+check throughput on a generated {n}-line program (median of {repeats})")
    print(f"  parse only               {p * 1000:7.1f} ms   {n / p:10,.0f} lines/s")
    print(f"  parse + check            {c * 1000:7.1f} ms   {n / c:10,.0f} lines/s")
    print(f"  check share              {(c - p) / c:7.0%}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=11, help="runs per cold measurement")
    parser.add_argument("--lines", type=int, default=10_000, help="size of the generated program")
    args = parser.parse_args()
    cold_check(args.runs)
    print()
    throughput(args.lines)


if __name__ == "__main__":
    main()
