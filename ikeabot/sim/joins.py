"""A part sitting on the holes it was placed on (several at once), until it is fastened.

`PlaceJoins` creates one when every joined hole pair meets within its capture tolerance: a
fixed constraint holding the part where it came to rest on the holes (not where the
blueprint says: nothing jumps), with the blueprint's pose kept as the target that a press-fit
or screw skill drives it to. `pair_errors` measures each hole pair, lateral and axial.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.transforms import inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.world import World

#: Most force (N) the joint of a placed, unfastened part exerts (it sits on its dowels).
RESTING_FORCE = 50.0


@dataclass(frozen=True)
class HolePair:
    """One join: the hole's centre on the moved part (its frame), the partner hole's centre
    and its direction into the partner (both in the base part's frame)."""

    on_part: tuple[float, float, float]
    on_base: tuple[float, float, float]
    direction: tuple[float, float, float]


def common_axis(pairs: tuple[HolePair, ...]) -> np.ndarray | None:
    """The holes' common direction into the base part, or None if they are not parallel
    (within 2 degrees): a part goes onto several holes at once only along one axis."""
    dirs = np.array([p.direction for p in pairs], float)
    d = dirs.mean(axis=0)
    d /= np.linalg.norm(d)
    if float(np.min(dirs @ d)) < math.cos(math.radians(2.0)):
        return None
    return d


def pair_errors(
    world: World, part: str, base: str, pairs: tuple[HolePair, ...]
) -> list[tuple[float, float]]:
    """(lateral, axial) distance in metres of every hole pair as the world shows it now."""
    T_rel = inv(world.part_pose(base)) @ world.part_pose(part)
    out = []
    for pair in pairs:
        here = (T_rel @ np.array([*pair.on_part, 1.0]))[:3]
        err = here - np.asarray(pair.on_base)
        d = np.asarray(pair.direction)
        axial = float(np.dot(err, d))
        out.append((float(np.linalg.norm(err - axial * d)), abs(axial)))
    return out


@dataclass
class JoinState:
    """A placed part resting on its holes: its constraint and its blueprint target."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    pairs: tuple[HolePair, ...]
    cid: int
    fastened: bool = False

    @staticmethod
    def rest(
        world: World,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        pairs: tuple[HolePair, ...],
    ) -> JoinState:
        """Hold `part` where it is now relative to `base_part` (collisions between them off:
        the dowels and screws are not modelled as bodies)."""
        base_pt, part_pt = world.parts[base_part], world.parts[part]
        world.set_collision(base_pt.body, part_pt.body, False)
        T_rel = inv(world.part_pose(base_part)) @ world.part_pose(part)
        com_rel = trans(*(-base_pt.center_in_part)) @ T_rel @ trans(*part_pt.center_in_part)
        cid = world.create_fixed(
            "resting",
            (base_pt.body, -1),
            (part_pt.body, -1),
            com_rel,
            RESTING_FORCE,
            base_part,
            part,
        )
        return JoinState(part, base_part, np.asarray(target_in_base, float), pairs, cid)
