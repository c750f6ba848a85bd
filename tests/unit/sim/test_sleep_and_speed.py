"""Sleeping bodies wake when something moves them; the speed-ups keep the arithmetic."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ikeabot.sim.robot import MOTOR_GAINS, add_robot, motor_gains
from ikeabot.sim.world import (
    BASELINE_STEPPING,
    DEFAULT_STEPPING,
    DEMO_STEPPING,
    FAST_STEPPING,
    PartSpec,
    World,
)
from ikeabot.transforms import quat_to_rot, rot_axis, rot_to_quat, trans


def _world(sleep: bool) -> World:
    w = World(sleep=sleep)
    w.add_floor()
    return w


@pytest.mark.parametrize("sleep", [False, True])
def test_a_part_held_still_falls_when_its_constraint_goes(sleep: bool) -> None:
    """Held in the air long enough to fall asleep, a part falls once it is let go."""
    with _world(sleep) as w:
        w.add_part(PartSpec("bar", "bar", trans(0.0, 0.0, 0.5), (0.1, 0.02, 0.02), 0.1))
        body = w.part_body("bar")
        z0 = w.part_pose("bar")[2, 3]
        cid = w.create_point("pin", body, np.zeros(3), w.body_com_pose(body)[:3, 3], 50.0)
        w.step(int(3.0 / w.dt))  # past Bullet's 2 s deactivation time
        assert abs(w.part_pose("bar")[2, 3] - z0) < 0.01
        w.remove(cid)
        w.step(int(0.5 / w.dt))
        assert w.part_pose("bar")[2, 3] < z0 - 0.3


@pytest.mark.parametrize("sleep", [False, True])
def test_a_robot_at_rest_follows_a_new_command(sleep: bool) -> None:
    with _world(sleep) as w:
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        w.step(int(3.0 / w.dt))  # at rest long enough to sleep
        q = r.q()
        goal = q.copy()
        goal[0] += 0.2
        goal[4] += 0.3
        r.command(goal)
        w.step(int(3.0 / w.dt))
        assert abs(r.q()[0] - goal[0]) < 0.01
        assert abs(r.q()[4] - goal[4]) < 0.02


def test_the_default_stepping_lets_bodies_sleep_and_the_baseline_does_not() -> None:
    assert DEFAULT_STEPPING.sleep and not BASELINE_STEPPING.sleep
    assert DEFAULT_STEPPING.control_period == pytest.approx(1.0 / 60.0)


def test_motor_gains_remove_the_same_error_per_second_at_any_physics_step() -> None:
    assert motor_gains(1.0 / 240.0) == list(MOTOR_GAINS)
    for g, g2 in zip(MOTOR_GAINS, motor_gains(1.0 / 120.0), strict=True):
        assert (1 - g2) == pytest.approx((1 - g) ** 2)


def test_plain_rotations_match_scipy() -> None:
    rng = np.random.default_rng(3)
    for i in range(300):
        R = Rotation.random(random_state=i)
        q = Rotation.from_matrix(R.as_matrix()).as_quat()  # scipy's sign for the matrix
        np.testing.assert_allclose(rot_to_quat(R.as_matrix()), q, atol=1e-12)
        np.testing.assert_allclose(quat_to_rot(q * 2.5), R.as_matrix(), atol=1e-12)
        axis, angle = rng.normal(size=3), rng.uniform(-2 * math.pi, 2 * math.pi)
        ref = Rotation.from_rotvec(axis / np.linalg.norm(axis) * angle).as_matrix()
        np.testing.assert_allclose(rot_axis(axis, angle), ref, atol=1e-12)
    # a matrix off orthonormal: scipy's nearest rotation
    M = Rotation.random(random_state=7).as_matrix() + 1e-4
    np.testing.assert_allclose(rot_to_quat(M), Rotation.from_matrix(M).as_quat(), atol=1e-12)
    with pytest.raises(ValueError):
        rot_axis((0.0, 0.0, 0.0), 1.0)


def test_a_robot_tracks_a_move_at_the_fast_step_as_at_the_baseline() -> None:
    """The fast stepping's coarser physics step with its scaled motor gains lags a joint move as
    the 240 Hz baseline does (measured: 0.0011 m or rad from it; unscaled gains 0.0054)."""
    lags = []
    for stepping in (BASELINE_STEPPING, FAST_STEPPING):
        with World.with_stepping(stepping) as w:
            w.add_floor()
            r = add_robot(w, "r", (0.0, 0.0, 0.0))
            w.step(int(0.5 / w.dt))
            q0 = r.q()
            lag = []
            for k in range(1, 61):  # a 1 s ramp of the base and two arm joints
                q = q0.copy()
                q[0] += 0.3 * k / 60
                q[3] += 0.5 * k / 60
                q[5] -= 0.4 * k / 60
                r.command(q)
                w.step(int(round((1.0 / 60) / w.dt)))
                lag.append((r.q() - q)[[0, 3, 5]])
            lags.append(np.array(lag))
    base, default = lags
    assert np.max(np.abs(base)) > 0.002  # the motors do lag the ramp
    np.testing.assert_allclose(default, base, atol=0.0025)


@pytest.mark.parametrize(("kind", "fine"), [("fit", True), ("hinge", True), ("grasp", False)])
def test_the_world_steps_finer_while_a_press_fit_seats_or_a_flip_turns(
    kind: str, fine: bool
) -> None:
    """The fast stepping is 120 Hz, 240 Hz while a fit constraint (the press fit's slip reads
    its force every substep) or a flip's hinge exists, the same control period; the motor
    gains follow. Other constraints (a grasp) keep the coarse step."""
    with World.with_stepping(FAST_STEPPING) as w:
        w.add_floor()
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        w.add_part(PartSpec("peg", "peg", trans(1.0, 0.0, 0.3), (0.02, 0.02, 0.05), 0.1))
        body = w.part_body("peg")
        w.step(3)
        assert w.timestep == pytest.approx(1 / 120) and r.gains == motor_gains(1 / 120)
        assert w.substep_counts == {"coarse": 6, "fine": 0}
        cid = w.create_point(kind, body, np.zeros(3), w.body_com_pose(body)[:3, 3], 50.0)
        w.step(3)
        if not fine:
            assert w.timestep == pytest.approx(1 / 120) and r.gains == motor_gains(1 / 120)
            assert w.substep_counts == {"coarse": 12, "fine": 0}
            return
        assert w.timestep == pytest.approx(1 / 240) and r.gains == list(MOTOR_GAINS)
        assert w.substep_counts == {"coarse": 6, "fine": 12}
        w.remove(cid)
        w.step(2)
        assert w.timestep == pytest.approx(1 / 120) and r.gains == motor_gains(1 / 120)
        assert w.substep_counts == {"coarse": 10, "fine": 12}
        assert w.time == pytest.approx(8 / 60) and w.dt == pytest.approx(1 / 60)


def _run_phase(w: World, ph) -> float:
    """Run a phase to its end; the simulated seconds it took."""
    ph.enter(w)
    t = 0.0
    while True:
        w.step(1)
        t += w.dt
        if ph.update(w, t):
            return t


def test_a_tcp_move_whose_goal_the_arm_cannot_meet_exactly_does_not_wait_out_its_settle() -> None:
    """A 6-D goal (position, approach, roll) for the 5-joint arm is a least-squares
    compromise; once the TCP is within `pos_tol` of where the end configuration puts it, the
    move is done (it used to wait its whole `settle` for a tolerance no waiting could meet)."""
    from ikeabot.kinematics.ik import IkTarget
    from ikeabot.sim.skills.base import TcpMove

    with _world(True) as w:
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        w.step(30)
        model = r.model.model
        q_mid = r.q_cmd.copy()
        q_mid[3:8] = 0.5 * (model.lowerPositionLimit[3:8] + model.upperPositionLimit[3:8]) + 0.3
        T = r.fk(q_mid)

        def move(tilt: float) -> TcpMove:
            a = T[:3, 2] + tilt * (T[:3, 0] + T[:3, 1])
            target = IkTarget(
                T[:3, 3], a / np.linalg.norm(a), T[:3, 0], roll_symmetric=False, roll_weight=1.0
            )
            return TcpMove(r, target, speed=0.05, pos_tol=0.001)

        _run_phase(w, move(0.0))  # a goal the arm meets exactly
        ph = move(0.02)  # the approach tilted out of the arm's plane: met only in part
        took = _run_phase(w, ph)
        assert ph.reach_err > 0.002  # the case exists: the best configuration misses by mm
        assert took < ph.T + 0.5 * ph.settle
        assert np.linalg.norm(r.tcp_pose()[:3, 3] - ph.p_end) < ph.pos_tol


@pytest.mark.parametrize("kind", ["fit", "hinge"])
def test_a_constraint_keeps_its_force_limit_when_the_step_changes(kind: str) -> None:
    """pybullet keeps a constraint's force limit as an impulse per physics step (force x the
    step when it was set): the world sets every limit again when it changes its step, so a
    7 N pin made at 1/120 s still cannot hold a 1 kg part (9.81 N) at 1/240 s (unset, it
    held 14 N and the part stayed put)."""
    with World.with_stepping(FAST_STEPPING) as w:
        w.add_part(PartSpec("box", "box", trans(0.0, 0.0, 1.0), (0.05, 0.05, 0.05), 1.0))
        box = w.part_body("box")
        w.add_part(PartSpec("peg", "peg", trans(1.0, 0.0, 1.0), (0.02, 0.02, 0.05), 0.1))
        peg = w.part_body("peg")
        w.create_point("pin", box, np.zeros(3), w.body_com_pose(box)[:3, 3], 7.0)
        w.create_point("hold", peg, np.zeros(3), w.body_com_pose(peg)[:3, 3], 50.0)
        w.step(2)
        assert w.timestep == pytest.approx(1 / 120)
        z0, v0 = w.part_pose("box")[2, 3], -w.part_velocity("box")[0][2]
        w.create_point(kind, peg, np.zeros(3), w.body_com_pose(peg)[:3, 3], 50.0)
        w.step(30)  # 0.5 s at the fine step
        assert w.timestep == pytest.approx(1 / 240)
        # falling at (9.81 - 7) m/s^2 for 0.5 s more (unset: held, 0 m)
        assert z0 - w.part_pose("box")[2, 3] == pytest.approx(
            v0 * 0.5 + 2.81 * 0.5**2 / 2, abs=0.02
        )


def test_the_demo_steps_with_the_demo_stepping_a_world_built_by_hand_with_the_default() -> None:
    from pathlib import Path

    from ikeabot.demo.run import DemoOptions

    assert DEMO_STEPPING is DEFAULT_STEPPING
    assert DemoOptions(kit=Path("kit.yaml"), out=Path("out")).stepping is DEMO_STEPPING
    assert World.timestep == DEFAULT_STEPPING.timestep  # the unit tests' scenes: 240 Hz


def test_the_joints_read_once_per_physics_step_follow_every_substep() -> None:
    """`SimRobot.q` reads pybullet once per physics step: a hook between two substeps of
    one control period sees the joints move, and what it reads equals pybullet's own."""
    import pybullet as pb

    with _world(True) as w:
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        goal = r.q()
        goal[0] += 0.3
        r.command(goal)
        seen = []

        def hook(dt: float) -> bool:
            fresh = [s[0] for s in pb.getJointStates(r.body, r.joints, physicsClientId=w.client)]
            seen.append((r.q().tolist(), fresh, r.base_pose()[0]))
            return True

        w.substep_hooks.append(hook)
        w.step(3)
    assert len(seen) == 3 * w.substeps
    assert all(q == fresh and x == fresh[0] for q, fresh, x in seen)
    assert seen[-1][0][0] > seen[1][0][0] > seen[0][0][0]


def test_the_finger_mean_is_numpys_mean_bit_for_bit() -> None:
    from ikeabot.kinematics.model import finger_mean

    rng = np.random.default_rng(0)
    cases = [np.zeros(10), -np.zeros(10)] + [rng.normal(size=10) for _ in range(200)]
    for q in cases:
        want = float(np.mean(q[8:10]))
        got = finger_mean(q)
        assert got == want and math.copysign(1.0, got) == math.copysign(1.0, want)
