"""How high the youBot's hand reaches when it is level, from the kinematic model.

A bar is carried and placed upright with the gripper level (its approach horizontal); the
highest such TCP, a given distance ahead of the base centre, bounds where the place and
screw skills may hold a bar that goes into a hole high up (the stacked stool's lower top,
0.48 m up): `level_height` finds it by bisection on the arm-only IK (pinocchio). The highest
at any distance (`highest_level`, the base free to stand where it likes: a team carry sets a
panel down there) is `level_height` at its best reach. `from_above_height` is the same bound
for the Torq ring of a tool coming from above (a fastener driven level). `side_band` is the
band of Torq ring heights a hand with its wrist rolled a quarter turn holds (the TCP's x, the
ring's axis, level across the approach, the approach `SIDE_TILT` below level: the other pose
for a fastener driven level), the base free to stand where it likes (whole-body IK; the TCP
sits a few mm off the wrist's roll axis, so the arm alone, base fixed, misses by that much).
"""

from __future__ import annotations

from functools import cache

import numpy as np
from scipy.optimize import minimize_scalar

from ikeabot.kinematics.ik import WHOLE_BODY_DOFS, IkOptions, IkTarget, solve_ik_multi
from ikeabot.kinematics.model import TCP_FRAME, YoubotModel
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


#: The quarter-turned hand's approach points this far (rad) below level (`fasten_pose`:
#: level, the tool's weight saturates arm joint 4).
SIDE_TILT = 0.5
#: How far behind the TCP (m) the whole-body IK of `side_ok` starts the base.
SIDE_SEED_BACK = 0.55
#: The quarter-turned wrist counts as rolled when the TCP's x is this close to the wanted
#: axis (cosine; the IK's convergence test covers position and approach only).
ROLL_COS = 0.998


def side_ok(ym: YoubotModel, z: float, ahead: float = 0.07) -> bool:
    """Whether a hand with its wrist rolled a quarter turn (TCP x level, across the
    approach), its approach `SIDE_TILT` below level, holds a point `ahead` m in front of the
    TCP (the Torq ring's centre) `z` m above the floor, the base free (whole-body IK)."""
    import pinocchio as pin

    seeds = []
    for s in reach_seeds(ym):
        s = s.copy()
        s[0] = -SIDE_SEED_BACK
        seeds.append(s)
    approach = np.array([np.cos(SIDE_TILT), 0.0, -np.sin(SIDE_TILT)])
    roll = np.array([0.0, 1.0, 0.0])
    opts = IkOptions(dofs=WHOLE_BODY_DOFS, max_iter=300, joint_cost={0: 3.0, 1: 3.0, 2: 3.0})
    target = IkTarget(np.array([0.0, 0.0, z]) - approach * ahead, approach, roll, roll_weight=1.0)
    res = solve_ik_multi(ym, seeds, target, opts)
    if not res.converged:
        return False
    data = ym.model.createData()
    pin.forwardKinematics(ym.model, data, res.q)
    T = pin.updateFramePlacement(ym.model, data, ym.frame_id(TCP_FRAME)).homogeneous
    return abs(float(T[:3, 0] @ roll)) > ROLL_COS


def side_band(ym: YoubotModel, tol: float = 0.002) -> tuple[float, float]:
    """The lowest and highest Torq ring (m above the floor) a hand with its wrist rolled a
    quarter turn holds (`side_ok`), to within `tol`; (nan, nan) when it holds none."""
    top = _highest(lambda z: side_ok(ym, z), 0.3, 1.0, 0.1, tol)
    if top != top:  # nan: none from 0.3 m up; nothing below holds it either (taken so)
        return float("nan"), float("nan")
    low = -_highest(lambda z: side_ok(ym, -z), -0.3, 0.0, 0.1, tol)
    return low, top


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


@cache
def side_band_of(dims: YoubotDims = YoubotDims()) -> tuple[float, float]:
    """`side_band` of the youBot with these dimensions, computed once a process."""
    return side_band(YoubotModel.build(dims))
