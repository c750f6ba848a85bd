"""Idle robots out of the way (ikeabot/demo/aside.py): a robot at rest that stands in a
running drive's way (its coarse path, or its straight final approach, where the drive
waits for it) is found in the way and gets a spot aside that is off that drive, free of obstacles and of other robots."""

from __future__ import annotations

import math

from ikeabot.demo.aside import CLEARANCE, Drive, aside_spot, blocking, drives
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import Navigate
from ikeabot.sim.world import World


def _started(w: World, nav: Navigate, seconds: float = 1.0) -> None:
    nav.start(w)
    for _ in range(int(seconds / w.dt)):
        nav.tick(w)
        for r in w.robots.values():
            r.apply()
        w.step(1)


def test_a_robot_at_rest_in_a_final_approach_is_in_its_way_and_gets_a_spot_off_it() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        b = add_robot(w, "b", (2.0, 1.5, 0.0))  # off the way
        c = add_robot(w, "c", (4.0, 0.0, math.pi))  # at rest at a's goal
        w.step(2)
        nav = Navigate(a, (3.6, 0.0, 0.0))
        _started(w, nav)
        ways = drives({7: nav})
        assert [d.robot for d in ways] == ["a"] and ways[0].handle == 7
        # c stands in its final approach: the drive waits at planning; its poses are that
        # approach, from the stand-off to the goal
        assert nav.phase.blocked.startswith("c in the way")
        xs = [q[0] for q in ways[0].poses]
        assert min(xs) < 3.5 and max(xs) == 3.6
        assert blocking(w, c, tuple(c.base_pose()), ways) == ways
        # standing there, it is still in the way: the final approach is not planned round
        assert blocking(w, c, tuple(c.base_pose()), ways, final_only=True) == ways
        assert blocking(w, b, tuple(b.base_pose()), ways) == []
        spot = aside_spot(w, c, ways, taken=[tuple(b.base_pose())])
        assert spot is not None
        assert not blocking(w, c, spot, ways, 2 * CLEARANCE)
        assert math.dist(spot[:2], b.base_pose()[:2]) > 0.7  # not onto b either
        assert math.dist(spot[:2], c.base_pose()[:2]) < 2.6  # the nearest ring that is free


def test_a_robot_that_does_not_drive_has_no_way_to_keep_clear() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = Navigate(a, (0.0, 0.0, 0.0))
        assert drives({1: nav}) == []  # not started: no phase runs
        assert blocking(w, a, (0.0, 0.0, 0.0), [Drive(1, "a", ((0.0, 0.0, 0.0),))]) == []


def test_a_planned_drive_keeps_its_coarse_path_ahead() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        w.step(2)
        nav = Navigate(a, (3.0, 0.0, 0.0))
        _started(w, nav, 1.5)
        (way,) = drives({1: nav})
        xs = [q[0] for q in way.poses]
        here = float(a.base_pose()[0])
        assert min(xs) >= here - 0.05 and max(xs) == 3.0  # the rest of it, not behind
        assert max(abs(q[1]) for q in way.poses) < 0.05
        b = add_robot(w, "b", (2.0, 0.0, math.pi / 2))  # comes onto the path, ahead
        assert blocking(w, b, tuple(b.base_pose()), [way]) == [way]
        # a robot already standing there mid-path is planned round: only the final
        # approach sends a standing robot aside
        assert blocking(w, b, tuple(b.base_pose()), [way], final_only=True) == []


def test_a_robot_beside_where_a_drive_leaves_from_is_not_in_its_way() -> None:
    # after a hand-off the giver stands beside the taker, which drives off with the part:
    # sent aside then, the giver drove into it (a fault trial, breakdown=assembler_2@104)
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        b = add_robot(w, "b", (0.0, 0.4, 0.0))  # 4 cm beside a
        w.step(2)
        nav = Navigate(a, (3.0, 0.0, 0.0))
        _started(w, nav, 0.2)
        (way,) = drives({1: nav})
        assert min(q[0] for q in way.poses) < 0.3  # the drive starts beside b
        assert blocking(w, b, tuple(b.base_pose()), [way]) == []
        assert blocking(w, b, tuple(b.base_pose()), [way], margin=0.1) == []
        # further along the same way it would be in it
        assert blocking(w, b, (2.0, 0.0, 0.0), [way]) == [way]
