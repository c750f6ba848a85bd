"""The cell's jigs in a pybullet world: static blocks that hold a part with nothing else
under it (`ikeabot.blueprint.jig.layout_jigs` sizes them)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ikeabot.blueprint.jig import Jig
from ikeabot.sim.world import World


def add_jigs(world: World, jigs: Sequence[Jig], to_world: np.ndarray | None = None) -> None:
    """The cell's jigs (`ikeabot.blueprint.jig.layout_jigs`) as static boxes named
    ``jig:<part>``, taken from their layout frame by `to_world` (a turn about z and a shift;
    the identity when omitted)."""
    T = np.eye(4) if to_world is None else np.asarray(to_world, float)
    if not np.allclose(T[:3, 2], (0.0, 0.0, 1.0)):
        raise ValueError("a jig's layout frame must keep +z up in the world")
    if not np.isclose(abs(T[0, 0]), 1.0) and not np.isclose(abs(T[0, 1]), 1.0):
        raise ValueError("a jig's layout frame may turn about z only by quarter turns")
    for jig in jigs:
        centre = T[:3, :3] @ np.asarray(jig.centre) + T[:3, 3]
        half = np.abs(T[:3, :3]) @ np.asarray(jig.half)
        world.add_static_box(
            f"jig:{jig.part}",
            tuple(float(v) for v in centre),
            tuple(float(v) for v in half),
            color=(0.35, 0.45, 0.3, 1.0),
        )
