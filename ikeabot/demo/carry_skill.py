"""The executor's side of the team carry: a `carry_place` step as a `CarryPlace` skill.

The step's robots carry the heavy part it names (the blueprint's `carried`) from its stand
(`ikeabot.demo.carry_stage`) to its blueprint pose on the base part, through the hole pairs
the blueprint joins it by (`hole_pairs`); dowels are seated as it is set down. A standing
panel is lifted over its stand's walls before it travels (`lift_of`). A standing panel
whose holes go in level along its length waits in line with them and is pushed onto them
by the step's robot nearer its trailing end (`SlidePlace`; the other is not needed). A
`slide_place` step (the blueprint knew it is slid, `ikeabot.blueprint.sliding`) names one
robot: it pushes.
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


def _carried(ex: SimExecutor, run: StepRun, robots: int) -> str:
    """The heavy part the step moves (EXIT_BUG unless it names one and `robots` robots)."""
    part = next((v for v in run.args.values() if v in ex.cell.blueprint.carried), None)
    if part is None or len(run.robots) != robots:
        raise BackendError(
            Problem(
                f"`{run.action}` moves no heavy part with {robots} robot(s)",
                "recipe",
                exit_code=EXIT_BUG,
            )
        )
    return part


def slide_place(ex: SimExecutor, run: StepRun) -> SlidePlace:
    """The step's one robot slides its heavy part along the platform onto its holes."""
    skill = carry_place(ex, run, _carried(ex, run, 1))
    assert isinstance(skill, SlidePlace)  # carry_place refuses to carry with one robot
    return skill


def carry_place(ex: SimExecutor, run: StepRun, part: str | None = None) -> CarryPlace | SlidePlace:
    """The two-robot carry of the step's heavy part (or the one-robot slide, `slide_place`)."""
    c = ex.cell
    bp = c.blueprint
    part = _carried(ex, run, 2) if part is None else part
    robots = tuple(c.robots[r] for r in run.robots)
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
    if len(robots) != 2:
        raise BackendError(
            Problem(
                f"`{run.action}`: the cell does not slide `{part}` (the blueprint said it does)",
                "recipe",
                exit_code=EXIT_BUG,
            )
        )
    lift = lift_of(c.layout.parts[part], c.layout.models[part])
    extra = {} if lift is None else {"lift": lift}
    return CarryPlace(robots, part, c.root, target, hole_pairs(bp, part), seat=seat, **extra)
