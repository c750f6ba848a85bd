"""A short simulation: one robot picks a leg up off the floor through contact and a grasp."""

from __future__ import annotations

import numpy as np

from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import PickUp, run_skills
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import trans


def test_pick_up_leg_lifts_it_upright() -> None:
    with World() as w:
        w.add_floor()
        w.add_part(PartSpec("leg0", "Leg", trans(1.2, -1.6, 0.0), (0.2, 0.025, 0.025), 0.045))
        r = add_robot(w, "r0", (0.5, -1.2, np.pi / 2))
        assert r.holding is None
        (res,) = run_skills(w, [PickUp(r, "leg0")], max_time=60.0)
        assert res.ok, res.message
        assert r.holding == "leg0"
        T = w.part_pose("leg0")
        assert T[2, 0] > 0.99  # leg axis upright
        assert T[2, 3] > 0.15  # off the floor
        assert 5.0 < res.duration < 60.0
        assert [ph.name for ph in res.phases][-1] == "carry"
        assert len(w.trace) >= 10 * res.duration * 0.99


def test_grasp_needs_both_fingers_in_contact() -> None:
    with World() as w:
        w.add_floor()
        w.add_part(PartSpec("leg0", "Leg", trans(1.2, -1.6, 0.0), (0.2, 0.025, 0.025), 0.045))
        r = add_robot(w, "r0", (0.0, 0.0, 0.0))
        w.step(5)
        assert not r.try_grasp("leg0")
        assert r.holding is None and not any(a.kind == "grasp" for a in w.attachments.values())


def test_frame_capture_and_pinocchio_agreement_in_world() -> None:
    with World() as w:
        w.add_floor()
        r = add_robot(w, "r0", (0.3, 0.2, 0.4))
        w.step(10)
        img = w.capture_frame()
        assert img.shape == (240, 320, 3) and img.dtype == np.uint8
        assert np.linalg.norm(r.fk(r.q())[:3, 3] - r.tcp_pose()[:3, 3]) < 1e-6


def test_two_robot_flip_rights_the_assembled_table() -> None:
    from ikeabot.sim.scenario import run_lack_scenario

    with World() as w:
        rep = run_lack_scenario(w, preassembled=True)
        assert [r.skill for r in rep.results] == ["flip"]
        assert rep.results[0].ok, rep.results[0].message
        assert rep.upright
        for pos_err, rot_err in rep.pose_errors.values():
            assert pos_err < 0.005 and rot_err < 3.0
        assert not any(a.kind in ("hinge", "grasp") for a in w.attachments.values())
