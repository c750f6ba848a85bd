"""`ikeabot trials KIT --runs N --faults SPEC --seed S [--workers W] [--address ADDR]`.

Every trial is a Ray task (`num_cpus=1`) running `episode.run_trial` in its own worker
process with its own pybullet client; at most W run at once. A local Ray with W CPUs by
default, an existing cluster with `--address` (checked to answer before anything runs).
Writes DIR/trials.json, DIR/makespan.png and each run's demo report in DIR/runs/seed-S/.
Exit 0 when every trial ran (assembled or not), 1 when one crashed, 2 for bad input.

trials.json's `runner` says where the wall time went: Ray's start, each trial's CPU s and
wall span in its worker, how busy the workers were, and the tail (the last trial running
while the other workers had nothing left to do). docs/faults.md ("Speed") has the figures.
"""

from __future__ import annotations

import json
import os
import socket
import sys
import time
from collections.abc import MutableMapping
from pathlib import Path

from ikeabot.problems import EXIT_FAILED, EXIT_OK, EXIT_USAGE, Problem

#: Ray's observability that a trials run does not read (usage stats, metrics, task events,
#: event stats: the runner keeps its own figures), off unless the user set them. Ray's C++
#: configuration reads these when `ray` is imported; the processes `ray.init` starts (GCS,
#: raylet, workers) inherit them.
QUIET_RAY_ENV = (
    ("RAY_USAGE_STATS_ENABLED", "0"),
    ("RAY_enable_metrics_collection", "0"),
    ("RAY_task_events_report_interval_ms", "0"),
    ("RAY_event_stats", "0"),
)


def quiet_ray(environ: MutableMapping[str, str]) -> None:
    """Set `QUIET_RAY_ENV` in ``environ`` where the user has not set them (before `import ray`)."""
    for key, value in QUIET_RAY_ENV:
        environ.setdefault(key, value)


def _usage(message: str, where: str) -> int:
    print(Problem(message, where).render(), file=sys.stderr)
    return EXIT_USAGE


def address_problem(address: str, timeout: float = 3.0) -> str | None:
    """Why a Ray address cannot be used (None when its GCS port answers)."""
    if address in ("auto", "local"):
        return None
    text = address.removeprefix("ray://")
    host, _, port = text.rpartition(":")
    if not host or not port.isdigit():
        return f"`{address}` is not HOST:PORT"
    try:
        with socket.create_connection((host, int(port)), timeout=timeout):
            return None
    except OSError as err:
        return f"nothing answers at {address} ({err.strerror or err})"


def _event_problem(spec, kit: Path, robots) -> tuple[str, str] | None:
    """What is wrong with the spec's events for this kit's blueprint (a part not in the kit,
    an action not in the recipe), as (message, where), or None."""
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.faults import FaultSpecError
    from ikeabot.kit import load_kit

    bp = make_blueprint(load_kit(kit), robots)
    try:
        spec.check_events(bp.parts, [*bp.kinds, *bp.kinds.values()])
    except FaultSpecError as err:
        return err.message, f"--faults: {err.where}"
    return None


def cmd_trials(args) -> int:
    from ikeabot.cli import resolve_kit
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.faults import DEFAULT_FAULTS, FaultSpecError, parse_faults
    from ikeabot.problems import BackendError

    if args.runs < 1:
        return _usage("must be 1 or more", "--runs")
    if args.workers < 1:
        return _usage("must be 1 or more", "--workers")
    if args.seed < 0:
        return _usage("must be 0 or more", "--seed")
    spec_text = DEFAULT_FAULTS if args.faults is None else args.faults
    try:
        spec = parse_faults(spec_text)
        spec.check_robots(DEFAULT_ROBOTS)
    except FaultSpecError as err:
        return _usage(err.message, f"--faults: {err.where}")
    try:
        kit = resolve_kit(args.kit)
    except BackendError as err:
        print(err.render(), file=sys.stderr)
        return err.exit_code
    if spec.forced or any(b.on is not None for b in spec.breakdowns):
        problem = _event_problem(spec, kit, DEFAULT_ROBOTS)  # before any trial starts
        if problem is not None:
            return _usage(*problem)
    quiet_ray(os.environ)
    try:
        import ray
    except ImportError:
        return _usage("needs Ray: pip install 'ikeabot[cluster]'", "--workers")
    if args.address:
        problem = address_problem(args.address)
        if problem is not None:
            return _usage(problem, "--address")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.time()
    trials, ray_start = _run_all(ray, args, kit, spec.text(), out)
    wall = time.time() - t0
    runner = runner_figures(trials, t0, wall, ray_start, args.workers)
    from ikeabot.trials.stats import summarise, write_histogram

    trials.sort(key=lambda t: t["seed"])
    summary = summarise(trials)
    doc = {
        "command": "ikeabot trials " + " ".join(sys.argv[2:])
        if sys.argv[1:2] == ["trials"]
        else "",
        "kit": str(kit),
        "faults": spec.text(),
        "seed": args.seed,
        "runs": args.runs,
        "workers": args.workers,
        "address": args.address,
        "wall_s": round(wall, 2),
        "runner": runner,
        "summary": summary,
        "trials": trials,
    }
    (out / "trials.json").write_text(json.dumps(doc, indent=2) + "\n", encoding="utf-8")
    write_histogram(out / "makespan.png", trials, f"{kit.stem} trials")
    _table(summary, trials, wall, out, runner)
    return EXIT_FAILED if summary["crashed"] else EXIT_OK


def timed_trial(kit: str, seed: int, faults: str, out: str, max_time: float) -> dict:
    """`episode.run_trial` in a worker, with the worker's pid, its CPU s and its wall span
    (epoch seconds: the workers of a local Ray share the driver's clock)."""
    from ikeabot.trials.episode import run_trial

    c0, t0 = time.process_time(), time.time()
    rec = run_trial(kit, seed, faults, out, max_time)
    rec["runner"] = {
        "worker": os.getpid(),
        "cpu_s": round(time.process_time() - c0, 2),
        "start": round(t0, 3),
        "end": round(time.time(), 3),
    }
    return rec


def runner_figures(trials: list[dict], t0: float, wall: float, ray_start: float, w: int) -> dict:
    """Where the wall time went: Ray's start, the first trial's start, the workers' busy
    share, the tail, the trials' CPU (crashed workers leave no span: they are skipped)."""
    spans = [t["runner"] for t in trials if "runner" in t]
    if not spans:
        return {"ray_start_s": round(ray_start, 2)}
    first = min(s["start"] for s in spans) - t0
    ends = sorted(s["end"] for s in spans)
    busy = sum(s["end"] - s["start"] for s in spans)
    # the tail: from the moment a worker found the queue empty to the last trial's end
    tail = ends[-1] - ends[-min(w, len(ends))] if len(ends) >= w else 0.0
    return {
        "ray_start_s": round(ray_start, 2),
        "first_trial_start_s": round(first, 2),
        "workers_seen": len({s["worker"] for s in spans}),
        "busy_share": round(busy / (w * wall), 3) if wall > 0 else 0.0,
        "tail_s": round(tail, 2),
        "trial_cpu_s": round(sum(s["cpu_s"] for s in spans), 2),
        "trial_wall_s": round(busy, 2),
        "cpu_per_trial_wall": round(sum(s["cpu_s"] for s in spans) / busy, 3) if busy else 0.0,
    }


def _run_all(ray, args, kit: Path, faults: str, out: Path) -> tuple[list[dict], float]:
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    t_ray = time.perf_counter()
    if args.address:
        ray.init(address=args.address, include_dashboard=False, log_to_driver=False)
    else:
        ray.init(num_cpus=args.workers, include_dashboard=False, log_to_driver=False)
    ray_start = time.perf_counter() - t_ray
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(timed_trial)
        seeds = list(range(args.seed, args.seed + args.runs))
        pending: dict = {}
        results: list[dict] = []
        bar = Progress(
            TextColumn("[bold]trials"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.description}"),
            console=Console(stderr=True),
            disable=args.no_progress,
        )
        with bar:
            tid = bar.add_task("", total=len(seeds))
            queue = list(seeds)
            while queue or pending:
                while queue and len(pending) < args.workers:
                    s = queue.pop(0)
                    ref = task.remote(
                        str(kit), s, faults, str(out / "runs" / f"seed-{s}"), args.max_time
                    )
                    pending[ref] = s
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    s = pending.pop(ref)
                    try:
                        rec = ray.get(ref)
                    except Exception as err:  # noqa: BLE001 - a dead worker: recorded, not fatal
                        rec = {
                            "seed": s,
                            "success": False,
                            "crashed": True,
                            "why": f"crashed: the worker died ({type(err).__name__})",
                        }
                    results.append(rec)
                    ok = sum(1 for r in results if r.get("success"))
                    bar.update(tid, advance=1, description=f"{ok} assembled")
        return results, ray_start
    finally:
        ray.shutdown()


def _table(summary: dict, trials: list[dict], wall: float, out: Path, runner: dict) -> None:
    from rich.console import Console
    from rich.table import Table

    con = Console(stderr=False)
    t = Table(title="trials")
    for col in ("seed", "result", "makespan s", "faults", "recoveries", "re-plans", "worst mm"):
        t.add_column(col)
    for r in trials:
        t.add_row(
            str(r["seed"]),
            "assembled" if r.get("success") else ("CRASHED" if r.get("crashed") else "FAILED"),
            f"{r['makespan_s']:.1f}" if r.get("makespan_s") is not None else "-",
            ", ".join(f"{k} {v}" for k, v in r.get("faults_by_kind", {}).items()) or "-",
            ", ".join(f"{k} {v}" for k, v in r.get("recoveries_by_kind", {}).items()) or "-",
            str(r.get("replans", 0)),
            f"{r.get('worst_position_mm', 0):.2f}",
        )
    con.print(t)
    lo, hi = summary["wilson_95"]
    ms = summary["makespan_s"]
    con.print(
        f"{summary['assembled']}/{summary['runs']} assembled "
        f"(rate {summary['success_rate']:.2f}, 95% Wilson [{lo:.3f}, {hi:.3f}]), "
        f"{summary['crashed']} crashed; makespan median {ms.get('median', '-')} s; "
        f"recoveries {summary['recoveries_by_kind']}; wall {wall:.1f} s; wrote {out / 'trials.json'}"
    )
    for f in summary["failures"]:
        con.print(f"  seed {f['seed']}: {f['why']}")
    if "busy_share" in runner:
        con.print(
            f"runner: Ray start {runner['ray_start_s']:.1f} s, first trial at "
            f"{runner['first_trial_start_s']:.1f} s, workers busy {100 * runner['busy_share']:.0f} %"
            f" of the wall, tail {runner['tail_s']:.1f} s, trials {runner['trial_cpu_s']:.1f} CPU s"
            f" in {runner['trial_wall_s']:.1f} worker s ({runner['cpu_per_trial_wall']:.2f} CPU"
            " per worker s: the rest went to other processes)"
        )
