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

from ikeabot.sim.seat import RESTING_FORCE, PressSeat, pose_in_base
from ikeabot.transforms import trans

if TYPE_CHECKING:
    from ikeabot.sim.world import World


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


def _offsets(T_rel: np.ndarray, pairs: tuple[HolePair, ...]) -> list[np.ndarray]:
    """Where each hole of the moved part is from its partner (base part's frame), for the
    part at `T_rel` in the base part's frame."""
    return [(T_rel @ np.array([*p.on_part, 1.0]))[:3] - np.asarray(p.on_base) for p in pairs]


def pair_errors(
    world: World, part: str, base: str, pairs: tuple[HolePair, ...]
) -> list[tuple[float, float]]:
    """(lateral, axial) distance in metres of every hole pair as the world shows it now."""
    out = []
    for pair, err in zip(pairs, _offsets(pose_in_base(world, base, part), pairs)):
        d = np.asarray(pair.direction)
        axial = float(np.dot(err, d))
        out.append((float(np.linalg.norm(err - axial * d)), abs(axial)))
    return out


@dataclass
class JoinState(PressSeat):
    """A placed part resting on its holes: its constraint and its blueprint target. Pressed
    home (`PressJoins`), it is the press-fit along the holes' common axis."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    pairs: tuple[HolePair, ...]
    cid: int
    seated: bool = False
    depth: float = 0.0  # still to go along the axis once pressing began (m)
    hold: float = RESTING_FORCE

    @property
    def fastened(self) -> bool:
        """Pressed home (the blueprint's `fastened`): the same as `seated`."""
        return self.seated

    @fastened.setter
    def fastened(self, value: bool) -> None:
        self.seated = value

    @staticmethod
    def rest(
        world: World,
        part: str,
        base_part: str,
        target_in_base: np.ndarray,
        pairs: tuple[HolePair, ...],
    ) -> JoinState:
        """Hold `part` where it is now relative to `base_part`."""
        state = JoinState(part, base_part, np.asarray(target_in_base, float), pairs, -1)
        state._hold(world, "resting", pose_in_base(world, base_part, part), RESTING_FORCE)
        return state

    # ---- pressed home (`PressJoins`): the fit gives only to a push along the axis ----

    def axis(self) -> np.ndarray:
        """The holes' common direction into the base part (its frame)."""
        d = common_axis(self.pairs)
        if d is None:  # PlaceJoins refused such holes
            raise ValueError(f"the holes of {self.part} are not parallel")
        return d

    def into(self, world: World) -> np.ndarray:
        """The world direction the part goes in along."""
        return world.part_pose(self.base_part)[:3, :3] @ self.axis()

    def rel(self, x: float) -> np.ndarray:
        """The part's pose in the base part's frame `x` short of seated, on the holes' axis."""
        return trans(*(-self.axis() * x)) @ self.target_in_base

    def measured_depth(self, world: World) -> float:
        """How far (m) the part's holes still are from their partners along the axis (mean)."""
        d = self.axis()
        offsets = _offsets(pose_in_base(world, self.base_part, self.part), self.pairs)
        return -float(np.mean([float(np.dot(err, d)) for err in offsets]))

    def begin_press(self, world: World, hold: float) -> None:
        """From resting where it came to rest to a fit on the holes' axis, at the depth it
        still has to go, that holds with at most `hold` N (the dowels' friction)."""
        self.depth = max(self.measured_depth(world), 0.0)
        self.hold = hold
        self._hold(world, "fit", self.rel(self.depth), hold)
