"""Simulation speed and skill durations.

Default (`--demo`): the Lack demo headless (no GIF, no progress bar), once with the stepping
before this bench measured it (`BASELINE_STEPPING`: 240 Hz physics, 60 Hz control, 80 solver
iterations), with the default (the same, sleeping bodies) and with `FAST_STEPPING` (120 Hz,
240 Hz while a press fit seats or a flip turns, sleeping), side by side in one run: real-time factor
(simulated s per wall s of the simulation loop), makespan, worst part error, success.
`--profile` adds a cProfile breakdown (physics substeps, IK, per-step Python) of the default
run; `--rows default` (a comma list of baseline, default, fast) runs only those.
`--scenario`: the sequential Lack script's skill durations beside the paper's figures.

`--tree DIR [DIR...]`: one Lack demo with the code of each source tree (e.g. an older commit,
`git archive COMMIT | tar -x -C DIR`), run side by side as child processes: the CPU s of the
whole demo (solve, simulate, outputs) and of its simulation loop (`ikeabot.demo.run._loop`,
in both trees), the real-time factors per CPU s, and their ratios to the first tree's;
with `--fast` each tree that has `FAST_STEPPING` runs with it (the others: their default).

Run: python bench/bench_sim.py [--demo] [--profile] [--rows default,...]
     python bench/bench_sim.py --scenario [--no-flip] [--legs 1,3,2,0]
     python bench/bench_sim.py --tree DIR [DIR...] [--fast]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

KIT = Path(__file__).resolve().parents[1] / "examples" / "kits" / "lack" / "lack.yaml"


def demo_row(label: str, stepping, out: Path, profile: bool = False) -> dict:
    from ikeabot.demo.run import DemoOptions, run_demo

    opts = DemoOptions(kit=KIT, out=out, frame_period=0.0, progress=False, stepping=stepping)
    prof = None
    if profile:
        import cProfile

        prof = cProfile.Profile(time.process_time)  # CPU time: the machine may be shared
        prof.enable()
    res = run_demo(opts, log=lambda s: None)
    if prof is not None:
        prof.disable()
        _print_profile(prof)
    r = res.report
    sim_wall = r["wall_s"]["simulate_s"]
    sim_cpu = r["wall_s"]["simulate_cpu_s"]
    errs = r["final_pose_error"].values()
    return {
        "label": label,
        "stepping": f"{1 / stepping.timestep:.0f} Hz x{stepping.substeps}, "
        f"{stepping.solver_iterations} it{', sleep' if stepping.sleep else ''}"
        f"{f', x{stepping.fine_substeps} fits' if stepping.fine_substeps else ''}",
        "sim_s": r["sim_time_s"],
        "wall_s": sim_wall,
        "rtf": r["sim_time_s"] / sim_wall,
        "cpu_s": sim_cpu,
        "rtf_cpu": r["sim_time_s"] / sim_cpu,
        "makespan": r["makespan_s"],
        "mm": 1000 * max(e["position_m"] for e in errs),
        "deg": max(e["rotation_deg"] for e in errs),
        "ok": res.success,
    }


def _print_profile(prof) -> None:
    import pstats

    st = pstats.Stats(prof)
    total = sum(v[2] for v in st.stats.values())  # tottime over all functions
    groups = {"physics (stepSimulation)": 0.0, "IK (kinematics.ik)": 0.0, "pybullet queries": 0.0}
    for (file, _line, fn), v in st.stats.items():
        if fn == "<built-in method pybullet.stepSimulation>":
            groups["physics (stepSimulation)"] += v[2]
        elif "kinematics/ik.py" in file:
            groups["IK (kinematics.ik)"] += v[3] if fn == "solve_ik" else 0.0
        elif fn.startswith("<built-in method pybullet."):
            groups["pybullet queries"] += v[2]
    print(f"profile: {total:.1f} s CPU profiled")
    steps = [v for (_f, _l, fn), v in st.stats.items() if fn.endswith("pybullet.stepSimulation>")]
    if steps:
        n, t = steps[0][1], steps[0][2]
        print(f"  stepSimulation: {n} calls, {1000 * t / max(n, 1):.3f} ms each")
    for k, v in groups.items():
        print(f"  {k:28s} {v:7.1f} s  {100 * v / total:5.1f} %")
    st.sort_stats("tottime").print_stats(20)


def _load() -> str:
    import os

    return " ".join(f"{v:.1f}" for v in os.getloadavg())


ROWS = ("baseline", "default", "fast")


def run_demo_bench(profile: bool, which: tuple[str, ...] = ROWS) -> int:
    import tempfile

    from ikeabot.sim.world import BASELINE_STEPPING, DEFAULT_STEPPING, FAST_STEPPING

    steppings = {"baseline": BASELINE_STEPPING, "default": DEFAULT_STEPPING, "fast": FAST_STEPPING}
    with tempfile.TemporaryDirectory(prefix="bench_sim_") as tmp:
        rows = [
            demo_row(k, steppings[k], Path(tmp) / k, profile and k == "default")
            for k in ROWS
            if k in which
        ]
    print(
        f"{'':9s} {'stepping':31s} {'sim s':>6s} {'wall s':>6s} {'RTF':>5s} {'cpu s':>6s} "
        f"{'RTFcpu':>6s} {'makespan':>8s} {'worst mm':>8s} {'deg':>5s} ok"
    )
    for r in rows:
        print(
            f"{r['label']:9s} {r['stepping']:31s} {r['sim_s']:6.1f} {r['wall_s']:6.1f} "
            f"{r['rtf']:5.2f} {r['cpu_s']:6.1f} {r['rtf_cpu']:6.2f} {r['makespan']:8.1f} "
            f"{r['mm']:8.2f} {r['deg']:5.2f} {r['ok']}"
        )
    a = rows[0]
    for b in rows[1:] if a["label"] == "baseline" else ():
        print(
            f"real-time factor {b['label']} / baseline: {b['rtf'] / a['rtf']:.2f}x wall, "
            f"{b['rtf_cpu'] / a['rtf_cpu']:.2f}x CPU"
        )
    print(f"load average {_load()}")
    return 0 if all(r["ok"] for r in rows) else 1


_TREE_RUN = """
import sys, tempfile, time
from pathlib import Path
sys.path.insert(0, sys.argv[1])
import ikeabot.demo.run as demo_run
import ikeabot.sim.world as sim_world
from ikeabot.demo.run import DemoOptions, run_demo
fast = sys.argv[2] == "fast" and hasattr(sim_world, "FAST_STEPPING")
kw = {"stepping": sim_world.FAST_STEPPING} if fast else {}
loop_cpu = [0.0]
inner = demo_run._loop
def timed_loop(*a, **k):  # the simulation loop's CPU (both trees have `_loop`)
    c = time.process_time()
    try:
        return inner(*a, **k)
    finally:
        loop_cpu[0] += time.process_time() - c
demo_run._loop = timed_loop
with tempfile.TemporaryDirectory(prefix="bench_tree_") as out:
    kit = Path(sys.argv[1]) / "examples" / "kits" / "lack" / "lack.yaml"
    opts = DemoOptions(kit=kit, out=Path(out), frame_period=0.0, progress=False, **kw)
    c0 = time.process_time()
    res = run_demo(opts, log=lambda s: None)
    cpu = time.process_time() - c0
r = res.report
errs = r["final_pose_error"].values()
mm = 1000 * max(e["position_m"] for e in errs)
print(f"{sys.argv[1]}{' (FAST_STEPPING)' if fast else ''}: cpu {cpu:.1f} s (loop {loop_cpu[0]:.1f} s), sim {r['sim_time_s']:.1f} s, "
      f"RTF per CPU s {r['sim_time_s'] / cpu:.2f} (loop {r['sim_time_s'] / loop_cpu[0]:.2f}), "
      f"makespan {r['makespan_s']:.1f}, worst {mm:.2f} mm, ok {res.success}")
print(f"RATES {r['sim_time_s'] / cpu} {r['sim_time_s'] / loop_cpu[0]}")
"""


def run_trees(trees: list[str], fast: bool = False) -> int:
    """One demo per source tree, all at once (the same load), each in its own process."""
    import subprocess

    procs = [
        subprocess.Popen(
            [sys.executable, "-c", _TREE_RUN, str(Path(t).resolve()), "fast" if fast else "-"],
            stdout=subprocess.PIPE,
            stderr=subprocess.DEVNULL,
            text=True,
        )
        for t in trees
    ]
    rc = 0
    rates = []
    for pr in procs:
        out, _ = pr.communicate()
        lines = out.strip().splitlines()
        print(
            "\n".join(x for x in lines if not x.startswith("RATES")) or f"failed ({pr.returncode})"
        )
        rates += [tuple(map(float, x.split()[1:])) for x in lines if x.startswith("RATES")]
        rc |= pr.returncode
    if len(rates) == len(trees) > 1:
        (a, a_loop), *rest = rates
        for t, (b, b_loop) in zip(trees[1:], rest, strict=True):
            print(
                f"{t} / {trees[0]}: RTF per CPU s {b / a:.2f}x whole demo, "
                f"{b_loop / a_loop:.2f}x simulation loop"
            )
    print(f"load average {_load()}")
    return 1 if rc else 0


def run_scenario(args) -> int:
    from ikeabot.sim.scenario import paper_seconds, run_lack_scenario
    from ikeabot.sim.world import World

    legs = tuple(int(s) for s in args.legs.split(",") if s)
    t0 = time.perf_counter()
    with World() as w:
        rep = run_lack_scenario(w, legs=legs, flip=not args.no_flip, log=args.log)
    wall = time.perf_counter() - t0
    print(
        f"{'skill':10s} {'n':>2s} {'sim mean s':>10s} {'min':>6s} {'max':>6s} "
        f"{'paper s':>8s} {'ratio':>6s}"
    )
    for skill, paper in paper_seconds().items():
        d = rep.durations().get(skill, [])
        if not d:
            print(f"{skill:10s} {0:2d} {'-':>10s} {'':>6s} {'':>6s} {paper:8.0f}")
            continue
        mean = sum(d) / len(d)
        print(
            f"{skill:10s} {len(d):2d} {mean:10.1f} {min(d):6.1f} {max(d):6.1f} "
            f"{paper:8.0f} {mean / paper:6.2f}"
        )
    for r in (r for r in rep.results if not r.ok):
        print(f"FAILED {r.skill}: {r.message}")
    worst_p = max((e[0] for e in rep.pose_errors.values()), default=0.0)
    worst_r = max((e[1] for e in rep.pose_errors.values()), default=0.0)
    print(f"upright={rep.upright} worst leg error {worst_p * 1000:.2f} mm {worst_r:.2f} deg")
    print(
        f"simulated {rep.makespan:.1f} s (sequential script), wall {wall:.1f} s, "
        f"sim/wall {rep.makespan / wall:.1f}x"
    )
    return 0 if rep.ok else 1


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", action="store_true", help="the sequential Lack script")
    ap.add_argument("--demo", action="store_true", help="the Lack demo, baseline vs default")
    ap.add_argument("--profile", action="store_true", help="cProfile the default run")
    ap.add_argument("--rows", default=",".join(ROWS), help="which steppings (comma list)")
    ap.add_argument("--legs", default="1,3,2,0")
    ap.add_argument("--no-flip", action="store_true")
    ap.add_argument("--log", action="store_true")
    ap.add_argument("--tree", nargs="+", metavar="DIR", help="demo CPU of other source trees")
    ap.add_argument("--fast", action="store_true", help="--tree: FAST_STEPPING where it exists")
    args = ap.parse_args()
    if args.tree:
        return run_trees(args.tree, args.fast)
    if args.scenario:
        return run_scenario(args)
    which = tuple(r for r in args.rows.split(",") if r)
    unknown = sorted(set(which) - set(ROWS))
    if unknown:
        ap.error(f"--rows: unknown {', '.join(unknown)} (choose from {', '.join(ROWS)})")
    return run_demo_bench(args.profile, which)


if __name__ == "__main__":
    raise SystemExit(main())
