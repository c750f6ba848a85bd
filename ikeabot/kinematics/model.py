"""Pinocchio model of our youBot: forward kinematics and frame Jacobians.

The model is built once from the generated URDF and then only read; every computation takes
its own ``pin.Data`` (as in pinocchio's examples). The configuration vector has the URDF joint
order: ``[base_x, base_y, base_yaw, arm_joint_1..5, finger_l, finger_r]`` (nq == nv == 10).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin
from numpy._core.umath import clip as _clip  # np.clip's ufunc, without its wrappers

from ikeabot.robot.youbot import ALL_JOINTS, ARM_JOINTS, BASE_JOINTS, YoubotDims, youbot_urdf

TCP_FRAME = "tcp_link"

#: Index slices into q.
BASE_SLICE = slice(0, 3)
ARM_SLICE = slice(3, 8)
FINGER_SLICE = slice(8, 10)


@dataclass(frozen=True, eq=False)
class YoubotModel:
    """The immutable kinematic model (treat ``model`` as read-only)."""

    model: pin.Model
    urdf: str
    dims: YoubotDims
    #: The joint limits as arrays (pinocchio builds a new array at every attribute read).
    _lower: np.ndarray = field(init=False, repr=False)
    _upper: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        for name, v in (
            ("_lower", self.model.lowerPositionLimit),
            ("_upper", self.model.upperPositionLimit),
        ):
            a = np.array(v, float)
            a.setflags(write=False)
            object.__setattr__(self, name, a)

    @staticmethod
    def build(dims: YoubotDims | None = None) -> YoubotModel:
        dims = dims or YoubotDims()
        urdf = youbot_urdf(dims)
        model = pin.buildModelFromXML(urdf)
        names = tuple(model.names[i] for i in range(1, model.njoints))
        if names != ALL_JOINTS:
            raise ValueError(f"unexpected joint order {names}")
        return YoubotModel(model=model, urdf=urdf, dims=dims)

    def new_data(self) -> pin.Data:
        return self.model.createData()

    def scratch_data(self) -> pin.Data:
        """One ``pin.Data`` of this model for computations that fill it from q before every
        read (the IK): making one costs as much as a few of its iterations."""
        data = self.__dict__.get("_scratch")
        if data is None:
            data = self.model.createData()
            object.__setattr__(self, "_scratch", data)
        return data

    def frame_id(self, name: str) -> int:
        ids = self.__dict__.setdefault("_frame_ids", {})
        fid = ids.get(name)
        if fid is None:
            fid = self.model.getFrameId(name)
            if fid >= self.model.nframes:
                raise KeyError(name)
            ids[name] = fid
        return fid

    @property
    def nq(self) -> int:
        return self.model.nq

    @property
    def lower(self) -> np.ndarray:
        return self.model.lowerPositionLimit.copy()

    @property
    def upper(self) -> np.ndarray:
        return self.model.upperPositionLimit.copy()

    def clip(self, q: np.ndarray) -> np.ndarray:
        """Clip to the joint limits (arm and fingers; the base limits are just large)."""
        return _clip(q, self._lower, self._upper)

    def neutral(self, base: tuple[float, float, float] = (0.0, 0.0, 0.0)) -> np.ndarray:
        q = np.zeros(self.nq)
        q[BASE_SLICE] = base
        q[ARM_SLICE] = self.dims.candle
        return q


def finger_mean(q: Sequence[float] | np.ndarray) -> float:
    """The mean of the two finger joints in q (as ``np.mean``, bit for bit: numpy's sum
    starts from 0.0, so two -0.0 fingers give 0.0), without numpy's overhead."""
    return (0.0 + float(q[FINGER_SLICE.start]) + float(q[FINGER_SLICE.start + 1])) / 2.0


def joint_index(name: str) -> int:
    """Index of a joint in q."""
    return ALL_JOINTS.index(name)


def frame_pose(
    ym: YoubotModel, data: pin.Data, q: np.ndarray, frame: str | int = TCP_FRAME
) -> np.ndarray:
    """World pose (4x4) of a frame; runs forward kinematics for q."""
    fid = frame if isinstance(frame, int) else ym.frame_id(frame)
    pin.forwardKinematics(ym.model, data, q)
    return pin.updateFramePlacement(ym.model, data, fid).homogeneous.copy()


def all_frame_poses(ym: YoubotModel, data: pin.Data, q: np.ndarray) -> dict[str, np.ndarray]:
    """World pose of every body frame (link) for q."""
    pin.framesForwardKinematics(ym.model, data, q)
    out: dict[str, np.ndarray] = {}
    for i, f in enumerate(ym.model.frames):
        if f.type == pin.FrameType.BODY:
            out[f.name] = data.oMf[i].homogeneous.copy()
    return out


def frame_jacobian(
    ym: YoubotModel, data: pin.Data, q: np.ndarray, frame: str | int = TCP_FRAME
) -> np.ndarray:
    """6 x nv Jacobian of a frame, LOCAL_WORLD_ALIGNED (linear rows first)."""
    fid = frame if isinstance(frame, int) else ym.frame_id(frame)
    return pin.computeFrameJacobian(ym.model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)


__all__ = [
    "ARM_JOINTS",
    "ARM_SLICE",
    "BASE_JOINTS",
    "BASE_SLICE",
    "FINGER_SLICE",
    "TCP_FRAME",
    "YoubotModel",
    "all_frame_poses",
    "finger_mean",
    "frame_jacobian",
    "frame_pose",
    "joint_index",
]
