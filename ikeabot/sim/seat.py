"""A fastener advancing into its hole until it seats, then a fixed joint.

One model for every fastening in the simulation. While the fastener goes in, a fixed
constraint holds the part at ``rel(x)`` in the base part's frame, ``x`` what is still to go
(0: seated, the blueprint pose); seated, the constraint is replaced by the final rigid
attachment (``seat``). Two variants: a screw's thread (`ThreadState`: ``x`` the thread angle,
driven by the screwdriver's turn) and a press-fit (`PressSeat`: ``x`` the depth along a
straight axis, given only to a push harder than the fit's holding force; a dowelled bar's
`DowelFit`, a panel on its dowels `JoinState`).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from typing import TYPE_CHECKING

import numpy as np
import pybullet as pb

from ikeabot.transforms import inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.world import World

#: Most force (N) the joint of a part in its hole but not seated exerts (it rests on its
#: dowels or on the screw's first turns).
RESTING_FORCE = 50.0
#: Most force (N) the seated joint exerts to hold its part: the joint carries the base part's
#: weight and the robots' pull while a flip hinges on the parts.
SEATED_FORCE = 500.0
#: A press-fit's holding force (N): what a push along the axis must exceed to drive it deeper.
DEFAULT_HOLD = 15.0
#: A press-fit slips once its constraint carries this share of its holding force (the
#: constraint is capped at it).
SLIP_FRACTION = 0.95


def pose_in_base(world: World, base_part: str, part: str) -> np.ndarray:
    """The part's pose in the base part's frame, as the world shows it now."""
    return inv(world.part_pose(base_part)) @ world.part_pose(part)


def com_in_base(world: World, base_part: str, part: str, rel: np.ndarray) -> np.ndarray:
    """The part's COM frame in the base part's COM frame when the part is at `rel` in the
    base part's frame (constraints hold COM frames)."""
    cb = world.parts[base_part].center_in_part
    cp = world.parts[part].center_in_part
    return trans(*(-cb)) @ rel @ trans(*cp)


class Seat(ABC):
    """A part going into its hole(s) on `base_part`, held by the fixed constraint `cid`
    (-1 before the first) until `seated`. The variants are dataclasses with these fields."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    cid: int
    seated: bool

    @abstractmethod
    def rel(self, x: float) -> np.ndarray:
        """The part's pose in the base part's frame with `x` still to go (0 = seated)."""

    def _com_rel(self, world: World, x: float) -> np.ndarray:
        return com_in_base(world, self.base_part, self.part, self.rel(x))

    def _hold(self, world: World, kind: str, rel: np.ndarray, force: float) -> None:
        """Hold the part at `rel` (base part's frame) by a new fixed constraint of `kind` that
        exerts at most `force` N, in place of the one it had. Collisions between the two parts
        are off from the first: the dowels and screws are not modelled as bodies."""
        base, part = world.parts[self.base_part].body, world.parts[self.part].body
        if self.cid < 0:
            world.set_collision(base, part, False)
        else:
            world.remove(self.cid)
        self.cid = world.create_fixed(
            kind,
            (base, -1),
            (part, -1),
            com_in_base(world, self.base_part, self.part, rel),
            force,
            self.base_part,
            self.part,
        )

    def seat(self, world: World, force: float = SEATED_FORCE) -> None:
        """Replace the joint by the final rigid attachment at the seated (blueprint) pose."""
        self._hold(world, "attached", self.rel(0.0), force)
        self.seated = True


class PressSeat(Seat):
    """The press-fit variant: the part goes in along a straight axis, `depth` (m) still to
    go. The constraint is capped at the fit's holding force `hold`; every physics substep in
    which the part is pushed that hard it gives to where the part now is (never back out,
    never past seated): the fit gives only to a real push, as a dowel in a tight hole does."""

    depth: float
    hold: float

    @abstractmethod
    def measured_depth(self, world: World) -> float:
        """How far (m) the part still is from seated along the axis, as the world shows it."""

    @abstractmethod
    def into(self, world: World) -> np.ndarray:
        """The world direction the part goes in along."""

    def follow(self, world: World) -> None:
        """Let the fit give where the part was pushed deeper, when the push is at least the
        fit's holding force (a physics substep's slip; below it the fit sticks: the
        constraint's own small give is not taken for a slip)."""
        force = pb.getConstraintState(self.cid, physicsClientId=world.client)[:3]
        if float(np.linalg.norm(force)) < SLIP_FRACTION * self.hold:
            return
        h = self.measured_depth(world)
        if h < self.depth - 1e-5:
            self.depth = max(h, 0.0)
            world.move_fixed(self.cid, self._com_rel(world, self.depth))

    def seat(self, world: World, force: float = SEATED_FORCE) -> None:
        self.depth = 0.0
        super().seat(world, force)


__all__ = [
    "DEFAULT_HOLD",
    "RESTING_FORCE",
    "SEATED_FORCE",
    "SLIP_FRACTION",
    "PressSeat",
    "Seat",
    "com_in_base",
    "pose_in_base",
]
