"""A retried flip goes on from the turn the body's attitude shows (`resume_at`): after
turn 1 went through and turn 2 failed, the retry makes turn 2 again, not turn 1 with the
body already turned."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from ikeabot.sim.skills.flip import FlipGrasp, QuarterTurn, resume_at, turned


def _turns() -> tuple[QuarterTurn, ...]:
    g = (FlipGrasp("top", np.eye(4)), FlipGrasp("top", np.eye(4)))
    # about the body's -y (turn 1, hinge along x = 0) then again about -y (turn 2)
    t1 = QuarterTurn(np.array([0.0, 0.5, 0.0]), np.array([0.0, 0.0, 0.0]), g)
    t2 = QuarterTurn(np.array([-0.05, 0.5, 0.3]), np.array([-0.05, 0.0, 0.3]), g)
    return (t1, t2)


def test_the_flip_resumes_at_the_turn_the_attitude_shows() -> None:
    R0 = Rotation.from_euler("z", 30, degrees=True).as_matrix()
    turns = _turns()
    att = turned(R0, turns)
    assert len(att) == 3
    # two quarter turns about the body's y: upside down
    assert np.allclose(att[2], R0 @ Rotation.from_euler("y", -180, degrees=True).as_matrix())
    assert resume_at(R0, R0, turns) == 0
    assert resume_at(att[1], R0, turns) == 1
    assert resume_at(att[2], R0, turns) == 2  # nothing left to turn
    # a body that settled 12 degrees past turn 1, or fell back 20 degrees, is still at turn 2
    wobble = Rotation.from_euler("y", -12, degrees=True).as_matrix()
    assert resume_at(att[1] @ wobble, R0, turns) == 1
    back = Rotation.from_euler("y", 20, degrees=True).as_matrix()
    assert resume_at(att[1] @ back, R0, turns) == 1
    # one that fell back most of the way lies nearest the start: turn 1 again
    most = Rotation.from_euler("y", math.degrees(1.2), degrees=True).as_matrix()
    assert resume_at(att[1] @ most, R0, turns) == 0


def test_the_second_turn_grasps_the_parts_the_world_has_on_the_hinge_edge() -> None:
    """Interchangeable legs: the recipe may screw another leg into a hinge-edge hole than
    the blueprint names there; turn 2 grasps the leg that is in it (before, the fingers
    closed on that leg and said they held nothing: "without holding upper_leg[2]")."""
    import pybullet as pb

    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.demo.run import DEFAULT_ROBOTS
    from ikeabot.kit import load_kit
    from ikeabot.sim.thread import ThreadState
    from ikeabot.sim.world import World
    from ikeabot.transforms import pose_to_pq, trans

    kit = Path(__file__).resolve().parents[3] / "examples" / "kits" / "lack" / "lack.yaml"
    bp = make_blueprint(load_kit(kit), DEFAULT_ROBOTS)
    types = {r.name: r.type for r in bp.robots}
    with World() as w:
        cell = build_cell(w, bp, plan_layout(bp, types))
        near = cell.near_hinge()
        far = [p for p in bp.spots.values() if p not in near]
        # swap one near leg with a far one: each goes into the other's hole
        swap = {near[0]: far[0], far[0]: near[0]}
        T_root = w.part_pose(cell.root)
        for spot, named in bp.spots.items():
            part = swap.get(named, named)
            target = cell.target_in_root(spot)
            pt = w.parts[part]
            pos, quat = pose_to_pq(T_root @ target @ trans(*pt.center_in_part))
            pb.resetBasePositionAndOrientation(pt.body, pos, quat, physicsClientId=w.client)
            w.threads[part] = ThreadState.engage(w, part, cell.root, target, cell.bars[part])
        crew = sorted(r for r, t in types.items() if t == "AssemblyRobot")[:2]
        flip = SimExecutor(cell).flip(crew)
        held = sorted(g.part for g in flip.turns[1].grasps)
        assert held == sorted([far[0], near[1]])
