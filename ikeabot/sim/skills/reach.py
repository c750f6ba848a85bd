"""How high the youBot's hand reaches when it is level, from the kinematic model.

A bar is carried and placed upright with the gripper level (its approach horizontal); the
highest such TCP, a given distance ahead of the base centre, bounds where the place and
screw skills may hold a bar that goes into a hole high up (the stacked stool's lower top,
0.48 m up): `level_height` finds it by bisection on the arm-only IK (pinocchio). The highest
at any distance (`highest_level`, the base free to stand where it likes: a team carry sets a
panel down there) is `level_height` at its best reach. `from_above_height` is the same bound
for the Torq ring of a tool coming from above (a fastener driven level).
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.optimize import minimize_scalar

from ikeabot.kinematics.ik import IkTarget, solve_ik_multi
from ikeabot.kinematics.model import YoubotModel
from ikeabot.robot.youbot import YoubotDims

#: Below the highest level TCP the skills keep this much (m): tracking error, the IK's 3 mm.
REACH_MARGIN = 0.006
#: The distances ahead of the base centre (m) `highest_level` looks between, and how near
#: it finds the best one (the top is flat there: 1 cm off it costs well under 1 mm).
REACH_RANGE, REACH_TOL = (0.30, 0.55), 0.005


def reach_seeds(ym: YoubotModel) -> list[np.ndarray]:
    """Arm configurations the IK starts from: neutral and six fixed random ones."""
    rng = np.random.default_rng(0)
    out = [ym.neutral()]
    for _ in range(6):
        q = ym.neutral()
        q[3:8] = rng.uniform(ym.lower[3:8], ym.upper[3:8])
        out.append(q)
    return out


def _highest(ok, start: float, stop: float, step: float, tol: float) -> float:
    """The highest z with `ok(z)`, to within `tol`: upwards from `start` in `step`s to the
    first height out of reach, then bisection; nan when none up to `stop` is."""
    lo = None
    for z in np.arange(start, stop, step):
        if ok(float(z)):
            lo = float(z)
        elif lo is not None:
            break
    if lo is None:
        return float("nan")
    hi = lo + step
    while hi - lo > tol:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo


def level_height(ym: YoubotModel, reach: float, tol: float = 0.001) -> float:
    """The highest TCP (m above the floor) with the gripper level, `reach` ahead of the base
    centre along the base's heading (the base at the origin), to within `tol`."""
    seeds = reach_seeds(ym)
    approach = np.array([1.0, 0.0, 0.0])

    def ok(z: float) -> bool:
        res = solve_ik_multi(ym, seeds, IkTarget(np.array([reach, 0.0, z]), approach, None))
        return res.converged

    return _highest(ok, 0.2, 1.0, 0.1, tol)


def from_above_height(ym: YoubotModel, reach: float, ahead: float, tol: float = 0.001) -> float:
    """The highest point (m above the floor) `ahead` below the TCP of a hand pointing straight
    down, its x axis level along the base's heading, `reach` ahead of the base centre: the
    Torq ring's centre as the tool comes from above onto a fastener driven level (`Fasten`;
    `ahead`: the ring's offset along the approach)."""
    seeds = reach_seeds(ym)
    down, roll = np.array([0.0, 0.0, -1.0]), np.array([1.0, 0.0, 0.0])

    def ok(z: float) -> bool:
        res = solve_ik_multi(ym, seeds, IkTarget(np.array([reach, 0.0, z + ahead]), down, roll))
        return res.converged

    return _highest(ok, 0.0, 0.6, 0.05, tol)


def highest_level(ym: YoubotModel, tol: float = 0.001) -> float:
    """The highest TCP (m above the floor) with the gripper level at any distance ahead of
    the base centre: `level_height` (to within `tol`) at its best reach in REACH_RANGE."""
    best = minimize_scalar(
        lambda reach: -level_height(ym, float(reach), tol),
        bounds=REACH_RANGE,
        method="bounded",
        options={"xatol": REACH_TOL},
    )
    return float(-best.fun)


@cache
def highest_level_of(dims: YoubotDims = YoubotDims()) -> float:
    """`highest_level` of the youBot with these dimensions, computed once a process."""
    return highest_level(YoubotModel.build(dims))
