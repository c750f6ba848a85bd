"""The flip's approach: a move that ends short of its grasp is planned again from where the
robot stopped; past what the pads tolerate it fails naming the robot, the part and the miss."""

from __future__ import annotations

import numpy as np
import pytest

from ikeabot.kinematics.ik import IkTarget
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills.base import Phase, SkillFailure, TcpMove, Wait
from ikeabot.sim.skills.flip import GRASP_TOL, Reach, grasp_miss
from ikeabot.sim.world import World
from ikeabot.transforms import trans


def test_the_miss_is_measured_in_the_grasp_frame() -> None:
    goal = trans(1.0, 2.0, 0.3)
    goal[:3, :3] = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])
    at = trans(1.0, 2.0, 0.3) @ trans(0.0, 0.0, -0.01)  # 1 cm lower in the world
    assert grasp_miss(goal, at) == pytest.approx([0.01, 0.0, 0.0])


def _run(w: World, phase: Phase, seconds: float) -> None:
    phase.enter(w)
    t = 0.0
    while t < seconds:
        if phase.update(w, t):
            return
        w.step()
        t += w.dt
    raise AssertionError("the phase did not end")


def _goal(r) -> np.ndarray:
    T = r.tcp_pose()
    return T @ trans(0.0, 0.0, 0.05)  # 5 cm ahead along the approach


def test_a_move_that_ends_short_is_planned_again_from_where_the_robot_stopped() -> None:
    with World() as w:
        w.add_floor()
        r = add_robot(w, "r0", (0.0, 0.0, 0.0))
        w.step(20)
        goal = _goal(r)
        moves: list[str] = []

        def move(G: np.ndarray) -> Phase:
            if not moves:  # the first attempt gets nowhere (as if the base were blocked)
                moves.append("stalled")
                return Wait(0.1)
            moves.append("tcp")
            return TcpMove(r, IkTarget(G[:3, 3], G[:3, 2], G[:3, 0]), whole_body=True)

        reach = Reach(r, lambda w: goal, move, "leg")
        _run(w, reach, 30.0)
        assert moves == ["stalled", "tcp"]
        miss = grasp_miss(goal, r.tcp_pose())
        assert np.all(np.abs(miss) <= np.asarray(GRASP_TOL))


def test_a_grasp_never_reached_fails_with_the_miss() -> None:
    with World() as w:
        w.add_floor()
        r = add_robot(w, "r0", (0.0, 0.0, 0.0))
        w.step(20)
        goal = _goal(r)
        reach = Reach(r, lambda w: goal, lambda G: Wait(0.1), "leg", tries=2)
        with pytest.raises(
            SkillFailure, match=r"r0 cannot reach its grasp on leg: after 2 approaches"
        ):
            _run(w, reach, 30.0)
