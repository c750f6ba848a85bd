"""The demo's files: the pose trace, the Gantt chart and the animation."""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from ikeabot.dispatch import StepEvent
from ikeabot.sim.world import TraceSample
from ikeabot.transforms import rot_to_quat

ACTION_COLOURS = {
    "pick_up": "#4e79a7",
    "hand_off": "#f28e2b",
    "place": "#59a14f",
    "take_tool": "#b07aa1",
    "screw": "#e15759",
    "dock_tool": "#9c755f",
    "flip": "#edc948",
}


def write_trace(path: Path, trace: Sequence[TraceSample], t0: float = 0.0) -> int:
    """CSV: time (from `t0`), every part's pose (position, quaternion x y z w), every robot
    base (x y yaw)."""
    if not trace:
        path.write_text("t\n", encoding="utf-8")
        return 0
    parts = sorted(trace[0].parts)
    bases = sorted(trace[0].bases)
    header = ["t"]
    for p in parts:
        header += [f"{p}.{k}" for k in ("x", "y", "z", "qx", "qy", "qz", "qw")]
    for b in bases:
        header += [f"{b}.{k}" for k in ("x", "y", "yaw")]
    with path.open("w", newline="", encoding="utf-8") as f:
        out = csv.writer(f)
        out.writerow(header)
        for s in trace:
            row = [f"{s.t - t0:.4f}"]
            for p in parts:
                T = s.parts[p]
                row += [f"{v:.5f}" for v in (*T[:3, 3].tolist(), *rot_to_quat(T[:3, :3]))]
            for b in bases:
                row += [f"{v:.5f}" for v in s.bases[b]]
            out.writerow(row)
    return len(trace)


def write_gantt(
    path: Path,
    events: Sequence[StepEvent],
    robots: Sequence[str],
    roles: dict[str, str],
    makespan: float,
    bound: float,
    flip_action: str,
    title: str = "assembly",
) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Patch

    fig, ax = plt.subplots(figsize=(11, 1.2 + 0.7 * len(robots)), dpi=110)
    rows = {r: i for i, r in enumerate(reversed(list(robots)))}
    for e in events:
        kind = "flip" if e.action == flip_action else e.action
        colour = ACTION_COLOURS.get(kind, "#bab0ac")
        for r in e.robots:
            ax.barh(
                rows[r],
                e.end - e.start,
                left=e.start,
                height=0.6,
                color=colour,
                edgecolor="black" if e.ok else "red",
                linewidth=0.6 if e.ok else 1.6,
                hatch=None if e.ok else "//",
            )
            if e.end - e.start > 9:
                ax.text(
                    (e.start + e.end) / 2,
                    rows[r],
                    str(e.index + 1),
                    ha="center",
                    va="center",
                    fontsize=7,
                )
    ax.axvline(bound, color="grey", linestyle="--", linewidth=1)
    ax.text(bound, -0.55, f"bound {bound:.0f} s ", color="grey", fontsize=8, ha="right")
    ax.set_ylim(-0.7, len(robots) - 0.4)
    ax.set_yticks(list(rows.values()))
    ax.set_yticklabels([f"{r}\n({roles.get(r, '')})" for r in rows], fontsize=8)
    ax.set_xlabel("simulated time (s)")
    ax.set_xlim(0, max(makespan, bound) * 1.02 + 1)
    ax.set_title(
        f"{title}: makespan {makespan:.1f} s, lower bound {bound:.1f} s "
        f"(ratio {makespan / bound if bound else float('nan'):.3f})",
        fontsize=10,
    )
    used = sorted({("flip" if e.action == flip_action else e.action) for e in events})
    ax.legend(
        handles=[Patch(color=ACTION_COLOURS.get(k, "#bab0ac"), label=k) for k in used],
        loc="upper left",
        bbox_to_anchor=(1.0, 1.0),
        fontsize=8,
    )
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_gif(path: Path, frames: Sequence[np.ndarray], fps: float = 12.0) -> int:
    import imageio.v2 as imageio

    if not frames:
        return 0
    imageio.mimsave(path, list(frames), duration=1.0 / fps, loop=0)
    return len(frames)
