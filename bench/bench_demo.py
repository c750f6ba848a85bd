"""The whole demo, headless, per kit: makespan against its lower bound, wall time, real-time
factor, pose errors, and per-action simulated durations beside the paper's (nothing is
asserted; one run per kit, side by side).

Run: python bench/bench_demo.py [--kit K ...] [--seed N] [--out DIR] [--no-gif] [--robots a,b]
K is a kit name under examples/kits or a kit YAML path (default: lack). A kit the robots
cannot build is listed with the reason (exit 3 of `ikeabot demo`).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ikeabot.cli import resolve_kit  # noqa: E402
from ikeabot.demo.run import DEFAULT_ROBOTS, DemoOptions, run_demo  # noqa: E402
from ikeabot.problems import BackendError  # noqa: E402


def run_one(kit_text: str, args, out_root: Path) -> dict:
    kit = resolve_kit(kit_text)
    out = out_root / kit.stem
    opts = DemoOptions(
        kit,
        out,
        seed=args.seed,
        robots=tuple(args.robots.split(",")),
        frame_period=0.0 if args.no_gif else 1.0,
        progress=False,
    )
    t0 = time.perf_counter()
    try:
        res = run_demo(opts, log=lambda s: None)
    except BackendError as err:
        return {"kit": kit.stem, "error": err.render(), "code": err.exit_code}
    wall = time.perf_counter() - t0
    r = res.report
    if args.verbose:
        _details(r, out)
    return {
        "kit": kit.stem,
        "success": r["success"],
        "makespan": r["makespan_s"],
        "bound": r["lower_bound_s"],
        "ratio": r["ratio"],
        "wall": wall,
        "rtf": r["sim_time_s"] / wall,
        "worst_mm": max(e["position_m"] for e in r["final_pose_error"].values()) * 1000,
        "worst_deg": max(e["rotation_deg"] for e in r["final_pose_error"].values()),
        "aborted": r["aborted"],
    }


def _details(r: dict, out: Path) -> None:
    print(f"{'part':12s} {'spot':18s} {'pos mm':>7s} {'rot deg':>8s}")
    for part, e in r["final_pose_error"].items():
        print(
            f"{part:12s} {str(e['spot']):18s} {e['position_m'] * 1000:7.2f} "
            f"{e['rotation_deg']:8.3f}"
        )
    print(f"{'action':11s} {'n':>2s} {'mean s':>7s} {'min':>6s} {'max':>6s} {'planned s':>9s}")
    for action, d in r["durations_by_action"].items():
        planned = d["planned_s"]
        print(
            f"{action:11s} {d['n']:2d} {d['mean_s']:7.1f} {d['min_s']:6.1f} {d['max_s']:6.1f} "
            f"{planned:>9}"
        )
    for s in r["steps"]:
        if not s["ok"]:
            print(f"retried: step {s['step']} {s['action']} at {s['start']:.1f} s: {s['message']}")
    print(f"output in {out}")


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--kit", action="append", default=None, help="kit name or YAML (repeatable)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=None)
    ap.add_argument("--no-gif", action="store_true")
    ap.add_argument("--robots", default=",".join(DEFAULT_ROBOTS))
    ap.add_argument("-v", "--verbose", action="store_true", help="pose errors and durations")
    args = ap.parse_args()
    out_root = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="ikeabot_demo_"))
    rows = [run_one(k, args, out_root) for k in (args.kit or ["lack"])]
    print(
        f"{'kit':16s} {'ok':>3s} {'makespan s':>10s} {'bound s':>8s} {'ratio':>6s} "
        f"{'wall s':>7s} {'sim/wall':>8s} {'worst mm':>8s} {'worst deg':>9s}"
    )
    for r in rows:
        if "error" in r:
            first = r["error"].splitlines()[0]
            print(f"{r['kit']:16s} cannot be built (exit {r['code']}): {first}")
            continue
        print(
            f"{r['kit']:16s} {'yes' if r['success'] else 'NO':>3s} {r['makespan']:10.1f} "
            f"{r['bound']:8.1f} {r['ratio']:6.3f} {r['wall']:7.1f} {r['rtf']:8.2f} "
            f"{r['worst_mm']:8.2f} {r['worst_deg']:9.3f}"
        )
        if r["aborted"]:
            print(f"{'':16s} aborted: {r['aborted']}")
    print(f"output in {out_root}")
    return 0 if all(r.get("success") for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main())
