"""Navigate: coarse (global-frame) path on an occupancy grid, then precise final approach.

The coarse stage plans with A* on a 2-D grid where the parts, static boxes and the other
robots' bases are obstacles inflated by this robot's footprint (including what it carries);
the precise stage drives slowly in a straight line from a stand-off pose to the goal.
"""

from __future__ import annotations

import heapq
import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pybullet as p

from ikeabot.sim.skills.base import (
    JointMove,
    Phase,
    PhaseFactory,
    SeqPhase,
    Skill,
    SkillFailure,
    Together,
    arm_target,
    base_mask,
)
from ikeabot.sim.skills.retract import Retract, hand_near
from ikeabot.transforms import wrap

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


def footprint(world: World, robot: SimRobot) -> np.ndarray:
    """The robot's outline seen from above, in its base frame: the base, its hand and what
    it holds (their convex hull, counter-clockwise, n x 2)."""
    x, y, yaw = robot.base_pose()
    c, s = math.cos(yaw), math.sin(yaw)
    pts = [np.array([sx * BASE_HALF[0], sy * BASE_HALF[1]]) for sx in (-1, 1) for sy in (-1, 1)]
    world_pts = []
    tcp = robot.tcp_pose()[:3, 3]
    world_pts += [tcp[:2] + d for d in ((0.05, 0.05), (0.05, -0.05), (-0.05, 0.05), (-0.05, -0.05))]
    if robot.holding is not None and robot.holding in world.parts:
        lo, hi = p.getAABB(world.part_body(robot.holding), physicsClientId=world.client)
        world_pts += [np.array([a, b]) for a in (lo[0], hi[0]) for b in (lo[1], hi[1])]
    for q in world_pts:
        d = np.asarray(q, float) - (x, y)
        pts.append(np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]]))
    return _hull(np.array(pts))


def _hull(pts: np.ndarray) -> np.ndarray:
    """Convex hull (monotone chain), counter-clockwise."""
    P = sorted(map(tuple, np.round(pts, 6)))
    if len(P) <= 2:
        return np.array(P)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list = []
    for q in P:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], q) <= 0:
            lower.pop()
        lower.append(q)
    upper: list = []
    for q in reversed(P):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], q) <= 0:
            upper.pop()
        upper.append(q)
    return np.array(lower[:-1] + upper[:-1])


def place_outline(outline: np.ndarray, pose: tuple[float, float, float]) -> np.ndarray:
    c, s = math.cos(pose[2]), math.sin(pose[2])
    R = np.array([[c, -s], [s, c]])
    return outline @ R.T + np.array(pose[:2])


def outlines_clear(a: np.ndarray, b: np.ndarray, margin: float) -> bool:
    """Two convex outlines are at least `margin` apart along some edge normal (SAT)."""
    for poly in (a, b):
        for i in range(len(poly)):
            e = poly[(i + 1) % len(poly)] - poly[i]
            n = np.array([e[1], -e[0]])
            norm = np.linalg.norm(n)
            if norm < 1e-12:
                continue
            n /= norm
            pa, pb = a @ n, b @ n
            if pa.min() > pb.max() + margin or pb.min() > pa.max() + margin:
                return True
    return False


def robots_in_the_way(world: World, robot: SimRobot, poses, margin: float = 0.04) -> list[str]:
    """Other robots whose outline comes within `margin` of this robot's at any of `poses`."""
    mine = footprint(world, robot)
    out = []
    for name, other in world.robots.items():
        if other is robot:
            continue
        theirs = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        if any(not outlines_clear(place_outline(mine, q), theirs, margin) for q in poses):
            out.append(name)
    return out


def bases_in_the_way(world: World, robot: SimRobot, poses, margin: float = 0.02) -> list[str]:
    """Other robots whose base comes within `margin` of this robot's base at any of `poses`
    (what one base would shove; an arm or a load may pass above the other's base)."""
    base = np.array([[sx * BASE_HALF[0], sy * BASE_HALF[1]] for sx, sy in CORNERS])
    out = []
    for name, other in world.robots.items():
        if other is robot:
            continue
        theirs = place_outline(base, other.base_pose())  # type: ignore[arg-type]
        if any(not outlines_clear(place_outline(base, q), theirs, margin) for q in poses):
            out.append(name)
    return out


#: A base rectangle's corners, counter-clockwise.
CORNERS = ((-1, -1), (1, -1), (1, 1), (-1, 1))


@dataclass(frozen=True)
class Grid:
    origin: np.ndarray
    res: float
    occ: np.ndarray
    robots: np.ndarray | None = None  # the cells blocked by other robots (part of occ)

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
    others: list[tuple[np.ndarray, float]] = []
    for other in world.robots.values():
        if other is robot:
            continue
        ox, oy, oyaw = other.base_pose()  # type: ignore[attr-defined]
        others.append((np.array([ox, oy]), oyaw))
        # What the other robot holds, and its hand, are obstacles too.
        tcp = other.tcp_pose()[:3, 3]  # type: ignore[attr-defined]
        boxes.append((tcp[:2] - 0.04, tcp[:2] + 0.04))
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
    rob = np.zeros(n, bool)
    rad_base = math.hypot(*BASE_HALF) + margin  # the arm and load pass above other bases
    for c, yaw in others:
        # The other base as its oriented rectangle, inflated by this robot's radius.
        u = (X - c[0]) * math.cos(yaw) + (Y - c[1]) * math.sin(yaw)
        v = -(X - c[0]) * math.sin(yaw) + (Y - c[1]) * math.cos(yaw)
        du = np.maximum(np.abs(u) - BASE_HALF[0], 0.0)
        dv = np.maximum(np.abs(v) - BASE_HALF[1], 0.0)
        rob |= du * du + dv * dv < rad_base * rad_base
    occ |= rob
    return Grid(lo, res, occ, rob)


#: Obstacles lower than this pass under a carried part or a hand (parts on the floor).
LOW = 0.25


def _outlines(world: World, robot: SimRobot) -> tuple[np.ndarray, np.ndarray | None]:
    """The base rectangle, and the outline of the hand and what it holds (base frame)."""
    x, y, yaw = robot.base_pose()
    c, s = math.cos(yaw), math.sin(yaw)
    base = np.array(
        [[sx * BASE_HALF[0], sy * BASE_HALF[1]] for sx, sy in ((-1, -1), (1, -1), (1, 1), (-1, 1))]
    )
    pts = []
    tcp = robot.tcp_pose()[:3, 3]
    pts += [tcp[:2] + d for d in ((0.05, 0.05), (0.05, -0.05), (-0.05, 0.05), (-0.05, -0.05))]
    if robot.holding is not None and robot.holding in world.parts:
        lo, hi = p.getAABB(world.part_body(robot.holding), physicsClientId=world.client)
        pts += [np.array([a, b]) for a in (lo[0], hi[0]) for b in (lo[1], hi[1])]
    local = []
    for q in pts:
        d = np.asarray(q, float) - (x, y)
        local.append([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    upper = _hull(np.array(local)) if local else None
    return base, upper


def _inside(poly: np.ndarray, X: np.ndarray, Y: np.ndarray) -> np.ndarray:
    """Grid points inside a convex counter-clockwise polygon."""
    out = np.ones(X.shape, bool)
    for i in range(len(poly)):
        a, b = poly[i], poly[(i + 1) % len(poly)]
        out &= (b[0] - a[0]) * (Y - a[1]) - (b[1] - a[1]) * (X - a[0]) >= 0.0
    return out


def _minkowski(obstacle: np.ndarray, shape: np.ndarray, margin: float) -> np.ndarray:
    """Where the shape's origin may not be: obstacle (+) -shape, grown by `margin`."""
    grow = np.array([[-margin, -margin], [margin, -margin], [margin, margin], [-margin, margin]])
    pts = (obstacle[:, None, :] - shape[None, :, :]).reshape(-1, 2)
    pts = (pts[:, None, :] + grow[None, :, :]).reshape(-1, 2)
    return _hull(pts)


def oriented_occupancy(
    world: World,
    robot: SimRobot,
    yaw: float,
    margin: float = 0.04,
    res: float = 0.05,
    ignore: tuple[str, ...] = (),
) -> Grid:
    """Obstacle grid for driving at a constant heading `yaw`: the robot's own outline at that
    heading (base, and above the low obstacles its hand and load) against every obstacle's
    outline. Exact for straight, unturning motion, where a disc would block narrow lanes."""
    base, upper = _outlines(world, robot)
    c, s = math.cos(yaw), math.sin(yaw)
    R = np.array([[c, -s], [s, c]])
    base_w = base @ R.T
    upper_w = None if upper is None else upper @ R.T
    obstacles: list[tuple[np.ndarray, float, bool]] = []  # outline, top height, is a robot
    skip = set(ignore) | ({robot.holding} if robot.holding else set())
    for name, pt in world.parts.items():
        if name in skip:
            continue
        lo, hi = p.getAABB(pt.body, physicsClientId=world.client)
        box = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        obstacles.append((box, hi[2], False))
    for name, body in world.statics.items():
        if name == "floor":
            continue
        lo, hi = p.getAABB(body, physicsClientId=world.client)
        box = np.array([[lo[0], lo[1]], [hi[0], lo[1]], [hi[0], hi[1]], [lo[0], hi[1]]])
        obstacles.append((box, hi[2], False))
    for other in world.robots.values():
        if other is robot:
            continue
        outline = place_outline(footprint(world, other), other.base_pose())  # type: ignore[arg-type]
        obstacles.append((outline, 1.0, True))
    x, y, _ = robot.base_pose()
    allpts = np.vstack([[x, y]] + [o[0] for o in obstacles])
    lo = allpts.min(axis=0) - 2.0
    hi = allpts.max(axis=0) + 2.0
    n = np.ceil((hi - lo) / res).astype(int)
    cx = lo[0] + (np.arange(n[0]) + 0.5) * res
    cy = lo[1] + (np.arange(n[1]) + 0.5) * res
    X, Y = np.meshgrid(cx, cy, indexing="ij")
    occ = np.zeros(n, bool)
    rob = np.zeros(n, bool)
    for outline, top, is_robot in obstacles:
        hit = _inside(_minkowski(outline, base_w, margin), X, Y)
        if upper_w is not None and top > LOW:
            hit |= _inside(_minkowski(outline, upper_w, margin), X, Y)
        occ |= hit
        if is_robot:
            rob |= hit
    return Grid(lo, res, occ, rob)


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
    yaw_speed: float = 1.2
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


def precise(
    robot: SimRobot,
    goal: tuple[float, float, float],
    speed: float = 0.12,
    yaw_speed: float = 0.4,
    standoff: float = 0.2,
    name: str = "precise",
) -> BaseMove:
    """The straight final approach. Slow over the last stand-off; when the coarse stage had
    to stop further out (its stand-off was blocked), the extra distance goes faster."""
    x, y = float(robot.q_cmd[0]), float(robot.q_cmd[1])
    d = math.hypot(goal[0] - x, goal[1] - y)
    v = speed if d <= 1.5 * standoff else d / (standoff / speed + (d - standoff) / 0.3)
    return BaseMove(robot, goal, v, yaw_speed, tol=0.002, name=name)


@dataclass
class PathMove(Phase):
    """Drive the base along a polyline in one smooth motion (min-jerk in arc length), the
    yaw turning to `yaw` on the way; corners are cut by at most `corner` metres."""

    robot: SimRobot
    path: list[np.ndarray]
    yaw: float
    speed: float = 0.4
    yaw_speed: float = 1.2
    corner: float = 0.1
    tol: float = 0.005
    settle: float = 2.0
    name: str = "path"
    timeout: float = 120.0

    def enter(self, world: World) -> None:
        pts = _round_corners(self.path, self.corner)
        self.pts = np.array(pts)
        seg = np.linalg.norm(np.diff(self.pts, axis=0), axis=1)
        self.cum = np.concatenate([[0.0], np.cumsum(seg)])
        self.L = float(self.cum[-1])
        self.q0 = self.robot.q_cmd.copy()
        self.yaw0 = float(self.q0[2])
        self.dyaw = wrap(self.yaw - self.yaw0)
        self.T = max(1.875 * max(self.L / self.speed, abs(self.dyaw) / self.yaw_speed), 0.1)
        self._brake: tuple[float, float, float, float] | None = None
        self._d = 0.0

    def _at(self, d: float) -> np.ndarray:
        d = min(max(d, 0.0), self.L)
        k = int(np.searchsorted(self.cum, d, side="right") - 1)
        k = min(k, len(self.pts) - 2)
        seg = self.cum[k + 1] - self.cum[k]
        u = 0.0 if seg < 1e-12 else (d - self.cum[k]) / seg
        return self.pts[k] + u * (self.pts[k + 1] - self.pts[k])

    def brake(self, t: float, decel: float = 1.0) -> None:
        """Stop on the path from time `t` on, slowing at `decel` m/s^2 (then `update` is
        done once the base stands)."""
        from ikeabot.sim.skills.base import min_jerk

        s, sd = min_jerk(min(t / self.T, 1.0))
        self._brake = (t, s * self.L, sd / self.T * self.L if t < self.T else 0.0, decel)

    def _braking(self, t: float) -> tuple[float, float, bool]:
        """Arc length, speed along it, and whether stopped, `t` s into a braked drive."""
        tb, db, vb, a = self._brake
        tau = min(t - tb, vb / a)
        return db + vb * tau - 0.5 * a * tau * tau, vb - a * tau, t - tb >= vb / a

    def update(self, world: World, t: float) -> bool:
        from ikeabot.sim.skills.base import min_jerk

        r = self.robot
        if self._brake is not None:
            return self._update_braking(t)
        s, sd = min_jerk(t / self.T)
        d = self._d = s * self.L
        xy = self._at(d)
        ahead = self._at(d + 1e-3)
        direction = (ahead - xy) / max(np.linalg.norm(ahead - xy), 1e-9)
        v = direction * sd / self.T * self.L if t < self.T else np.zeros(2)
        q = r.q_cmd.copy()
        qd = np.zeros_like(q)
        q[0], q[1] = xy
        q[2] = self.yaw0 + s * self.dyaw
        qd[0], qd[1] = v
        qd[2] = sd / self.T * self.dyaw if t < self.T else 0.0
        qd[3:] = 0.0
        r.command(q, qd)
        if t < self.T:
            return False
        err = np.abs(r.q()[:3] - q[:3])
        return bool(np.all(err < self.tol)) or t > self.T + self.settle

    def _update_braking(self, t: float) -> bool:
        r = self.robot
        d, v, stopped = self._braking(t)
        self._d = d
        xy = self._at(d)
        ahead = self._at(d + 1e-3)
        direction = (ahead - xy) / max(np.linalg.norm(ahead - xy), 1e-9)
        q = r.q_cmd.copy()
        qd = np.zeros_like(q)
        q[0], q[1] = xy
        q[2] = self.yaw0 + d / max(self.L, 1e-9) * self.dyaw
        qd[0], qd[1] = direction * v
        qd[2] = v / max(self.L, 1e-9) * self.dyaw
        r.command(q, qd)
        if not stopped:
            return False
        err = np.abs(r.q()[:3] - q[:3])
        return bool(np.all(err < self.tol)) or t - self._brake[0] > self.settle

    def rest(self) -> list[np.ndarray]:
        """The path still to drive, from where it has got to."""
        d0 = getattr(self, "_d", 0.0)
        return [self._at(d0), *(q for q, c in zip(self.pts, self.cum) if c > d0 + 1e-6)]

    def ahead(self, d: float, step: float = 0.05) -> list[tuple[float, float, float]]:
        """Base poses every `step` m over the next `d` m of the path from where it has got
        to (at the heading the drive turns to)."""
        d0 = getattr(self, "_d", 0.0)
        n = max(1, int(math.ceil(d / step)))
        return [(*(float(v) for v in self._at(d0 + d * i / n)), self.yaw) for i in range(n + 1)]


#: How a navigation that gave up on robots in its way says so (`robots_blocking` reads it).
IN_THE_WAY = "in the way of the final approach"


def robots_blocking(message: str, names: Iterable[str]) -> tuple[str, ...]:
    """The robots (of `names`) a failure message says were in the way of a final approach."""
    if IN_THE_WAY not in message:
        return ()
    head = message.split(IN_THE_WAY)[0].rsplit(": ", 1)[-1]
    said = {w.strip() for w in head.split(",")}
    return tuple(n for n in names if n in said)


def _round_corners(path: list[np.ndarray], cut: float) -> list[np.ndarray]:
    """Replace each inner corner by a short chamfer (a gentler turn for the base)."""
    if len(path) <= 2:
        return [np.asarray(q, float) for q in path]
    out = [np.asarray(path[0], float)]
    for i in range(1, len(path) - 1):
        a, b, c = (np.asarray(path[j], float) for j in (i - 1, i, i + 1))
        la, lc = np.linalg.norm(b - a), np.linalg.norm(c - b)
        ka, kc = min(cut, la / 2), min(cut, lc / 2)
        out.append(b + (a - b) / max(la, 1e-9) * ka)
        out.append(b + (c - b) / max(lc, 1e-9) * kc)
    out.append(np.asarray(path[-1], float))
    return out


class Navigate(Skill):
    """Coarse path to a stand-off pose, turn, then a precise straight approach to ``goal``."""

    name = "navigate"

    def __init__(
        self,
        robot: SimRobot,
        goal: tuple[float, float, float],
        standoff: float = 0.15,
        coarse_speed: float = 0.7,
        precise_speed: float = 0.15,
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
        steps.append(
            (
                "coarse",
                lambda w: _Coarse(r, stage, self.coarse_speed, self.ignore, final=(gx, gy)),
            )
        )
        steps.append(
            (
                "precise",
                lambda w: precise(r, self.goal, self.precise_speed, 0.3, self.standoff),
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

    #: How long to wait for another robot that blocks the way before giving up.
    patience: float = 40.0
    #: The straight segment the precise stage will drive after this one (checked for robots).
    final: tuple[float, float] | None = None
    #: How far ahead (m) a drive looks for a robot that has come into its path since it was
    #: planned, and how far (m) a robot must have moved for that.
    lookahead: float = 0.6
    moved: float = 0.05

    def enter(self, world: World) -> None:
        self.legs: list[BaseMove] = []
        self.k = 0
        self.t0 = 0.0
        self.blocked = ""
        self._tried = 0.0
        self._goal0 = self.goal
        self._seen: dict[str, np.ndarray] = {}
        self._looked = -1.0
        self._turning = False
        self._turned_for: list[str] = []
        self._braked = 0.0
        self._last: dict[str, np.ndarray] = {}
        self._rest: list[np.ndarray] = []
        # Never drive with the hand at a part it does not hold: draw it back first.
        near = hand_near(world, self.robot)
        self.retract: Retract | None = None if near is None else Retract(self.robot, near)
        if self.retract is not None:
            self.retract.enter(world)
            return
        self._plan(world)

    def _plan(self, world: World) -> bool:
        """Plan the path; False (and `blocked` says why) while another robot is in the way."""
        r = self.robot
        x, y, _ = (float(v) for v in r.q_cmd[:3])
        goal = self._goal0
        if math.hypot(goal[0] - x, goal[1] - y) < 0.05:
            path = [np.array([x, y]), np.array(goal[:2])]
        else:
            if abs(wrap(goal[2] - float(r.q_cmd[2]))) < 0.3:
                grid = oriented_occupancy(world, r, goal[2], ignore=self.ignore)
            else:
                grid = occupancy(world, r, ignore=self.ignore)
            # A stand-off inside an inflated obstacle backs off along the heading until free;
            # the precise stage then covers the rest in a straight line. It never backs off
            # into (or through) another robot: then it waits for that robot to move.
            g = np.array(goal[:2], float)
            back = np.array([math.cos(goal[2]), math.sin(goal[2])])
            for _ in range(30):
                if not grid.occ[grid.cell(g)]:
                    break
                g = g - back * 0.05
            end = np.array(goal[:2]) if self.final is None else np.array(self.final)
            poses = [(*(g + s * (end - g)), goal[2]) for s in np.linspace(0.0, 1.0, 8)]
            who = [n for n in robots_in_the_way(world, r, poses) if n not in self.team]
            if who:
                self.blocked = f"{', '.join(who)} {IN_THE_WAY}"
                return False
            try:
                path = astar(grid, np.array([x, y]), g)
            except SkillFailure as err:
                self.blocked = str(err)
                return False
            goal = (float(g[0]), float(g[1]), goal[2])
        self.goal = goal
        self._drive(world, path)
        return True

    def _drive(self, world: World, path: list[np.ndarray]) -> None:
        """Drive along `path` to the stand-off, noting where the other robots stood."""
        r = self.robot
        self.legs = [PathMove(r, [np.asarray(q, float) for q in path], self.goal[2], self.speed)]
        self.k = 0
        self.legs[0].enter(world)
        self.blocked = ""
        self._seen = {n: np.asarray(o.base_pose()[:2], float) for n, o in world.robots.items()}
        self._looked = -1.0
        self._looked_at: dict[str, np.ndarray] = {}
        self._turning = False

    def _came_in(self, world: World, leg: PathMove) -> list[str]:
        """Robots that moved since the path was planned and now stand (still since the last
        look: one driving by is gone when this robot gets there) on its next stretch."""
        r = self.robot
        now = {n: np.asarray(o.base_pose()[:2], float) for n, o in world.robots.items()}
        before, self._looked_at = self._looked_at, now
        moved = [
            n
            for n in now
            if n != r.name
            and n not in self.team
            and n in self._seen
            and n in before
            and np.linalg.norm(now[n] - self._seen[n]) > self.moved
            and np.linalg.norm(now[n] - before[n]) < 0.005
        ]
        if not moved:
            return []
        poses = leg.ahead(self.lookahead)
        return [n for n in bases_in_the_way(world, r, poses) if n in moved]

    def _still_moving(self, world: World) -> bool:
        """Whether a robot braked for has moved since the last look (a robot passing by is
        let by; one that stops is driven round where it stands)."""
        now = {n: np.asarray(world.robots[n].base_pose()[:2], float) for n in self._turned_for}
        last, self._last = self._last, now
        return any(n not in last or np.linalg.norm(now[n] - last[n]) > 0.01 for n in now)

    def _round(self, world: World) -> bool:
        """A path from where the base stopped to the same stand-off, round the robots where
        they stand now; False while there is none (`blocked` names them)."""
        r = self.robot
        x, y = (float(v) for v in r.q_cmd[:2])
        rest = [np.array([x, y]), *self._rest[1:]]
        poses = _along(rest, self.goal[2], 0.05)
        if not [n for n in bases_in_the_way(world, r, poses) if n not in self.team]:
            self._drive(world, rest)  # the robot has gone by: drive on as planned
            return True
        grids = [oriented_occupancy(world, r, self.goal[2], ignore=self.ignore)]
        if abs(wrap(self.goal[2] - float(r.q_cmd[2]))) >= 0.3:
            grids.insert(0, occupancy(world, r, ignore=self.ignore))
        for grid in grids:
            try:
                path = astar(grid, np.array([x, y]), np.array(self.goal[:2]))
            except SkillFailure:
                continue
            self._drive(world, path)
            return True
        self.blocked = f"{', '.join(self._turned_for)} {IN_THE_WAY}"
        return False

    def update(self, world: World, t: float) -> bool:
        if self.retract is not None:
            if not self.retract.update(world, t):
                return False
            self.retract = None
            self._tried = t - 1.0  # plan now
        if self._turning:  # braked for a robot that came into the path: round it
            if t - self._tried < 0.25:
                return False
            self._tried = t
            if self._still_moving(world) or not self._round(world):
                if t - self._braked > self.patience:
                    raise SkillFailure(
                        f"navigate: {self.blocked} (waited {t - self._braked:.0f} s)"
                    )
                return False
            self.t0 = t
        if not self.legs:
            if t - self._tried < 1.0:
                return False
            self._tried = t
            if not self._plan(world):
                if t > self.patience:
                    raise SkillFailure(f"navigate: {self.blocked} (waited {t:.0f} s)")
                return False
            self.t0 = t
        if self.k >= len(self.legs):  # done (updated again after it said so)
            return True
        leg = self.legs[self.k]
        if (
            isinstance(leg, PathMove)
            and leg._brake is None
            and t - self.t0 < leg.T  # still on the way (not settling at the stand-off)
            and t - self._looked >= 0.1
        ):
            self._looked = t
            who = self._came_in(world, leg)
            if who:
                leg.brake(t - self.t0)
                self._turned_for = who
        if not leg.update(world, t - self.t0):
            return False
        if leg._brake is not None:
            self._turning, self._braked, self._tried = True, t, t
            self._last, self._rest = {}, leg.rest()
            self.legs = []
            return self.update(world, t)
        self.k += 1
        if self.k >= len(self.legs):
            return True
        self.t0 = t
        self.legs[self.k].enter(world)
        return False


Pose = tuple[float, float, float]


def drive_poses(phase: Phase | None, step: float = 0.1) -> dict[str, list[Pose]]:
    """Where the base drives running in `phase` still take their robots: robot name -> base
    poses every `step` m along the rest of the coarse path and the straight final approach
    (a drive not yet planned: its stand-off and final approach). Empty for a phase that does
    not drive the base (an arm move, a grasp): the robot works where it stands."""
    out: dict[str, list[Pose]] = {}
    if isinstance(phase, Together):
        for ph in phase.phases:
            for name, poses in drive_poses(ph, step).items():
                out.setdefault(name, []).extend(poses)
    elif isinstance(phase, SeqPhase):
        return drive_poses(getattr(phase, "cur", None), step)
    elif isinstance(phase, _Coarse) and hasattr(phase, "legs"):
        r = phase.robot
        here = np.asarray(r.q_cmd[:2], float)
        poses: list[Pose] = []
        leg = phase.legs[phase.k] if phase.k < len(phase.legs) else None
        if isinstance(leg, PathMove) and hasattr(leg, "pts"):
            k = int(np.argmin(np.linalg.norm(leg.pts - here, axis=1)))
            poses += _along([here, *leg.pts[k + 1 :]], leg.yaw, step)
        stand = phase.goal if phase.legs else phase._goal0
        end = stand[:2] if phase.final is None else phase.final
        poses += _along([np.asarray(stand[:2]), np.asarray(end)], stand[2], step)
        out[r.name] = poses
    elif isinstance(phase, BaseMove) and hasattr(phase, "inner"):
        r = phase.robot
        poses = _along(
            [np.asarray(r.q_cmd[:2], float), np.asarray(phase.goal[:2])], phase.goal[2], step
        )
        out[r.name] = poses
    return out


def _along(pts: list[np.ndarray], yaw: float, step: float) -> list[Pose]:
    """Poses every `step` m along a polyline, at heading `yaw` (its end included)."""
    out: list[Pose] = []
    for a, b in zip(pts, pts[1:]):
        n = max(1, int(math.ceil(float(np.linalg.norm(b - a)) / step)))
        out += [(*(a + (b - a) * (i / n)), yaw) for i in range(n + 1)]
    return [(float(x), float(y), float(w)) for x, y, w in out] or [
        (float(pts[0][0]), float(pts[0][1]), yaw)
    ]
