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
import pybullet as pb

from ikeabot.transforms import inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.world import World

#: Most force (N) the joint of a placed, unfastened part exerts (it sits on its dowels).
RESTING_FORCE = 50.0
#: The fit slips once its constraint carries this share of its holding force.
SLIP_FRACTION = 0.95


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
    depth: float = 0.0  # still to go along the axis once pressing began (m)
    hold: float = RESTING_FORCE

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

    # ---- pressed home (`PressJoins`): the fit gives only to a push along the axis ----

    @property
    def seated(self) -> bool:
        return self.fastened

    def axis(self) -> np.ndarray:
        """The holes' common direction into the base part (its frame)."""
        d = common_axis(self.pairs)
        if d is None:  # PlaceJoins refused such holes
            raise ValueError(f"the holes of {self.part} are not parallel")
        return d

    def into(self, world: World) -> np.ndarray:
        """The world direction the part goes in along."""
        return world.part_pose(self.base_part)[:3, :3] @ self.axis()

    def rel(self, h: float) -> np.ndarray:
        """The part's pose in the base part's frame `h` short of seated, on the holes' axis."""
        return trans(*(-self.axis() * h)) @ self.target_in_base

    def measured_depth(self, world: World) -> float:
        """How far (m) the part's holes still are from their partners along the axis (mean)."""
        T_rel = inv(world.part_pose(self.base_part)) @ world.part_pose(self.part)
        d = self.axis()
        ax = [
            float(np.dot((T_rel @ np.array([*p.on_part, 1.0]))[:3] - np.asarray(p.on_base), d))
            for p in self.pairs
        ]
        return -float(np.mean(ax))

    def _com_rel(self, world: World, h: float) -> np.ndarray:
        cb = world.parts[self.base_part].center_in_part
        cp = world.parts[self.part].center_in_part
        return trans(*(-cb)) @ self.rel(h) @ trans(*cp)

    def begin_press(self, world: World, hold: float) -> None:
        """From resting where it came to rest to a fit on the holes' axis, at the depth it
        still has to go, that holds with at most `hold` N (the dowels' friction)."""
        self.depth = max(self.measured_depth(world), 0.0)
        self.hold = hold
        world.remove(self.cid)
        self.cid = world.create_fixed(
            "fit",
            (world.parts[self.base_part].body, -1),
            (world.parts[self.part].body, -1),
            self._com_rel(world, self.depth),
            hold,
            self.base_part,
            self.part,
        )

    def follow(self, world: World) -> None:
        """Let the fit give where the part was pushed deeper (as `DowelFit.follow`)."""
        force = pb.getConstraintState(self.cid, physicsClientId=world.client)[:3]
        if float(np.linalg.norm(force)) < SLIP_FRACTION * self.hold:
            return
        h = self.measured_depth(world)
        if h < self.depth - 1e-5:
            self.depth = max(h, 0.0)
            world.move_fixed(self.cid, self._com_rel(world, self.depth))

    def seat(self, world: World, force: float) -> None:
        """The final rigid attachment at the blueprint pose (every pair seated)."""
        world.remove(self.cid)
        self.depth = 0.0
        self.cid = world.create_fixed(
            "attached",
            (world.parts[self.base_part].body, -1),
            (world.parts[self.part].body, -1),
            self._com_rel(world, 0.0),
            force,
            self.base_part,
            self.part,
        )
        self.fastened = True
