"""Damped-least-squares inverse kinematics for the 5-DOF youBot arm and its base.

The arm cannot reach arbitrary 6-D poses, so the primary task is position plus approach
axis (the TCP z axis); an optional roll axis (TCP x) is a weighted secondary row. Whole-body
IK adds the planar base joints (x, y, yaw) when the arm alone cannot reach.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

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


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b for 3-vectors (np.cross costs ~30 us a call in its axis handling; this ~2 us)."""
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _perp_basis(a: np.ndarray) -> np.ndarray:
    """Two unit vectors orthogonal to a (as rows)."""
    t = np.array([1.0, 0.0, 0.0]) if abs(a[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    b1 = _cross(a, t)
    b1 /= np.linalg.norm(b1)
    return np.vstack([b1, _cross(a, b1)])


def _axis_error(cur: np.ndarray, des: np.ndarray) -> np.ndarray:
    """Rotation vector (world) that turns axis ``cur`` onto ``des``."""
    c = _cross(cur, des)
    s = np.linalg.norm(c)
    ang = np.arctan2(s, float(np.dot(cur, des)))
    if s < 1e-12:
        if ang < 1e-6:
            return np.zeros(3)
        return _perp_basis(cur)[0] * ang
    return c / s * ang


def task_error(T: np.ndarray, target: IkTarget) -> tuple[np.ndarray, np.ndarray, float, float]:
    """Error vector, the matrix that maps a world twist (v, w) to its rate, pos and axis error."""
    R = T[:3, :3]
    ep = np.asarray(target.position, float) - T[:3, 3]
    rows_err = [ep]
    rows_map = [np.hstack([np.eye(3), np.zeros((3, 3))])]
    axis_err = 0.0
    if target.rotation is not None:
        er = R @ pin.log3(R.T @ np.asarray(target.rotation, float))
        rows_err.append(er)
        rows_map.append(np.hstack([np.zeros((3, 3)), np.eye(3)]))
        axis_err = float(np.linalg.norm(er))
    else:
        if target.approach is not None:
            a_des = np.asarray(target.approach, float)
            a_des = a_des / np.linalg.norm(a_des)
            z = R[:, 2]
            ea = _axis_error(z, a_des)
            B = _perp_basis(z)
            rows_err.append(B @ ea)
            rows_map.append(np.hstack([np.zeros((2, 3)), B]))
            axis_err = float(np.linalg.norm(ea))
        if target.roll is not None:
            z = R[:, 2]
            x_des = np.asarray(target.roll, float)
            x_des = x_des - z * float(np.dot(x_des, z))
            n = np.linalg.norm(x_des)
            if n > 1e-9:
                x_des = x_des / n
                if target.roll_symmetric and float(np.dot(x_des, R[:, 0])) < 0.0:
                    x_des = -x_des
                er = _axis_error(R[:, 0], x_des)
                w = target.roll_weight
                rows_err.append(np.array([w * float(np.dot(er, z))]))
                rows_map.append(w * np.hstack([np.zeros(3), z])[None, :])
    return np.concatenate(rows_err), np.vstack(rows_map), float(np.linalg.norm(ep)), axis_err


def solve_ik(
    ym: YoubotModel,
    q0: np.ndarray,
    target: IkTarget,
    opts: IkOptions = IkOptions(),
    q_posture: np.ndarray | None = None,
) -> IkResult:
    """Damped least squares from q0 over the joints in ``opts.dofs``; limits clipped each step."""
    model = ym.model
    data = model.createData()
    fid = ym.frame_id(opts.frame)
    dofs = np.array(opts.dofs)
    cost = np.array([opts.joint_cost.get(int(i), 1.0) for i in dofs])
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
        H = J.T @ J + np.diag(opts.damping * cost**2)
        Jp = np.linalg.solve(H, J.T)
        dq = Jp @ err * opts.step
        if opts.posture_weight > 0.0:
            # Posture in the (approximate) null space: does not bias the task at convergence.
            # It fades out near the goal, where the damped projector leaks into the task.
            fade = min(1.0, float(np.linalg.norm(err)) / 0.05)
            dq += (np.eye(len(dofs)) - Jp @ J) @ (opts.posture_weight * fade * (qp[dofs] - q[dofs]))
        n = np.max(np.abs(dq))
        if n > opts.max_step:
            dq *= opts.max_step / n
        q = q.copy()
        q[dofs] += dq
        q = ym.clip(q)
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
