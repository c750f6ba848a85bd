"""The whole Lack demo, headless: wall time, makespan against its lower bound, pose errors,
and per-action simulated durations beside the paper's (one run; nothing is asserted).

Run: python bench/bench_demo.py [--seed N] [--out DIR] [--no-gif] [--robots a,b,...]
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ikeabot.cli import default_kit  # noqa: E402
from ikeabot.demo.run import DEFAULT_ROBOTS, DemoOptions, run_demo  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=None)
    ap.add_argument("--no-gif", action="store_true")
    ap.add_argument("--robots", default=",".join(DEFAULT_ROBOTS))
    args = ap.parse_args()
    kit = default_kit("lack")
    if kit is None:
        print("no Lack kit found", file=sys.stderr)
        return 1
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="ikeabot_demo_"))
    opts = DemoOptions(
        kit,
        out,
        seed=args.seed,
        robots=tuple(args.robots.split(",")),
        frame_period=0.0 if args.no_gif else 1.0,
        progress=False,
    )
    t0 = time.perf_counter()
    res = run_demo(opts, log=lambda s: None)
    wall = time.perf_counter() - t0
    r = res.report
    print(f"success {r['success']}  upright {r['upright']}  robots {', '.join(r['robots'])}")
    print(
        f"makespan {r['makespan_s']:.1f} s (simulated)  lower bound {r['lower_bound_s']:.1f} s  "
        f"ratio {r['ratio']:.3f}  (bound parts: "
        + ", ".join(f"{k} {v:.1f}" for k, v in r["bound"]["parts"].items())
        + ")"
    )
    print(
        f"wall {wall:.1f} s: "
        + ", ".join(f"{k} {v:.1f}" for k, v in r["wall_s"].items())
        + f"; sim/wall {r['sim_time_s'] / wall:.1f}x; {r['gif']['frames']} GIF frames, "
        f"{r['trace']['samples']} trace samples at {r['trace']['hz']:g} Hz"
    )
    print(f"{'part':10s} {'spot':18s} {'pos mm':>7s} {'rot deg':>8s}")
    for part, e in r["final_pose_error"].items():
        print(
            f"{part:10s} {str(e['spot']):18s} {e['position_m'] * 1000:7.2f} "
            f"{e['rotation_deg']:8.3f}"
        )
    print(
        f"{'action':11s} {'n':>2s} {'mean s':>7s} {'min':>6s} {'max':>6s} {'paper s':>8s} "
        f"{'ratio':>6s}"
    )
    for action, d in r["durations_by_action"].items():
        paper = d["paper_s"]
        ratio = f"{d['mean_s'] / paper:6.2f}" if paper else "     -"
        print(
            f"{action:11s} {d['n']:2d} {d['mean_s']:7.1f} {d['min_s']:6.1f} {d['max_s']:6.1f} "
            f"{paper if paper else '-':>8} {ratio}"
        )
    failed = [s for s in r["steps"] if not s["ok"]]
    for s in failed:
        print(f"retried: step {s['step']} {s['action']} at {s['start']:.1f} s: {s['message']}")
    if r["aborted"]:
        print(f"aborted: {r['aborted']}")
    print(f"output in {out}")
    return 0 if r["success"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
