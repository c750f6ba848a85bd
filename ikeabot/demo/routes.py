"""Where a robot would drive to begin a step in the simulated cell: the dispatcher's route
model (`ikeabot.dispatch.assign.RouteModel`, board rule 8).

The goal is where the step's skill first takes the robot's base: a slid panel's pushing
stance at its trailing end (`ikeabot.sim.skills.slide`), the taker's spot or the station for a
hand-off, where it stands for the tool on its own base, the part it picks up; otherwise the
part the step names, where it is now. The route to it is navigation's own: the A* path over
the world's occupancy grid for that robot (other robots where they stand, the part it goes
for ignored) to the coarse stage's stand-off, then the straight final approach; a straight
line when no path is found. Steps that move robots together (a flip, a carry) have none.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.demo.carry_stage import slide_direction
from ikeabot.dispatch.assign import Route
from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.manipulation import CARRY_REACH, base_pose_for
from ikeabot.sim.skills.navigate import BASE_HALF, astar, occupancy
from ikeabot.sim.skills.slide import trailing_grasp

if TYPE_CHECKING:
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.dispatch import StepRun

#: The coarse stage stops this far (m) short of the goal (`manipulation.nav_phases`).
STANDOFF = 0.15
#: Kinds whose robots move together: no one robot's route.
TOGETHER = frozenset({"team", "carry_place"})


def _goal(ex: SimExecutor, run: StepRun, robot: str) -> tuple[tuple[float, ...], str] | None:
    """The base pose (x, y[, yaw]) the step takes `robot` to first, and the part ignored."""
    c, kind = ex.cell, ex.kinds.get(run.action, "")
    rb = c.robots[robot]
    if kind in TOGETHER:
        return None
    if kind in ("take_tool", "dock_tool"):  # the tool's dock is on the robot's own base
        return tuple(float(v) for v in rb.base_pose()), ""
    if kind == "hand_off":
        spot = c.taker_spot() if run.args.get("taker") == robot else c.station
        return tuple(spot), str(run.args.get("part", ""))
    part = next((str(v) for v in run.args.values() if str(v) in c.blueprint.parts), None)
    if part is None or part == rb.holding:
        return None
    if kind == "slide_place":
        model = c.layout.models[part]
        final = c.layout.root_pose @ c.blueprint.parts[part][1]
        d = slide_direction(c.blueprint, part, model, final, c.layout.root_pose)
        if d is not None:
            T = ex.world.part_pose(part)
            g = trailing_grasp(T, model.half_extents, model.centre, d)
            return base_pose_for(g.point, g.approach, CARRY_REACH), part
    x, y = ex.world.part_pose(part)[:2, 3]
    return (float(x), float(y)), part


def step_route(ex: SimExecutor, run: StepRun, robot: str) -> Route | None:
    """The route `robot` would drive to begin `run` (see the module's docstring)."""
    goal = _goal(ex, run, robot)
    if goal is None:
        return None
    pose, ignore = goal
    rb = ex.cell.robots[robot]
    width = 2 * BASE_HALF[1]
    x, y, _ = (float(v) for v in rb.base_pose())
    end = np.array(pose[:2], float)
    if math.hypot(end[0] - x, end[1] - y) < 0.05:
        return Route(robot, ((x, y),), width)
    stage = end
    if len(pose) == 3:  # the coarse stage's stand-off, behind the goal along its heading
        stage = end - STANDOFF * np.array([math.cos(pose[2]), math.sin(pose[2])])
    grid = occupancy(ex.world, rb, ignore=(ignore,) if ignore else ())
    if len(pose) == 3:
        back = np.array([math.cos(pose[2]), math.sin(pose[2])])
    else:
        back = (stage - np.array([x, y])) / max(float(np.linalg.norm(stage - [x, y])), 1e-9)
    for _ in range(30):  # a stage inside an inflated obstacle backs off, as navigation does
        if not grid.occ[grid.cell(stage)]:
            break
        stage = stage - back * 0.05
    try:
        path = astar(grid, np.array([x, y]), stage)
    except SkillFailure:
        path = [np.array([x, y]), stage]
    pts = [(float(p[0]), float(p[1])) for p in path]
    if math.dist(pts[-1], tuple(end)) > 1e-6:
        pts.append((float(end[0]), float(end[1])))
    return Route(robot, tuple(pts), width)
