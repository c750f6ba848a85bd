"""How high the youBot's hand reaches when it is level, from the kinematic model.

A bar is carried and placed upright with the gripper level (its approach horizontal); the
highest such TCP, a given distance ahead of the base centre, bounds where the place and
screw skills may hold a bar that goes into a hole high up (the stacked stool's lower top,
0.48 m up): `level_height` finds it by bisection on the arm-only IK (pinocchio).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ikeabot.kinematics.ik import IkTarget, solve_ik_multi

if TYPE_CHECKING:
    from ikeabot.kinematics.model import YoubotModel

#: Below the highest level TCP the skills keep this much (m): tracking error, the IK's 3 mm.
REACH_MARGIN = 0.006


def reach_seeds(ym: YoubotModel) -> list[np.ndarray]:
    """Arm configurations the IK starts from: neutral and six fixed random ones."""
    rng = np.random.default_rng(0)
    out = [ym.neutral()]
    for _ in range(6):
        q = ym.neutral()
        q[3:8] = rng.uniform(ym.lower[3:8], ym.upper[3:8])
        out.append(q)
    return out


def level_height(ym: YoubotModel, reach: float, tol: float = 0.001) -> float:
    """The highest TCP (m above the floor) with the gripper level, `reach` ahead of the base
    centre along the base's heading (the base at the origin), to within `tol`."""
    seeds = reach_seeds(ym)
    approach = np.array([1.0, 0.0, 0.0])

    def ok(z: float) -> bool:
        res = solve_ik_multi(ym, seeds, IkTarget(np.array([reach, 0.0, z]), approach, None))
        return res.converged

    lo = None
    for z in np.arange(0.2, 1.0, 0.1):  # upwards, to the first height out of reach
        if ok(float(z)):
            lo = float(z)
        elif lo is not None:
            break
    if lo is None:
        return float("nan")
    hi = lo + 0.1
    while hi - lo > tol:
        mid = (lo + hi) / 2
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo
