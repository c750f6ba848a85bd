"""One trial: a seeded demo run with faults, headless, reduced to its record for trials.json.

`run_trial` is what a Ray worker executes; it never raises: a crash is a record too.
"""

from __future__ import annotations

import time
import traceback
from collections import Counter
from pathlib import Path


def run_trial(kit: str, seed: int, faults: str, out: str, max_time: float) -> dict:
    """Run one episode; the record of trials.json (a crash is recorded, not raised)."""
    t0 = time.perf_counter()
    rerun = f"ikeabot demo {kit} --seed {seed} --faults {faults or 'none'} --out {out}"
    try:
        from ikeabot.demo.run import DemoOptions, run_demo
        from ikeabot.faults import parse_faults
        from ikeabot.problems import BackendError

        opts = DemoOptions(
            kit=Path(kit),
            out=Path(out),
            seed=seed,
            frame_period=0.0,
            progress=False,
            faults=parse_faults(faults),
            max_time=max_time,
        )
        try:
            res = run_demo(opts, log=lambda s: None)
        except BackendError as err:  # the run stopped with a reason (e.g. exit 3): a failure
            return {
                "seed": seed,
                "success": False,
                "crashed": False,
                "why": err.problem.render(),
                "exit_code": err.exit_code,
                "rerun": rerun,
                "wall_s": round(time.perf_counter() - t0, 2),
            }
        return record(res.report, seed, rerun, time.perf_counter() - t0)
    except BaseException as err:  # noqa: BLE001 - a crashed trial is data, never fatal
        if isinstance(err, KeyboardInterrupt):
            raise
        return {
            "seed": seed,
            "success": False,
            "crashed": True,
            "why": f"crashed: {type(err).__name__}: {err}",
            "traceback": traceback.format_exc(limit=8),
            "rerun": rerun,
            "wall_s": round(time.perf_counter() - t0, 2),
        }


def record(report: dict, seed: int, rerun: str, wall: float) -> dict:
    """The trial's line of trials.json from the demo's report."""
    f = report.get("faults", {})
    injected = f.get("injected", [])
    local = f.get("local_recoveries", [])
    recov = Counter(r["kind"] for r in local)
    if f.get("replans"):
        recov["replan"] = len(f["replans"])
    errors = report.get("final_pose_error", {})
    return {
        "seed": seed,
        "not_in_place": not_in_place(report),
        "success": bool(report.get("success")),
        "crashed": False,
        "why": "" if report.get("success") else _why(report),
        "makespan_s": report.get("makespan_s"),
        "faults_injected": injected,
        "faults_by_kind": dict(Counter(i["kind"] for i in injected)),
        "divergences": f.get("divergences", []),
        "recoveries_by_kind": dict(recov),
        "replans": len(f.get("replans", [])),
        "replan_reasons": [r["reason"] for r in f.get("replans", [])],
        "broken": f.get("broken", []),
        "final_pose_error": errors,
        "worst_position_mm": round(
            1000 * max((e["position_m"] for e in errors.values()), default=0.0), 3
        ),
        "worst_rotation_deg": round(
            max((e["rotation_deg"] for e in errors.values()), default=0.0), 3
        ),
        "sim_time_s": report.get("sim_time_s"),
        "wall_s": round(wall, 2),
        "rerun": rerun,
    }


def not_in_place(report: dict) -> list[dict]:
    """The parts the goal puts in a spot that are not there at the end (out of tolerance):
    what a failed run left loose, and how far from its spot."""
    tol = report.get("tolerance", {})
    out = []
    for part, e in sorted(report.get("final_pose_error", {}).items()):
        if e.get("spot") and (
            e["position_m"] > tol.get("position_m", 0.005)
            or e["rotation_deg"] > tol.get("rotation_deg", 3.0)
        ):
            out.append(
                {
                    "part": part,
                    "spot": e["spot"],
                    "position_mm": round(e["position_m"] * 1000, 1),
                    "rotation_deg": round(e["rotation_deg"], 1),
                }
            )
    return out


def _why(report: dict) -> str:
    if report.get("verdict"):
        return f"the crew cannot finish: {report['verdict']}"
    if report.get("aborted"):
        return f"aborted: {report['aborted']}"
    if not report.get("goals_hold"):
        return "the goal does not hold at the end"
    if not report.get("upright"):
        return "the assembly is not upright"
    errors = report.get("final_pose_error", {})
    tol = report.get("tolerance", {})
    off = [
        f"{p} {e['position_m'] * 1000:.1f} mm / {e['rotation_deg']:.1f} deg"
        for p, e in errors.items()
        if e["position_m"] > tol.get("position_m", 1)
        or e["rotation_deg"] > tol.get("rotation_deg", 1)
    ]
    return "out of tolerance: " + ", ".join(off) if off else "not assembled"
