"""The one mapping from the simulated world to ABPL fluents."""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.sim.joins import JoinState
from ikeabot.sim.skills.press import DowelFit
from ikeabot.sim.thread import ThreadState

#: What holds a part in its hole: a screw's thread or a dowel's fit.
JOINTS = (ThreadState, DowelFit)

if TYPE_CHECKING:
    from abpl.sema.model import Model
    from ikeabot.demo.cell import Cell
    from ikeabot.dispatch.effects import Fluent

_UNSEEN = object()


def observe(cell: Cell, fluents: Iterable[Fluent]) -> dict[Fluent, object]:
    """What the simulated world shows for these fluents (those it can see). Object values
    are paths (`leg[0].end`), as the dispatcher's messages carry them."""
    w = cell.world
    out: dict[Fluent, object] = {}
    holders = {rb.holding: name for name, rb in cell.robots.items() if rb.holding}
    for path, prop in fluents:
        value: object = _UNSEEN
        owner = path.split(".")[0]
        if prop == "holding" and path.endswith(".arm") and owner in cell.robots:
            rb = cell.robots[owner]
            value = (
                None if rb.holding is None else (f"{owner}.torq" if rb.tool_held else rb.holding)
            )
        elif prop == "tool_docked" and path in cell.robots:
            value = not cell.robots[path].tool_held
        elif prop == "held" and path in w.parts:
            value = path in holders
        elif prop == "attached_to" and path.endswith(".end") and path[:-4] in w.parts:
            th = w.threads.get(path[:-4])
            value = None if th is None else hole_of(cell, th)
        elif prop == "attached_to" and (joined := _panel_spot(cell, path)) is not _UNSEEN:
            value = joined
        elif prop == "fastened" and path in w.parts and cell.panel(path) is not None:
            th = w.threads.get(path)
            value = bool(isinstance(th, JoinState) and th.fastened)
        elif prop == "attached_to" and path in cell.bar_spots():
            part = next(
                (
                    p
                    for p, th in w.threads.items()
                    if isinstance(th, JOINTS) and hole_of(cell, th) == path
                ),
                None,
            )
            value = None if part is None else f"{part}.end"
        elif prop == "fastened" and path.endswith(".end") and path[:-4] in w.parts:
            th = w.threads.get(path[:-4])
            value = bool(isinstance(th, JOINTS) and th.seated)
        elif prop == "upside_down" and path == cell.root:
            value = upside_down(cell)
        if value is not _UNSEEN:
            out[(path, prop)] = value
    return out


def _panel_spot(cell: Cell, path: str) -> object:
    """A spot of a join a part placed through several holes makes (`PlaceJoins`): the spot
    it is joined to once the part rests on its holes, else None; `_UNSEEN` for other spots."""
    for j in cell.blueprint.joins:
        if path not in (j.a_spot, j.b_spot):
            continue
        onto_root = j.b_part in cell.blueprint.carried and j.a_part == cell.root
        if cell.panel(j.b_part) is None and not onto_root:
            return _UNSEEN  # a bar's spot (a carried panel's spot on the base part is seen)
        if not isinstance(cell.world.threads.get(j.b_part), JoinState):
            return None
        return j.b_spot if path == j.a_spot else j.a_spot
    return _UNSEEN


def world_state(cell: Cell, model: Model) -> dict[Fluent, object]:
    """Every fluent of `model` the world can see, as the world shows it now."""
    fluents = [(inst.path, name) for inst in model.all_instances() for name in inst.values]
    return observe(cell, fluents)


def differences(expected: Mapping[Fluent, object], observed: Mapping[Fluent, object]) -> list[str]:
    """`path.prop is X, expected Y` for each observed fluent that is not as expected
    (object values compare by path)."""
    out = []
    for k, v in sorted(observed.items()):
        if k not in expected:
            continue
        e = expected[k]
        e = getattr(e, "path", e)
        if e != v:
            out.append(f"{k[0]}.{k[1]} is {v}, expected {e}")
    return out


def hole_of(cell: Cell, th: ThreadState | DowelFit) -> str | None:
    """The spot (of the root or of a part placed before) a thread's target is at."""
    for spot in cell.bar_spots():
        base, target = cell.spot_target(spot)
        if base == th.base_part and np.allclose(target, th.target_in_base):
            return spot
    return None


#: The base part reads as turned over once its joined face points this far down (cos of the
#: angle from straight down: within about 25 deg).
TURNED_OVER = -0.9


def upside_down(cell: Cell) -> bool:
    """Whether the base part still has to be turned over: its joined face points up as it
    started, or anywhere but (nearly) down (a flip that failed half-way can leave it on its
    side; read as turned over, the re-plan had nothing left to do and the run ended with the
    assembly on its side)."""
    return bool(cell.work_pose()[2, 2] > TURNED_OVER)
