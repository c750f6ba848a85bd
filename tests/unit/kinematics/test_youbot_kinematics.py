"""Pinocchio and pybullet agree on our youBot; IK converges (arm and whole body)."""

from __future__ import annotations

import numpy as np
import pybullet as p
import pytest

from ikeabot.kinematics import (
    ARM_SLICE,
    IkOptions,
    IkTarget,
    YoubotModel,
    all_frame_poses,
    frame_jacobian,
    frame_pose,
    solve_ik,
    whole_body_ik,
)
from ikeabot.robot import ALL_JOINTS, youbot_urdf


@pytest.fixture(scope="module")
def ym() -> YoubotModel:
    return YoubotModel.build()


def test_urdf_every_link_has_inertial() -> None:
    text = youbot_urdf()
    assert text.count("<link ") == text.count("<inertial>")


def test_pinocchio_matches_pybullet_link_frames(ym: YoubotModel, tmp_path) -> None:
    path = tmp_path / "youbot.urdf"
    path.write_text(ym.urdf)
    cid = p.connect(p.DIRECT)
    try:
        body = p.loadURDF(
            str(path), useFixedBase=True, flags=p.URDF_USE_INERTIA_FROM_FILE, physicsClientId=cid
        )
        jmap, lmap = {}, {}
        for j in range(p.getNumJoints(body, physicsClientId=cid)):
            info = p.getJointInfo(body, j, physicsClientId=cid)
            jmap[info[1].decode()] = j
            lmap[info[12].decode()] = j
        rng = np.random.default_rng(0)
        data = ym.new_data()
        for _ in range(10):
            q = rng.uniform(ym.lower, ym.upper)
            q[:3] = rng.uniform(-2, 2, 3)
            for i, name in enumerate(ALL_JOINTS):
                p.resetJointState(body, jmap[name], float(q[i]), physicsClientId=cid)
            poses = all_frame_poses(ym, data, q)
            for link, li in lmap.items():
                st = p.getLinkState(body, li, computeForwardKinematics=True, physicsClientId=cid)
                R = np.reshape(p.getMatrixFromQuaternion(st[5]), (3, 3))
                assert np.linalg.norm(np.asarray(st[4]) - poses[link][:3, 3]) < 1e-6, link
                assert np.abs(R - poses[link][:3, :3]).max() < 1e-6, link
    finally:
        p.disconnect(cid)


def test_jacobian_matches_finite_differences(ym: YoubotModel) -> None:
    data = ym.new_data()
    q = ym.neutral((0.3, -0.2, 0.5))
    q[ARM_SLICE] += 0.3
    J = frame_jacobian(ym, data, q)
    eps = 1e-6
    for k in range(8):
        dq = np.zeros(ym.nq)
        dq[k] = eps
        d = (frame_pose(ym, data, q + dq)[:3, 3] - frame_pose(ym, data, q - dq)[:3, 3]) / (2 * eps)
        assert np.allclose(d, J[:3, k], atol=1e-6)


@pytest.mark.parametrize(
    ("pos", "approach"),
    [
        ((0.40, 0.0, 0.035), (0, 0, -1)),
        ((0.45, 0.1, 0.05), (0, 0, -1)),
        ((0.50, 0.0, 0.40), (1, 0, 0)),
        ((0.55, 0.0, 0.30), (1, 0, 0)),
        ((0.45, 0.0, 0.3), (1, 0, -1)),
    ],
)
def test_ik_position_and_approach_converges(ym: YoubotModel, pos, approach) -> None:
    q0 = ym.neutral()
    q0[3] -= np.arctan2(pos[1], pos[0] - 0.167)
    tgt = IkTarget(np.array(pos, float), np.array(approach, float))
    res = solve_ik(ym, q0, tgt, IkOptions(max_iter=300))
    assert res.converged, (res.position_error, res.axis_error)
    T = frame_pose(ym, ym.new_data(), res.q)
    a = np.array(approach, float) / np.linalg.norm(approach)
    assert np.linalg.norm(T[:3, 3] - pos) < 1e-3
    assert np.dot(T[:3, 2], a) > np.cos(np.radians(0.5))
    assert np.all(res.q >= ym.lower - 1e-9) and np.all(res.q <= ym.upper + 1e-9)


def test_whole_body_ik_moves_base_out_of_arm_reach(ym: YoubotModel) -> None:
    q0 = ym.neutral()
    tgt = IkTarget(np.array([1.5, 0.7, 0.3]), np.array([1.0, 0.0, 0.0]))
    arm_only = solve_ik(ym, q0, tgt)
    assert not arm_only.converged
    res = whole_body_ik(ym, q0, tgt)
    assert res.converged, (res.position_error, res.axis_error)
    assert np.hypot(res.q[0], res.q[1]) > 0.5
