from __future__ import annotations

import numpy as np

from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import inv, rot4, trans


def test_a_fixed_joint_far_from_the_parents_centre_holds_under_load() -> None:
    """Four legs fixed at the corners of a 0.9 m top carry it standing: the joints hold the
    legs where they were made (a pivot at the top's centre let them creep ~2 mm/s)."""
    with World() as w:
        w.add_floor()
        top_pose = trans(0.0, 0.0, 0.39) @ rot4((1, 0, 0), np.pi)
        w.add_part(PartSpec("top", "root", top_pose, (0.45, 0.25, 0.02), 0.8))
        rel = {}
        for i, (x, y) in enumerate(((0.01, 0.01), (0.85, 0.01), (0.01, 0.45), (0.85, 0.45))):
            leg_in_top = trans(x, y, 0.04)
            T = top_pose @ leg_in_top
            w.add_part(PartSpec(f"leg{i}", "bar", T, (0.02, 0.02, 0.175), 0.03))
            a, b = w.parts["top"], w.parts[f"leg{i}"]
            w.set_collision(a.body, b.body, False)
            com_rel = inv(w.body_com_pose(a.body)) @ w.body_com_pose(b.body)
            w.create_fixed("attached", (a.body, -1), (b.body, -1), com_rel, 500.0, "top", f"leg{i}")
            rel[f"leg{i}"] = leg_in_top
        w.step(int(4.0 / w.dt))
        for leg, goal in rel.items():
            T = inv(w.part_pose("top")) @ w.part_pose(leg)
            assert np.linalg.norm(T[:3, 3] - goal[:3, 3]) < 0.001, leg
