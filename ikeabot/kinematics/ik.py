"""Damped-least-squares inverse kinematics for the 5-DOF youBot arm and its base.

The arm cannot reach arbitrary 6-D poses, so the primary task is position plus approach
axis (the TCP z axis); an optional roll axis (TCP x) is a weighted secondary row. Whole-body
IK adds the planar base joints (x, y, yaw) when the arm alone cannot reach.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy.linalg import _umath_linalg

from ikeabot.kinematics.model import ARM_SLICE, BASE_SLICE, TCP_FRAME, YoubotModel

ARM_DOFS = tuple(range(ARM_SLICE.start, ARM_SLICE.stop))
WHOLE_BODY_DOFS = tuple(range(BASE_SLICE.start, ARM_SLICE.stop))


@dataclass(frozen=True)
class IkTarget:
    """Where the TCP should be: position, approach axis (TCP z), optional roll axis (TCP x).

    With ``rotation`` set, the full orientation is the target (6-D) and the axes are ignored.
    """

    position: np.ndarray
    approach: np.ndarray | None = None
    roll: np.ndarray | None = None
    rotation: np.ndarray | None = None
    roll_weight: float = 0.3
    #: A gripper is symmetric: roll axis +x and -x are the same grasp.
    roll_symmetric: bool = True

    @staticmethod
    def pose(T: np.ndarray) -> IkTarget:
        return IkTarget(position=T[:3, 3].copy(), rotation=T[:3, :3].copy())


@dataclass(frozen=True)
class IkResult:
    q: np.ndarray
    converged: bool
    position_error: float
    axis_error: float
    iterations: int


@dataclass(frozen=True)
class IkOptions:
    dofs: tuple[int, ...] = ARM_DOFS
    max_iter: int = 200
    damping: float = 1e-3
    step: float = 1.0
    max_step: float = 0.3
    pos_tol: float = 1e-4
    axis_tol: float = 1e-3
    posture_weight: float = 0.0
    #: Relative cost of moving a joint (e.g. make the base dearer than the arm).
    joint_cost: dict[int, float] = field(default_factory=dict)
    frame: str = TCP_FRAME
    #: Stop when no joint moves more than this (rad or m) in an iteration, after clipping
    #: to the limits: a least-squares optimum, a local minimum or a joint on its limit that
    #: misses the tolerances, where further iterations would not move q either.
    stall_step: float = 1e-7


Vec3 = tuple[float, float, float]


def _cross(a: Vec3, b: Vec3) -> Vec3:
    """a x b for 3-vectors as float tuples (np.cross costs ~30 us a call; this < 1 us)."""
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a: Vec3, b: Vec3) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _norm(a: Vec3) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _perp_basis(a: Vec3) -> tuple[Vec3, Vec3]:
    """Two unit vectors orthogonal to a."""
    t = (1.0, 0.0, 0.0) if abs(a[0]) < 0.9 else (0.0, 1.0, 0.0)
    c = _cross(a, t)
    n = _norm(c)
    b1 = (c[0] / n, c[1] / n, c[2] / n)
    return b1, _cross(a, b1)


def _axis_error(cur: Vec3, des: Vec3) -> Vec3:
    """Rotation vector (world) that turns axis ``cur`` onto ``des``."""
    c = _cross(cur, des)
    s = _norm(c)
    ang = math.atan2(s, _dot(cur, des))
    if s < 1e-12:
        if ang < 1e-6:
            return (0.0, 0.0, 0.0)
        b = _perp_basis(cur)[0]
        return (b[0] * ang, b[1] * ang, b[2] * ang)
    k = ang / s
    return (c[0] * k, c[1] * k, c[2] * k)


def _unit(v: np.ndarray | tuple) -> Vec3:
    x, y, z = (float(c) for c in v)
    n = math.sqrt(x * x + y * y + z * z)
    return (x / n, y / n, z / n)


def task_error(T: np.ndarray, target: IkTarget) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Error vector, the matrix that maps a world twist (v, w) to its rate, pos and axis error.

    Plain float arithmetic on the 3-vectors: this runs at every IK iteration."""
    rows = T[:3, :4].tolist()
    cx = (rows[0][0], rows[1][0], rows[2][0])
    cz = (rows[0][2], rows[1][2], rows[2][2])
    px, py, pz = (float(c) for c in target.position)
    ep = (px - rows[0][3], py - rows[1][3], pz - rows[2][3])
    err = [ep[0], ep[1], ep[2]]
    M = [[1.0, 0, 0, 0, 0, 0], [0, 1.0, 0, 0, 0, 0], [0, 0, 1.0, 0, 0, 0]]
    axis_err = 0.0
    if target.rotation is not None:
        R = T[:3, :3]
        er = R @ pin.log3(R.T @ np.asarray(target.rotation, float))
        err.extend(float(v) for v in er)
        M += [[0, 0, 0, 1.0, 0, 0], [0, 0, 0, 0, 1.0, 0], [0, 0, 0, 0, 0, 1.0]]
        axis_err = float(np.linalg.norm(er))
    else:
        if target.approach is not None:
            ea = _axis_error(cz, _unit(target.approach))
            b1, b2 = _perp_basis(cz)
            err += [_dot(b1, ea), _dot(b2, ea)]
            M += [[0, 0, 0, *b1], [0, 0, 0, *b2]]
            axis_err = _norm(ea)
        if target.roll is not None:
            r = tuple(float(c) for c in target.roll)
            d = _dot(r, cz)
            x_des = (r[0] - cz[0] * d, r[1] - cz[1] * d, r[2] - cz[2] * d)
            n = _norm(x_des)
            if n > 1e-9:
                x_des = (x_des[0] / n, x_des[1] / n, x_des[2] / n)
                if target.roll_symmetric and _dot(x_des, cx) < 0.0:
                    x_des = (-x_des[0], -x_des[1], -x_des[2])
                er = _axis_error(cx, x_des)
                w = target.roll_weight
                err.append(w * _dot(er, cz))
                M.append([0, 0, 0, w * cz[0], w * cz[1], w * cz[2]])
    return np.array(err), np.array(M, float), _norm(ep), axis_err


def solve_ik(
    ym: YoubotModel,
    q0: np.ndarray,
    target: IkTarget,
    opts: IkOptions = IkOptions(),
    q_posture: np.ndarray | None = None,
) -> IkResult:
    """Damped least squares from q0 over the joints in ``opts.dofs``; limits clipped each step."""
    model = ym.model
    data = ym.scratch_data()
    fid = ym.frame_id(opts.frame)
    dofs = np.array(opts.dofs)
    cost = np.array([opts.joint_cost.get(int(i), 1.0) for i in dofs])
    damp = np.diag(opts.damping * cost**2)
    q = ym.clip(np.array(q0, float))
    qp = q.copy() if q_posture is None else np.asarray(q_posture, float)
    pe = ae = np.inf
    it = 0
    for it in range(1, opts.max_iter + 1):
        pin.forwardKinematics(model, data, q)
        T = pin.updateFramePlacement(model, data, fid).homogeneous
        err, M, pe, ae = task_error(T, target)
        if pe < opts.pos_tol and ae < opts.axis_tol:
            return IkResult(q, True, pe, ae, it)
        J = M @ pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)[:, dofs]
        H = J.T @ J + damp
        # np.linalg.solve's own LAPACK call without its checks (H is damped: never singular)
        Jp = _umath_linalg.solve(H, J.T, signature="dd->d")
        dq = Jp @ err * opts.step
        if opts.posture_weight > 0.0:
            # Posture in the (approximate) null space: does not bias the task at convergence.
            # It fades out near the goal, where the damped projector leaks into the task.
            fade = min(1.0, float(np.linalg.norm(err)) / 0.05)
            dq += (np.eye(len(dofs)) - Jp @ J) @ (opts.posture_weight * fade * (qp[dofs] - q[dofs]))
        n = float(np.max(np.abs(dq)))
        if n > opts.max_step:
            dq *= opts.max_step / n
        q_prev = q
        q = q.copy()
        q[dofs] += dq
        q = ym.clip(q)
        if float(np.max(np.abs(q - q_prev))) < opts.stall_step:
            break  # stalled (often on a joint limit): more iterations would not move q
    pin.forwardKinematics(model, data, q)
    T = pin.updateFramePlacement(model, data, fid).homogeneous
    _, _, pe, ae = task_error(T, target)
    return IkResult(q, bool(pe < opts.pos_tol and ae < opts.axis_tol), pe, ae, it)


def solve_ik_multi(
    ym: YoubotModel, seeds: list[np.ndarray], target: IkTarget, opts: IkOptions = IkOptions()
) -> IkResult:
    """Best of several seeds (first converged one, else the smallest error)."""
    best: IkResult | None = None
    for s in seeds:
        r = solve_ik(ym, s, target, opts)
        if r.converged:
            return r
        if (
            best is None
            or r.position_error + 0.1 * r.axis_error < best.position_error + 0.1 * best.axis_error
        ):
            best = r
    assert best is not None
    return best


def whole_body_ik(
    ym: YoubotModel,
    q0: np.ndarray,
    target: IkTarget,
    opts: IkOptions = IkOptions(),
    base_cost: float = 1.5,
) -> IkResult:
    """Arm-only IK first; if it cannot reach, move the base too (base joints cost more)."""
    r = solve_ik(ym, q0, target, opts)
    if r.converged:
        return r
    wb = IkOptions(
        dofs=WHOLE_BODY_DOFS,
        max_iter=max(opts.max_iter, 600),
        damping=opts.damping,
        step=opts.step,
        max_step=opts.max_step,
        pos_tol=opts.pos_tol,
        axis_tol=opts.axis_tol,
        posture_weight=max(opts.posture_weight, 0.05),
        joint_cost={0: base_cost, 1: base_cost, 2: base_cost},
        frame=opts.frame,
        stall_step=opts.stall_step,
    )
    return solve_ik(ym, q0, target, wb, q_posture=ym.neutral(tuple(q0[BASE_SLICE])))


def twist_to_qdot(
    J: np.ndarray,
    twist: np.ndarray,
    damping: float = 1e-3,
    cost: np.ndarray | None = None,
    posture: np.ndarray | None = None,
    posture_weight: float = 0.0,
) -> np.ndarray:
    """Damped least-squares joint velocities for a world twist (v, w) of a frame."""
    n = J.shape[1]
    c = np.ones(n) if cost is None else cost
    H = J.T @ J + np.diag(damping * c**2 + posture_weight)
    g = J.T @ twist
    if posture is not None:
        g = g + posture_weight * posture
    return np.linalg.solve(H, g)
