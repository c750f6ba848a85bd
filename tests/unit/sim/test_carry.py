"""Two robots carry a 0.95 kg panel (more than one youBot arm's 0.5 kg payload) from a stand
onto four holes at once: each arm holds about half its weight, read off its grasp; the panel
ends on its holes within the capture tolerance and a few millimetres of its blueprint pose."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ikeabot.blueprint.lift import ARM_PAYLOAD
from ikeabot.sim.bodies import box_shape
from ikeabot.sim.joins import HolePair, JoinState, pair_errors
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import run_skills
from ikeabot.sim.skills.carry import CarryPlace, edge_grasps
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, trans

PANEL = (0.3255, 0.3255, 0.025)  # the stool's lower top: 0.651 x 0.651 x 0.05 m
MASS = 0.95
#: The base: a 0.551 m square plate with four 0.2 m posts at its corners (an upper table
#: with its legs up), the posts' tops 0.43 m above the floor.
PLATE = (0.2755, 0.2755, 0.025)
BASE = (
    box_shape(PLATE, PLATE),
    *(box_shape((0.025, 0.025, 0.1), (x, y, 0.15)) for x in (0.026, 0.525) for y in (0.026, 0.525)),
)
#: The panel's four underside holes onto the base's four top-face holes.
PAIRS = tuple(
    HolePair((0.076 + dx, 0.076 + dy, 0.0), (0.026 + dx, 0.026 + dy, 0.25), (0.0, 0.0, -1.0))
    for dx in (0.0, 0.499)
    for dy in (0.0, 0.499)
)
TARGET = trans(-0.05, -0.05, 0.25)  # the panel's frame in the base's (the blueprint pose)


def _cell(w: World):
    w.add_floor()
    w.add_static_box("platform", (0.0, 0.0, 0.09), (0.25, 0.25, 0.09))
    w.add_part(PartSpec("base", "root", trans(-0.2755, -0.2755, 0.18), PLATE, 0.7, shapes=BASE))
    w.add_static_box("stand", (1.8, 0.0, 0.22), (0.2, 0.2, 0.22))
    w.add_part(PartSpec("panel", "panel", trans(1.8 - 0.3255, -0.3255, 0.4405), PANEL, MASS))
    return (
        add_robot(w, "r0", (1.8, -1.35, math.pi / 2)),
        add_robot(w, "r1", (1.8, 1.35, -math.pi / 2)),
    )


def test_the_grasps_are_at_the_edges_across_the_travel() -> None:
    T = trans(1.8 - 0.3255, -0.3255, 0.44)
    a, b = sorted(
        edge_grasps(T, PANEL, PANEL, np.array([-1.0, 0.0, 0.0])), key=lambda g: g.point[1]
    )
    assert np.allclose(a.point, [1.8, -0.2995, 0.465]) and np.allclose(a.approach, [0, 1, 0])
    assert np.allclose(b.point, [1.8, 0.2995, 0.465]) and np.allclose(b.approach, [0, -1, 0])


@pytest.mark.slow
def test_two_robots_carry_a_heavy_panel_onto_four_holes() -> None:
    with World() as w:
        r0, r1 = _cell(w)
        w.step(20)
        carry = CarryPlace((r0, r1), "panel", "base", TARGET, PAIRS, seat=True)
        (res,) = run_skills(w, [carry], max_time=150.0)
        assert res.ok, res.message
        # each arm took about half the weight, within its payload
        assert len(carry.loads) == 2
        for kg in carry.loads:
            assert 0.4 * MASS <= kg <= 0.6 * MASS and kg <= ARM_PAYLOAD * 1.05
        assert sum(carry.loads) == pytest.approx(MASS, rel=0.05)
        state = w.threads["panel"]
        assert isinstance(state, JoinState) and state.fastened
        assert r0.holding is None and r1.holding is None
        w.step(60)  # a second after letting go
        errors = pair_errors(w, "panel", "base", PAIRS)
        assert max(e[0] for e in errors) <= 0.003 and max(e[1] for e in errors) <= 0.004
        T = np.linalg.inv(w.part_pose("base")) @ w.part_pose("panel")
        assert np.linalg.norm(T[:3, 3] - TARGET[:3, 3]) <= 0.005
        assert math.degrees(angle_between(T[:3, :3], TARGET[:3, :3])) <= 3.0
        print(f"carry: {res.duration:.1f} s simulated, loads {carry.loads}")


@pytest.mark.slow
def test_a_share_over_the_payload_stops_the_carry_before_it_drives() -> None:
    """Arms of 0.4 kg payload: half of 0.95 kg is more; the carry stops once lifted."""
    with World() as w:
        r0, r1 = _cell(w)
        w.step(20)
        carry = CarryPlace((r0, r1), "panel", "base", TARGET, PAIRS, payload=0.4)
        (res,) = run_skills(w, [carry], max_time=60.0)
        assert not res.ok and "more than the youBot arm's 0.4 kg payload" in res.message
        assert [p.name for p in res.phases][-1] == "share_load"
        assert "panel" not in w.threads


#: A standing panel: a shelf's 0.6 x 0.3 m back board, 18 mm thick, standing on two dowel
#: holes in its lower edge, onto a 0.6 x 0.24 m bottom board lying on a platform.
BOARD = (0.3, 0.12, 0.009)  # the bottom board
BACK = (0.3, 0.009, 0.15)
BACK_MASS = 0.146
BACK_PAIRS = tuple(
    HolePair((x, 0.009, 0.0), (x, 0.009, 0.018), (0.0, 0.0, -1.0)) for x in (0.1, 0.5)
)
BACK_TARGET = trans(0.0, 0.0, 0.018)
#: Where it waits: 0.35 m out along its face's normal, 1 cm up, between two low walls
#: (6 cm high, 1 mm clear of its faces).
BACK_START = trans(0.0, -0.35, 0.01) @ trans(0.0, -0.12, 0.18) @ BACK_TARGET


def _standing_cell(w: World):
    w.add_floor()
    w.add_static_box("platform", (0.3, 0.0, 0.09), (0.31, 0.08, 0.09))
    board = box_shape(BOARD, BOARD)
    w.add_part(
        PartSpec(
            "bottom",
            "root",
            trans(0.0, -0.12, 0.18),
            BOARD,
            0.12,
            (0.3, 0.12, 0.009),
            shapes=(board,),
        )
    )
    c = BACK_START @ np.array([0.3, 0.009, 0.0, 1.0])
    top = float(c[2])
    w.add_static_box("stand", (c[0], c[1], top / 2), (0.2, 0.009, top / 2))
    for k, side in enumerate((-1.0, 1.0)):
        w.add_static_box(f"wall_{k}", (c[0], c[1] + side * 0.02, top + 0.03), (0.2, 0.01, 0.03))
    w.add_part(PartSpec("back", "panel", BACK_START, BACK, BACK_MASS, (0.3, 0.009, 0.15)))
    return (
        add_robot(w, "r0", (-0.6, -0.9, 0.0)),
        add_robot(w, "r1", (1.2, -0.9, math.pi)),
    )


def test_a_standing_panel_is_taken_by_its_upright_edges() -> None:
    """Standing, its thin axis across the travel: the grasps are on its two upright side
    edges at its centre's height, approaching along its width, the roll vertical."""
    T = BACK_START
    a, b = sorted(
        edge_grasps(T, BACK, (0.3, 0.009, 0.15), np.array([0.0, 1.0, 0.0])),
        key=lambda g: g.point[0],
    )
    c = (T @ np.array([0.3, 0.009, 0.15, 1.0]))[:3]
    assert np.allclose(a.point, c - [0.3 - 0.02, 0, 0]) and np.allclose(a.approach, [1, 0, 0])
    assert np.allclose(b.point, c + [0.3 - 0.02, 0, 0]) and np.allclose(b.approach, [-1, 0, 0])
    assert np.allclose(np.abs(a.roll), [0, 0, 1])
    from ikeabot.sim.skills.base import SkillFailure

    with pytest.raises(SkillFailure, match="along its width"):
        edge_grasps(T, BACK, (0.3, 0.009, 0.15), np.array([1.0, 0.0, 0.0]))


@pytest.mark.slow
def test_two_robots_carry_a_standing_panel_onto_its_dowels() -> None:
    """The back board stands as it ends up through the carry: each robot holds one upright
    edge (the wrist torques measured), the dowels seated at the blueprint pose."""
    with World() as w:
        r0, r1 = _standing_cell(w)
        w.step(20)
        carry = CarryPlace(
            (r0, r1), "back", "bottom", BACK_TARGET, BACK_PAIRS, seat=True, lift=0.08
        )  # lifted clear of the walls before it travels across them
        (res,) = run_skills(w, [carry], max_time=150.0)
        assert res.ok, res.message
        assert sum(carry.loads) == pytest.approx(BACK_MASS, rel=0.1)
        # the wrist motors' torques are read while the shares are: the two grasps close a
        # chain through the board, and neither wrist sits at its 2 N m effort (one hand alone
        # level needs 1.76 N m; docs/robots.md)
        assert len(carry.wrist_torques) == 2
        assert max(abs(t) for t in carry.wrist_torques) < 1.9
        state = w.threads["back"]
        assert isinstance(state, JoinState) and state.fastened
        w.step(60)
        errors = pair_errors(w, "back", "bottom", BACK_PAIRS)
        assert max(e[0] for e in errors) <= 0.003 and max(e[1] for e in errors) <= 0.004
        T = np.linalg.inv(w.part_pose("bottom")) @ w.part_pose("back")
        assert np.linalg.norm(T[:3, 3] - BACK_TARGET[:3, 3]) <= 0.005
        assert math.degrees(angle_between(T[:3, :3], BACK_TARGET[:3, :3])) <= 3.0
        print(
            f"standing carry: {res.duration:.1f} s, loads {carry.loads}, "
            f"wrist {carry.wrist_torques}"
        )
