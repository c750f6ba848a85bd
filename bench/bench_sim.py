"""Simulated skill durations of the Lack scenario beside the paper's figures, and wall time.

Run: python bench/bench_sim.py [--no-flip] [--legs 1,3,2,0]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from ikeabot.sim.scenario import PAPER_SECONDS, run_lack_scenario  # noqa: E402
from ikeabot.sim.world import World  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--legs", default="1,3,2,0")
    ap.add_argument("--no-flip", action="store_true")
    ap.add_argument("--log", action="store_true")
    args = ap.parse_args()
    legs = tuple(int(s) for s in args.legs.split(",") if s)
    t0 = time.perf_counter()
    with World() as w:
        rep = run_lack_scenario(w, legs=legs, flip=not args.no_flip, log=args.log)
    wall = time.perf_counter() - t0
    print(
        f"{'skill':10s} {'n':>2s} {'sim mean s':>10s} {'min':>6s} {'max':>6s} {'paper s':>8s} {'ratio':>6s}"
    )
    for skill, paper in PAPER_SECONDS.items():
        d = rep.durations().get(skill, [])
        if not d:
            print(f"{skill:10s} {0:2d} {'-':>10s} {'':>6s} {'':>6s} {paper:8.0f}")
            continue
        mean = sum(d) / len(d)
        print(
            f"{skill:10s} {len(d):2d} {mean:10.1f} {min(d):6.1f} {max(d):6.1f} {paper:8.0f} {mean / paper:6.2f}"
        )
    failed = [r for r in rep.results if not r.ok]
    for r in failed:
        print(f"FAILED {r.skill}: {r.message}")
    worst_p = max((e[0] for e in rep.pose_errors.values()), default=0.0)
    worst_r = max((e[1] for e in rep.pose_errors.values()), default=0.0)
    print(f"upright={rep.upright} worst leg error {worst_p * 1000:.2f} mm {worst_r:.2f} deg")
    print(
        f"simulated {rep.makespan:.1f} s (sequential script), wall {wall:.1f} s, "
        f"sim/wall {rep.makespan / wall:.1f}x"
    )
    return 0 if rep.ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
