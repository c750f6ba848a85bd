"""Setting a part onto its holes: the check that every hole pair meets, and the rest (or, for
dowels, the seat) that holds it there. Shared by the skills that bring a panel to its holes
themselves (`CarryPlace`, `SlidePlace`)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Protocol

import numpy as np

from ikeabot.sim.joins import HolePair, JoinState, pair_errors
from ikeabot.sim.seat import SEATED_FORCE
from ikeabot.sim.skills.base import SkillFailure
from ikeabot.transforms import inv, trans

if TYPE_CHECKING:
    from ikeabot.sim.world import World


class OnHoles(Protocol):
    """What a skill setting a part onto its holes knows of them."""

    part: str
    base_part: str
    target_in_base: np.ndarray
    pairs: tuple[HolePair, ...]
    #: The joins are dowels, home once the holes meet.
    seat: bool
    #: Each hole pair within this far (m) of its axis, and `axial` (m) of home.
    capture: float
    axial: float


def holes_meet(
    world: World,
    part: str,
    base_part: str,
    pairs: tuple[HolePair, ...],
    capture: float,
    axial: float,
    skill: str,
) -> None:
    """SkillFailure (its message begins with `skill`) unless every hole pair of `part` on
    `base_part` is within `capture` (m) of its axis and `axial` (m) of home."""
    errors = pair_errors(world, part, base_part, pairs)
    lateral, short = max(e[0] for e in errors), max(e[1] for e in errors)
    if lateral > capture or short > axial:
        raise SkillFailure(
            f"{skill}: a hole pair of {part} is {lateral * 1000:.1f} mm off its "
            f"axis, {short * 1000:.1f} mm short"
        )


def engage_on_holes(world: World, on: OnHoles, skill: str) -> JoinState:
    """Rest `on.part` on its holes in `on.base_part` (`JoinState.rest`, kept in
    `world.threads`) once they meet (`holes_meet`). With `on.seat` the dowels are home: the
    fit is made the final attachment, holding the part for good."""
    holes_meet(world, on.part, on.base_part, on.pairs, on.capture, on.axial, skill)
    state = JoinState.rest(world, on.part, on.base_part, on.target_in_base, on.pairs)
    if on.seat:
        world.move_fixed(state.cid, com_rel(world, on.base_part, on.part), SEATED_FORCE)
        state.fastened = True
    world.threads[on.part] = state
    return state


def com_rel(world: World, base: str, part: str) -> np.ndarray:
    """The part's COM frame in the base part's COM frame, where the part is now."""
    b, p = world.parts[base], world.parts[part]
    T_rel = inv(world.part_pose(base)) @ world.part_pose(part)
    return trans(*(-b.center_in_part)) @ T_rel @ trans(*p.center_in_part)
