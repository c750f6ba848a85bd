"""Navigate: coarse (global-frame) path on an occupancy grid, then precise final approach.

The coarse stage plans with A* on a 2-D grid where the parts, static boxes and the other
robots' bases are obstacles inflated by this robot's footprint (including what it carries);
the precise stage drives slowly in a straight line from a stand-off pose to the goal.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p

from ikeabot.sim.geometry import wrap
from ikeabot.sim.skills.base import (
    JointMove,
    Phase,
    PhaseFactory,
    Skill,
    SkillFailure,
    arm_target,
    base_mask,
)

if TYPE_CHECKING:
    from ikeabot.sim.robot import SimRobot
    from ikeabot.sim.world import World

BASE_HALF = (0.285, 0.18)


def _footprint_radius(world: World, robot: SimRobot) -> float:
    x, y, _ = robot.base_pose()
    r = math.hypot(*BASE_HALF)
    pts = [robot.tcp_pose()[:3, 3]]
    if robot.holding is not None and robot.holding in world.parts:
        lo, hi = p.getAABB(world.part_body(robot.holding), physicsClientId=world.client)
        pts += [np.array([a, b, 0.0]) for a in (lo[0], hi[0]) for b in (lo[1], hi[1])]
    for q in pts:
        r = max(r, math.hypot(q[0] - x, q[1] - y) + 0.03)
    return r


@dataclass(frozen=True)
class Grid:
    origin: np.ndarray
    res: float
    occ: np.ndarray

    def cell(self, xy: np.ndarray) -> tuple[int, int]:
        ij = np.floor((np.asarray(xy) - self.origin) / self.res).astype(int)
        return int(np.clip(ij[0], 0, self.occ.shape[0] - 1)), int(
            np.clip(ij[1], 0, self.occ.shape[1] - 1)
        )

    def center(self, ij: tuple[int, int]) -> np.ndarray:
        return self.origin + (np.array(ij) + 0.5) * self.res


def occupancy(
    world: World,
    robot: SimRobot,
    margin: float = 0.05,
    res: float = 0.05,
    ignore: tuple[str, ...] = (),
) -> Grid:
    """Obstacle grid around everything in the world, inflated by this robot's radius."""
    rad = _footprint_radius(world, robot) + margin
    boxes: list[tuple[np.ndarray, np.ndarray]] = []
    skip = set(ignore) | ({robot.holding} if robot.holding else set())
    for name, pt in world.parts.items():
        if name in skip:
            continue
        lo, hi = p.getAABB(pt.body, physicsClientId=world.client)
        boxes.append((np.array(lo[:2]), np.array(hi[:2])))
    for name, body in world.statics.items():
        if name == "floor":
            continue
        lo, hi = p.getAABB(body, physicsClientId=world.client)
        boxes.append((np.array(lo[:2]), np.array(hi[:2])))
    others = []
    for other in world.robots.values():
        if other is robot:
            continue
        ox, oy, _ = other.base_pose()  # type: ignore[attr-defined]
        others.append((np.array([ox, oy]), _footprint_radius(world, other)))  # type: ignore[arg-type]
    x, y, _ = robot.base_pose()
    allpts = (
        [np.array([x, y])] + [b[0] for b in boxes] + [b[1] for b in boxes] + [o[0] for o in others]
    )
    lo = np.min(allpts, axis=0) - 2.0
    hi = np.max(allpts, axis=0) + 2.0
    n = np.ceil((hi - lo) / res).astype(int)
    cx = lo[0] + (np.arange(n[0]) + 0.5) * res
    cy = lo[1] + (np.arange(n[1]) + 0.5) * res
    X, Y = np.meshgrid(cx, cy, indexing="ij")
    occ = np.zeros(n, bool)
    for blo, bhi in boxes:
        dx = np.maximum(np.maximum(blo[0] - X, X - bhi[0]), 0.0)
        dy = np.maximum(np.maximum(blo[1] - Y, Y - bhi[1]), 0.0)
        occ |= dx * dx + dy * dy < rad * rad
    for c, r in others:
        occ |= (X - c[0]) ** 2 + (Y - c[1]) ** 2 < (rad + r - 0.05) ** 2
    return Grid(lo, res, occ)


def astar(grid: Grid, start: np.ndarray, goal: np.ndarray) -> list[np.ndarray]:
    """8-connected A*; the start cell may be occupied (the robot is leaving it)."""
    s, g = grid.cell(start), grid.cell(goal)
    occ = grid.occ.copy()
    # The robot may start inside an inflated obstacle (it is leaving it): free its cell area.
    k = int(math.ceil(0.2 / grid.res))
    occ[max(s[0] - k, 0) : s[0] + k + 1, max(s[1] - k, 0) : s[1] + k + 1] = False
    if occ[g]:
        raise SkillFailure("navigate: goal is inside an obstacle")
    openq: list[tuple[float, tuple[int, int]]] = [(0.0, s)]
    came: dict[tuple[int, int], tuple[int, int]] = {}
    cost = {s: 0.0}
    steps = [(1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1)]
    while openq:
        _, c = heapq.heappop(openq)
        if c == g:
            break
        for di, dj in steps:
            nb = (c[0] + di, c[1] + dj)
            if not (0 <= nb[0] < occ.shape[0] and 0 <= nb[1] < occ.shape[1]) or occ[nb]:
                continue
            nc = cost[c] + math.hypot(di, dj)
            if nc < cost.get(nb, math.inf):
                cost[nb] = nc
                came[nb] = c
                heapq.heappush(openq, (nc + math.hypot(nb[0] - g[0], nb[1] - g[1]), nb))
    if g not in cost:
        raise SkillFailure("navigate: no collision-free path")
    cells = [g]
    while cells[-1] != s:
        cells.append(came[cells[-1]])
    cells.reverse()
    # Shortcut: keep a waypoint only where the straight line would cross an obstacle.
    path = [np.asarray(start, float)]
    i = 0
    while i < len(cells) - 1:
        j = len(cells) - 1
        while j > i + 1 and not _free_line(occ, cells[i], cells[j]):
            j -= 1
        path.append(grid.center(cells[j]))
        i = j
    path[-1] = np.asarray(goal, float)
    return path


def _free_line(occ: np.ndarray, a: tuple[int, int], b: tuple[int, int]) -> bool:
    n = max(abs(b[0] - a[0]), abs(b[1] - a[1])) * 2 + 1
    for t in np.linspace(0.0, 1.0, n):
        i = int(round(a[0] + t * (b[0] - a[0])))
        j = int(round(a[1] + t * (b[1] - a[1])))
        if occ[i, j]:
            return False
    return True


@dataclass
class BaseMove(Phase):
    """Drive the base to (x, y, yaw) in a straight line (min-jerk, speed-limited)."""

    robot: SimRobot
    goal: tuple[float, float, float]
    speed: float = 0.4
    yaw_speed: float = 0.8
    tol: float = 0.003
    name: str = "base_move"
    timeout: float = 60.0

    def enter(self, world: World) -> None:
        q = self.robot.q_cmd.copy()
        g = np.array(self.goal, float)
        g[2] = q[2] + wrap(g[2] - q[2])
        d = float(np.hypot(*(g[:2] - q[:2])))
        dyaw = abs(g[2] - q[2])
        self.inner = JointMove(
            self.robot, np.concatenate([g, np.zeros(7)]), base_mask(), tol=self.tol
        )
        self.inner.enter(world)
        self.inner.T = max(1.875 * max(d / self.speed, dyaw / self.yaw_speed), 0.1)

    def update(self, world: World, t: float) -> bool:
        return self.inner.update(world, t)


class Navigate(Skill):
    """Coarse path to a stand-off pose, turn, then a precise straight approach to ``goal``."""

    name = "navigate"

    def __init__(
        self,
        robot: SimRobot,
        goal: tuple[float, float, float],
        standoff: float = 0.2,
        coarse_speed: float = 0.4,
        precise_speed: float = 0.12,
        tuck: bool = False,
        ignore: tuple[str, ...] = (),
    ) -> None:
        super().__init__([robot])
        self.robot = robot
        self.goal = goal
        self.standoff = standoff
        self.coarse_speed = coarse_speed
        self.precise_speed = precise_speed
        self.tuck = tuck
        self.ignore = ignore

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        r = self.robot
        gx, gy, gyaw = self.goal
        stage = (gx - self.standoff * math.cos(gyaw), gy - self.standoff * math.sin(gyaw), gyaw)
        steps: list[tuple[str, PhaseFactory]] = []
        if self.tuck:
            from ikeabot.sim.robot import TUCK

            steps.append(("tuck", lambda w: JointMove(r, arm_target(r, TUCK), name="tuck")))
        steps.append(("coarse", lambda w: _Coarse(r, stage, self.coarse_speed, self.ignore)))
        steps.append(
            (
                "precise",
                lambda w: BaseMove(
                    r, self.goal, self.precise_speed, 0.3, tol=0.002, name="precise"
                ),
            )
        )
        return steps


@dataclass
class _Coarse(Phase):
    robot: SimRobot
    goal: tuple[float, float, float]
    speed: float
    ignore: tuple[str, ...] = ()
    name: str = "coarse"
    timeout: float = 120.0

    def enter(self, world: World) -> None:
        r = self.robot
        x, y, yaw = (float(v) for v in r.q_cmd[:3])
        if math.hypot(self.goal[0] - x, self.goal[1] - y) < 0.05:
            path = [np.array([x, y]), np.array(self.goal[:2])]
        else:
            grid = occupancy(world, r, ignore=self.ignore)
            # A stand-off inside an inflated obstacle backs off along the heading until free;
            # the precise stage then covers the rest in a straight line.
            g = np.array(self.goal[:2], float)
            back = np.array([math.cos(self.goal[2]), math.sin(self.goal[2])])
            for _ in range(30):
                if not grid.occ[grid.cell(g)]:
                    break
                g = g - back * 0.05
            self.goal = (float(g[0]), float(g[1]), self.goal[2])
            path = astar(grid, np.array([x, y]), g)
        # Yaw turns on the way, reaching the goal yaw at the last waypoint.
        self.legs: list[BaseMove] = []
        total = (
            sum(float(np.linalg.norm(path[i + 1] - path[i])) for i in range(len(path) - 1)) or 1.0
        )
        acc = 0.0
        yaw0 = float(r.q_cmd[2])
        dyaw = wrap(self.goal[2] - yaw0)
        for i in range(1, len(path)):
            acc += float(np.linalg.norm(path[i] - path[i - 1]))
            self.legs.append(
                BaseMove(
                    r,
                    (float(path[i][0]), float(path[i][1]), yaw0 + dyaw * acc / total),
                    self.speed,
                    tol=0.02 if i < len(path) - 1 else 0.005,
                )
            )
        self.k = 0
        self.t0 = 0.0
        self.legs[0].enter(world)

    def update(self, world: World, t: float) -> bool:
        leg = self.legs[self.k]
        if not leg.update(world, t - self.t0):
            return False
        self.k += 1
        if self.k >= len(self.legs):
            return True
        self.t0 = t
        self.legs[self.k].enter(world)
        return False
