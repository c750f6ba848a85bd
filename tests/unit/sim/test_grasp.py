"""The grasps as values: a panel's edge grasp levelled and refused when the edge leans; a
bar's top-down and side grasps and the targets on the way in."""

from __future__ import annotations

import numpy as np
import pytest

from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.skills.base import SkillFailure
from ikeabot.sim.skills.grasp import (
    DOWN,
    SIDE_HIGH,
    SIDE_PRE,
    UP,
    EdgeGrasp,
    SideGrasp,
    TopDownGrasp,
)
from ikeabot.transforms import rot4, trans


def _standing_panel(lean: float) -> np.ndarray:
    """A panel's pose: its frame turned 90 degrees about z, then leaning `lean` rad about x."""
    return trans(1.0, 2.0, 0.3) @ rot4((1.0, 0.0, 0.0), lean) @ rot4((0.0, 0.0, 1.0), np.pi / 2)


def test_an_edge_grasp_comes_in_level_along_the_panel_and_depth_inside_its_edge() -> None:
    T = _standing_panel(5e-4)
    g = EdgeGrasp.of(T, np.array([0.1, 0.0, 0.05]), np.array([1.0, 0.0, 0.0]), depth=0.02)
    assert g.approach[2] == 0.0 and np.linalg.norm(g.approach) == pytest.approx(1.0)
    assert g.approach == pytest.approx([0.0, 1.0, 0.0], abs=1e-6)
    edge = (T @ np.array([0.1, 0.0, 0.05, 1.0]))[:3]
    assert g.point == pytest.approx(edge + g.approach * 0.02)
    assert g.roll == pytest.approx(UP)
    back, up = g.target(back=0.08), g.target(up=0.12)
    assert back.position == pytest.approx(g.point - g.approach * 0.08)
    assert up.position == pytest.approx(g.point + UP * 0.12)
    assert back.approach is g.approach and up.roll is g.roll
    assert back.roll_weight == 0.3  # IkTarget's default; a team carry weighs the roll fully
    assert EdgeGrasp(g.point, g.approach, UP, roll_weight=1.0).target().roll_weight == 1.0


def test_an_edge_that_leans_is_refused_only_where_it_must_stand_upright() -> None:
    T = _standing_panel(0.01)  # inward (part x) turned onto world y, leaning 10 mrad out of level
    edge, inward = np.zeros(3), np.array([1.0, 0.0, 0.0])
    with pytest.raises(SkillFailure, match="pick_up: panel's edge is not upright"):
        EdgeGrasp.of(T, edge, inward, upright="pick_up: panel")
    assert EdgeGrasp.of(T, edge, inward).approach[2] == 0.0  # a hand-off takes it as it is
    # standing upright within 1 mrad: taken along the panel's plane as it stands
    a = EdgeGrasp.of(_standing_panel(5e-4), edge, inward, upright="pick_up: panel").approach
    assert a == pytest.approx([0.0, np.cos(5e-4), np.sin(5e-4)], abs=1e-12)


def test_a_bar_lying_is_taken_from_above_across_its_axis() -> None:
    bar = BarGeometry()
    T = trans(0.5, -0.2, bar.width / 2) @ rot4((0.0, 0.0, 1.0), 0.3)
    g = TopDownGrasp.of(T, bar, 0.12)
    assert g.point == pytest.approx(bar.point(T, 0.12))
    assert g.along == pytest.approx([np.cos(0.3), np.sin(0.3), 0.0])
    assert g.top == pytest.approx(g.point[2] + bar.width / 2)
    assert g.pre.position[2] == pytest.approx(g.top + 0.08)
    assert g.lift.position[2] == pytest.approx(g.top + 0.15)
    assert g.at.position[2] == pytest.approx(g.point[2] + 0.008)
    assert all(t.approach is DOWN for t in (g.pre, g.at, g.lift))


def test_a_side_grasp_swings_in_above_its_start_and_comes_in_level() -> None:
    p, a, roll = np.array([1.0, 0.0, 0.24]), np.array([0.0, 1.0, 0.0]), UP
    g = SideGrasp(p, a, roll)
    assert g.pre.position == pytest.approx(p - a * SIDE_PRE)
    assert g.high.position == pytest.approx(p - a * SIDE_PRE + UP * SIDE_HIGH)
    assert g.at.position is p and g.at.approach is a


@pytest.mark.parametrize("as_is", [False, True])
def test_a_grasp_held_as_is_stops_pulling_the_part_to_where_it_was_made(as_is: bool) -> None:
    """A grasp whose constraint target is 5 deg off the part's pose in the hand turns the
    part until they agree; `hold_as_is` moves the target onto the part's present pose (and
    `T_tcp_part` with it), so the part stays where it is in the hand."""
    from ikeabot.sim.robot import GraspInfo, add_robot
    from ikeabot.sim.world import PartSpec, World
    from ikeabot.transforms import inv

    with World() as w:
        w.add_floor()
        r = add_robot(w, "r", (0.0, 0.0, 0.0))
        w.step(30)
        T_tcp = r.tcp_pose()
        w.add_part(PartSpec("peg", "peg", T_tcp @ trans(0.0, 0.0, 0.03), (0.1, 0.01, 0.01), 0.02))
        body = w.part_body("peg")
        for link in r.finger_links:
            w.set_collision(r.body, body, False, link_a=link)
        rel = inv(T_tcp) @ w.body_com_pose(body) @ rot4((1.0, 0.0, 0.0), np.radians(5.0))
        cid = w.create_fixed("grasp", (r.body, r.tcp_link), (body, -1), rel, 300.0, "r", "peg")
        r.grasp = GraspInfo("peg", cid, inv(T_tcp) @ w.part_pose("peg"))
        before = inv(r.tcp_pose()) @ w.part_pose("peg")
        if as_is:
            r.hold_as_is()
            assert r.grasp.cid == cid
            assert r.grasp.T_tcp_part == pytest.approx(before, abs=1e-9)
        w.step(30)
        after = inv(r.tcp_pose()) @ w.part_pose("peg")
        turned = np.degrees(
            np.arccos(np.clip((np.trace(inv(before)[:3, :3] @ after[:3, :3]) - 1) / 2, -1, 1))
        )
        assert turned == (pytest.approx(0.0, abs=0.2) if as_is else pytest.approx(5.0, abs=0.5))
