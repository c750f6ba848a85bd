"""The executor's side of the team carry: a `carry_place` step as a `CarryPlace` skill.

The step's robots carry the heavy part it names (the blueprint's `carried`) from its stand
(`ikeabot.demo.carry_stage`) to its blueprint pose on the base part, through the hole pairs
the blueprint joins it by (`hole_pairs`); dowels are seated as it is set down. A standing
panel is lifted over its stand's walls before it travels (`lift_of`). A standing panel
whose holes go in level along its length waits in line with them and is pushed onto them
by the step's robot nearer its trailing end (`SlidePlace`; the other is not needed).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

from ikeabot.blueprint.fasteners import fastener_kind
from ikeabot.demo.carry_stage import lift_of, slide_direction
from ikeabot.demo.cell import hole_pairs
from ikeabot.problems import EXIT_BUG, BackendError, Problem
from ikeabot.sim.skills.carry import CarryPlace
from ikeabot.sim.skills.slide import SlidePlace, trailing_grasp

if TYPE_CHECKING:
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.dispatch import StepRun


def carry_place(ex: SimExecutor, run: StepRun) -> CarryPlace | SlidePlace:
    """The two-robot carry of the step's heavy part."""
    c = ex.cell
    bp = c.blueprint
    part = next((v for v in run.args.values() if v in bp.carried), None)
    if part is None or len(run.robots) != 2:
        raise BackendError(
            Problem(
                f"`{run.action}` carries no heavy part with two robots",
                "recipe",
                exit_code=EXIT_BUG,
            )
        )
    robots = (c.robots[run.robots[0]], c.robots[run.robots[1]])
    kinds = {fastener_kind(bp.kit, j.fastener) for j in bp.joins if j.b_part == part}
    # the part's sim frame is its kit frame, as is the base part's
    target = bp.parts[part][1]
    seat = kinds == {"press_fit"}  # with screws or cam bolts too, the fasten step fastens it
    model = c.layout.models[part]
    final = c.layout.root_pose @ target
    d = slide_direction(bp, part, model, final, c.layout.root_pose)
    if d is not None:
        T = ex.world.part_pose(part)
        g = trailing_grasp(T, model.half_extents, model.centre, d)

        def dist(r) -> float:
            x, y, _ = r.base_pose()
            return math.hypot(g.point[0] - x, g.point[1] - y)

        pusher = min(robots, key=dist)
        return SlidePlace(pusher, part, c.root, target, hole_pairs(bp, part), seat=seat)
    lift = lift_of(c.layout.parts[part], c.layout.models[part])
    extra = {} if lift is None else {"lift": lift}
    return CarryPlace(robots, part, c.root, target, hole_pairs(bp, part), seat=seat, **extra)
