"""Small pybullet scenes the skill tests share: a root part lying on a platform, and a part
resting on its holes over it (`JoinState.rest`)."""

from __future__ import annotations

import numpy as np

from ikeabot.sim.joins import HolePair, JoinState
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import trans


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
