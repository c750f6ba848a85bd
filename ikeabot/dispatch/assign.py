"""Robots for the one-robot steps handed out in the same moment, chosen jointly.

The greedy rule (`ikeabot.dispatch.board`) gives ready steps out one at a time, in plan order,
each to the robot free the longest: three slides that start together may then send two robots
to each other's side, their routes crossing, and they jam. When a route model is known
(`RouteModel`: where each robot would drive to begin a step) and two or more ready steps each
have one robot still to choose, the steps the greedy rule serves get their robots jointly:
the assignment with the least total route length, plus `CONFLICT` for every pair of routes
that cross or meet, in proportion for a pair that passes closer than the robots' half widths
(their lanes overlap: 0 at that distance, all of it at none), counting the routes of steps
started or claimed in that same moment. Steps with no route cost nothing; ties keep the
greedy rule's order. Small cases are solved exactly (every assignment); large ones by
`scipy.optimize.linear_sum_assignment` on route lengths alone.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

if TYPE_CHECKING:
    from ikeabot.dispatch.board import StepRun

Point = tuple[float, float]

#: A route pair that crosses or shares a lane costs this much (m of travel): one jam costs
#: more than any detour across a cell.
CONFLICT = 20.0
#: Room (m) two routes keep between the robots' sides when they pass.
MARGIN = 0.02
#: Beyond this many assignments the route lengths alone are minimised (Hungarian method).
EXACT_LIMIT = 5040


@dataclass(frozen=True)
class Route:
    """Where a robot drives to begin a step: from where it stands, through `points`, to
    where the step has it first (a single point: it does not drive). `width`: its base's
    width (m), the lane it takes."""

    robot: str
    points: tuple[Point, ...]
    width: float

    @property
    def length(self) -> float:
        return sum(math.dist(a, b) for a, b in zip(self.points, self.points[1:]))


@runtime_checkable
class RouteModel(Protocol):
    """Where `robot` would drive to begin `run` (None: not known)."""

    def route(self, run: StepRun, robot: str) -> Route | None: ...


@dataclass(frozen=True)
class Choice:
    """One step's robot to choose: its candidates in the greedy rule's order, and the one
    the greedy rule chose."""

    step: int
    candidates: tuple[str, ...]
    greedy: str


def _seg_dist(p: np.ndarray, q: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    """The least distance between segments pq and ab (0 when they cross)."""

    def cross(o, u, v) -> float:
        return float((u[0] - o[0]) * (v[1] - o[1]) - (u[1] - o[1]) * (v[0] - o[0]))

    d1, d2 = cross(a, b, p), cross(a, b, q)
    d3, d4 = cross(p, q, a), cross(p, q, b)
    if ((d1 > 0) != (d2 > 0)) and ((d3 > 0) != (d4 > 0)) and d1 and d2 and d3 and d4:
        return 0.0

    def point_seg(x, s, t) -> float:
        st = t - s
        n = float(st @ st)
        u = 0.0 if n == 0.0 else min(max(float((x - s) @ st) / n, 0.0), 1.0)
        return float(np.linalg.norm(x - (s + u * st)))

    return min(point_seg(p, a, b), point_seg(q, a, b), point_seg(a, p, q), point_seg(b, p, q))


def route_gap(a: Route, b: Route) -> float:
    """The least distance between two routes' centre lines."""
    pa = [np.asarray(x, float) for x in a.points]
    pb = [np.asarray(x, float) for x in b.points]
    sa = list(zip(pa, pa[1:])) or [(pa[0], pa[0])]
    sb = list(zip(pb, pb[1:])) or [(pb[0], pb[0])]
    return min(_seg_dist(p, q, s, t) for p, q in sa for s, t in sb)


def overlap(a: Route, b: Route) -> float:
    """How far the two routes' lanes overlap, from 0 (they pass the robots' half widths and
    `MARGIN` apart or more) to 1 (they cross or meet)."""
    clear = (a.width + b.width) / 2 + MARGIN
    return max(0.0, 1.0 - route_gap(a, b) / clear)


def conflict(a: Route, b: Route) -> bool:
    """The two routes cross, or pass closer than their robots' half widths and `MARGIN`."""
    return overlap(a, b) > 0.0


def joint_assignment(
    choices: Sequence[Choice],
    route: Callable[[int, str], Route | None],
    fixed: Sequence[Route] = (),
) -> dict[int, str]:
    """Step -> robot for every choice: each robot at most once, the least total route length
    plus `CONFLICT` times each pair's `overlap` (among the chosen routes and with `fixed`); the
    greedy rule's own assignment when no better one exists (ties go to earlier candidates,
    step by step in the order given). Every choice is served (the greedy rule served them all)."""
    steps = [c.step for c in choices]
    cache: dict[tuple[int, str], Route | None] = {}

    def r(j: int, q: str) -> Route | None:
        if (j, q) not in cache:
            cache[(j, q)] = route(j, q)
        return cache[(j, q)]

    robots = sorted({q for c in choices for q in c.candidates})
    total = 1
    for k in range(len(choices)):
        total *= max(len(robots) - k, 1)
    if total > EXACT_LIMIT:
        return _hungarian(choices, r)

    def cost(assign: Sequence[str]) -> float:
        routes = [r(j, q) for j, q in zip(steps, assign)]
        known = [x for x in routes if x is not None]
        c = sum(x.length for x in known)
        for x, y in itertools.combinations(known, 2):
            c += CONFLICT * overlap(x, y)
        for x in known:
            c += CONFLICT * sum(overlap(x, f) for f in fixed if f.robot != x.robot)
        return round(c, 6)

    best: tuple[float, tuple[int, ...]] | None = None
    best_assign: tuple[str, ...] = tuple(c.greedy for c in choices)
    for assign in _assignments(choices):
        key = (cost(assign), tuple(c.candidates.index(q) for c, q in zip(choices, assign)))
        if best is None or key < best:
            best, best_assign = key, assign
    return dict(zip(steps, best_assign))


def _assignments(choices: Sequence[Choice]):
    """Every way to give each choice one of its candidates, no robot twice."""

    def rec(k: int, used: frozenset[str], acc: tuple[str, ...]):
        if k == len(choices):
            yield acc
            return
        for q in choices[k].candidates:
            if q not in used:
                yield from rec(k + 1, used | {q}, (*acc, q))

    yield from rec(0, frozenset(), ())


def _hungarian(
    choices: Sequence[Choice], route: Callable[[int, str], Route | None]
) -> dict[int, str]:
    """Least total route length (no conflict term), by `linear_sum_assignment`."""
    from scipy.optimize import linear_sum_assignment

    robots = sorted({q for c in choices for q in c.candidates})
    big = 1e6
    m = np.full((len(choices), len(robots)), big)
    for i, c in enumerate(choices):
        for k, q in enumerate(c.candidates):
            x = route(c.step, q)
            # a small rank term keeps the greedy order among equal lengths
            m[i, robots.index(q)] = (0.0 if x is None else x.length) + 1e-6 * k
    rows, cols = linear_sum_assignment(m)
    out = {choices[i].step: robots[k] for i, k in zip(rows, cols) if m[i, k] < big}
    if len(out) < len(choices):  # cannot happen when the greedy rule served them all
        return {c.step: c.greedy for c in choices}
    return out


def routes_of(runs: Mapping[int, tuple[StepRun, Sequence[str]]], model: RouteModel) -> list[Route]:
    """The known routes of the robots of steps already given out (step -> run, robots)."""
    out = []
    for run, robots in runs.values():
        for q in robots:
            x = model.route(run, q)
            if x is not None:
                out.append(x)
    return out


__all__ = ["CONFLICT", "Choice", "Route", "RouteModel", "conflict", "joint_assignment", "overlap"]
