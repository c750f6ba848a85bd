"""Small pybullet scenes the skill tests share: a root part lying on a platform, and a part
resting on its holes over it (`JoinState.rest`); and the Lack demo run under a fault model
(`lack_demo`, any kit: `kit_demo`), the scenes the recovery tests read end to end."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pybullet as pb

from ikeabot.sim.joins import HolePair, JoinState
from ikeabot.sim.thread import ThreadState
from ikeabot.sim.world import PartSpec, Stepping, World
from ikeabot.transforms import pose_to_pq, trans

#: The Lack kit (tests using it skip when it is not here).
LACK_KIT = Path(__file__).resolve().parents[1] / "examples" / "kits" / "lack" / "lack.yaml"
#: The two-tier stool (a team carry of its lower top).
STOOL_KIT = Path(__file__).resolve().parents[1] / "examples" / "kits" / "stool" / "stool.yaml"


def root_on_platform(
    w: World, name: str, half: tuple[float, float, float], mass: float, height: float
) -> None:
    """The floor, a static platform `height` tall under the root part's footprint, and the
    root part (box `half` extents, its frame at the box's low corner) lying on it at the
    world origin."""
    w.add_floor()
    w.add_static_box("platform", (half[0], half[1], height / 2), (half[0], half[1], height / 2))
    w.add_part(PartSpec(name, "root", trans(0.0, 0.0, height), half, mass))


def resting_on_holes(
    w: World,
    name: str,
    root: str,
    spec: tuple[tuple[float, float, float], float],
    target: np.ndarray,
    pairs: tuple[HolePair, ...],
    gap: float,
) -> JoinState:
    """A panel (`spec`: half extents, mass) `gap` (m) above its blueprint pose `target` in
    `root`'s frame, resting on its holes there (the state the fasten skill draws home)."""
    half, mass = spec
    T = w.part_pose(root) @ trans(0.0, 0.0, gap) @ target
    w.add_part(PartSpec(name, "panel", T, half, mass))
    state = JoinState.rest(w, name, root, target, pairs)
    w.threads[name] = state
    return state


def every_bar_screwed(w: World, cell: object, bp: object) -> None:
    """Every part of the blueprint `bp` set at its place in the built `cell`, its thread
    engaged and seated (the scene a team flip starts from)."""
    T_root = w.part_pose(cell.root)
    for spot, part in bp.spots.items():
        target = cell.target_in_root(spot)
        pt = w.parts[part]
        pos, quat = pose_to_pq(T_root @ target @ trans(*pt.center_in_part))
        pb.resetBasePositionAndOrientation(pt.body, pos, quat, physicsClientId=w.client)
        st = ThreadState.engage(w, part, cell.root, target, cell.bars[part])
        st.seat(w)
        w.threads[part] = st


def lack_demo(
    out: Path, faults: str, seed: int = 0, max_time: float = 900.0, stepping: Stepping | None = None
) -> dict:
    """The report of the Lack demo (no frames, no progress) under the fault spec `faults`
    (`parse_faults`) with `seed`, run into `out`, `max_time` simulated seconds at most, with
    the demo's stepping unless `stepping` is given."""
    return kit_demo(LACK_KIT, out, faults, seed, max_time, stepping)


def kit_demo(
    kit: Path,
    out: Path,
    faults: str,
    seed: int = 0,
    max_time: float = 900.0,
    stepping: Stepping | None = None,
) -> dict:
    """`lack_demo` for the kit YAML `kit`."""
    from ikeabot.demo.run import DemoOptions, run_demo
    from ikeabot.faults import parse_faults

    opts = DemoOptions(
        kit=kit,
        out=out,
        seed=seed,
        frame_period=0.0,
        progress=False,
        faults=parse_faults(faults),
        max_time=max_time,
    )
    if stepping is not None:
        opts = dataclasses.replace(opts, stepping=stepping)
    return run_demo(opts, log=lambda s: None).report
