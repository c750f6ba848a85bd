"""The executor's aside rule (ikeabot/demo/aside.py `Asides`): a robot at rest that stands in
a running drive's final approach while its own drive to its waiting spot waits for the
driving robot (each waits for the other) is sent to a reachable spot off every claim, and
two robots sent aside get spots apart."""

from __future__ import annotations

import math

from ikeabot.demo.aside import SPOT_GAP, Asides, blocking, drives, held_up, in_claim, reachable
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import Navigate, SkillStatus
from ikeabot.sim.world import World


def _tick(w: World, skills, seconds: float) -> None:
    for _ in range(int(seconds / w.dt)):
        for sk in skills:
            if sk.status is SkillStatus.RUNNING:
                sk.tick(w)
        for r in w.robots.values():
            r.apply()
        w.step(1)


def _mutual_wait(w: World):
    """a drives to (3, 0) where b stands at rest; b's own drive home (behind a, where a
    stands in its final approach) waits for a: each waits for the other."""
    w.add_floor()
    a = add_robot(w, "a", (0.0, 0.0, 0.0))
    b = add_robot(w, "b", (3.0, 0.0, math.pi))
    w.step(2)
    drive = Navigate(a, (3.0, 0.0, 0.0))
    home = (-0.7, 0.0, math.pi)
    going = Navigate(b, home, tuck=True)
    drive.start(w)
    going.start(w)
    _tick(w, [drive, going], 1.5)
    return a, b, drive, home, going


def test_a_robot_at_rest_in_a_final_approach_whose_drive_home_waits_goes_aside() -> None:
    with World() as w:
        a, b, drive, home, going = _mutual_wait(w)
        assert drive.phase.blocked.startswith("b in the way")  # type: ignore[union-attr]
        assert held_up(going) and "a in the way" in going.phase.blocked  # type: ignore[union-attr]
        ways = drives({1: drive})
        # its waiting spot is off a's way: the rule that looked only there kept it waiting
        assert not blocking(w, b, home, ways)
        assert blocking(w, b, tuple(b.base_pose()), ways, final_only=True)
        asides = Asides()
        spot = asides.spot(w, "b", b, home, {1: drive}, {"b": going})
        assert math.dist(spot[:2], home[:2]) > 1.0 and math.dist(spot[:2], (3.0, 0.0)) < 2.6
        assert not in_claim(w, b, spot, ways) and reachable(w, b, spot)
        assert asides.kept["b"] == (spot, frozenset({"a"}))
        # it keeps that spot while a drives (looked at again, same answer)
        _tick(w, [drive, going], 0.6)
        assert asides.spot(w, "b", b, home, {1: drive}, {"b": going}) == spot
        # sent there, b leaves a's way and a drives on to its goal
        going.abort(w, "sent aside")
        b.hold_current()
        aside = Navigate(b, spot, tuck=True)
        aside.start(w)
        _tick(w, [drive, aside], 30.0)
        assert aside.status is SkillStatus.SUCCEEDED and drive.status is SkillStatus.SUCCEEDED, (
            aside.result,
            drive.result,
        )
        assert math.dist(a.base_pose()[:2], (3.0, 0.0)) < 0.05
        # a's drive is over: b goes back to its waiting spot
        assert asides.spot(w, "b", b, home, {}, {}) == home
        assert "b" not in asides.kept


def test_two_robots_sent_aside_get_spots_apart() -> None:
    with World() as w:
        w.add_floor()
        a = add_robot(w, "a", (0.0, 0.0, 0.0))
        b = add_robot(w, "b", (3.0, 0.0, math.pi))  # at rest at a's goal
        c = add_robot(w, "c", (3.0, 0.75, math.pi))  # at rest beside it, in its approach too
        w.step(2)
        drive = Navigate(a, (3.0, 0.4, 0.0))
        drive.start(w)
        _tick(w, [drive], 1.0)
        ways = drives({1: drive})
        assert blocking(w, b, tuple(b.base_pose()), ways, final_only=True)
        assert blocking(w, c, tuple(c.base_pose()), ways, final_only=True)
        asides = Asides()
        sb = asides.spot(w, "b", b, tuple(b.base_pose()), {1: drive}, {})
        sc = asides.spot(w, "c", c, tuple(c.base_pose()), {1: drive}, {})
        assert set(asides.kept) == {"b", "c"}
        assert math.dist(sb[:2], sc[:2]) >= SPOT_GAP
        for r, s in ((b, sb), (c, sc)):
            assert not in_claim(w, r, s, ways)
        asides.forget(["b"])  # b starts a step: no longer at rest
        assert set(asides.kept) == {"c"}
