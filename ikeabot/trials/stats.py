"""The summary of a set of trials: success rate with its Wilson interval, makespans, counts."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence


def wilson(successes: int, n: int, z: float = 1.959963984540054) -> tuple[float, float]:
    """95% Wilson score interval of a success rate (0, 1 when n == 0)."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return max(0.0, c - h), min(1.0, c + h)


def summarise(trials: Sequence[dict]) -> dict:
    n = len(trials)
    ok = [t for t in trials if t.get("success")]
    crashed = [t for t in trials if t.get("crashed")]
    lo, hi = wilson(len(ok), n)
    spans = sorted(t["makespan_s"] for t in ok if t.get("makespan_s") is not None)
    recov: Counter = Counter()
    faults: Counter = Counter()
    for t in trials:
        recov.update(t.get("recoveries_by_kind", {}))
        faults.update(t.get("faults_by_kind", {}))
    return {
        "runs": n,
        "assembled": len(ok),
        "failed": n - len(ok) - len(crashed),
        "crashed": len(crashed),
        "success_rate": round(len(ok) / n, 4) if n else None,
        "wilson_95": [round(lo, 4), round(hi, 4)],
        "makespan_s": _stats(spans),
        "recoveries_by_kind": dict(sorted(recov.items())),
        "faults_by_kind": dict(sorted(faults.items())),
        "replans": sum(t.get("replans", 0) for t in trials),
        "failures": [
            {
                "seed": t["seed"],
                "why": t.get("why", ""),
                "not_in_place": [x["part"] for x in t.get("not_in_place", [])],
            }
            for t in trials
            if not t.get("success")
        ],
        # nothing lost: a failure without a reason, or an assembled run with a part out of
        # its spot, would be counted here
        "unexplained": sum(1 for t in trials if not t.get("success") and not t.get("why")),
        "assembled_with_parts_not_in_place": sum(
            1 for t in trials if t.get("success") and t.get("not_in_place")
        ),
    }


def _stats(xs: Sequence[float]) -> dict:
    if not xs:
        return {"n": 0}
    mid = len(xs) // 2
    median = xs[mid] if len(xs) % 2 else (xs[mid - 1] + xs[mid]) / 2
    return {
        "n": len(xs),
        "min": round(xs[0], 2),
        "median": round(median, 2),
        "mean": round(sum(xs) / len(xs), 2),
        "max": round(xs[-1], 2),
    }


def write_histogram(path, trials: Sequence[dict], title: str) -> None:
    """Makespans of the assembled runs (and failures marked apart) as a PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ok = [t["makespan_s"] for t in trials if t.get("success")]
    fig, ax = plt.subplots(figsize=(7, 3.6), dpi=110)
    if ok:
        ax.hist(ok, bins=min(20, max(5, len(ok) // 3)), color="#59a14f", edgecolor="black")
    ax.set_xlabel("makespan of assembled runs (simulated s)")
    ax.set_ylabel("runs")
    n_bad = len(trials) - len(ok)
    ax.set_title(f"{title}: {len(ok)}/{len(trials)} assembled ({n_bad} not)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
