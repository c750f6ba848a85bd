"""The one mapping from the simulated world to ABPL fluents, on a real pybullet cell."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the Lack kit is not here")


@pytest.fixture(scope="module")
def cell_and_model():
    from abpl.api import check_text
    from ikeabot.demo import make_blueprint
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.dispatch.plan import robots_of
    from ikeabot.kit import load_kit
    from ikeabot.sim.world import World

    bp = make_blueprint(load_kit(KIT), ("deliverer", "assembler", "assembler_2"))
    model = check_text(bp.abpl_text, "bp.abpl").model
    layout = plan_layout(bp, {r: i.type.name for r, i in robots_of(model).items()})
    world = World()
    cell = build_cell(world, bp, layout, 0)
    world.step(10)
    yield cell, model
    world.close()


def test_a_fresh_cell_reads_as_the_initial_state(cell_and_model) -> None:
    from abpl.interp.state import State
    from ikeabot.monitor import differences, world_state

    cell, model = cell_and_model
    seen = world_state(cell, model)
    init = State.initial(model).values
    assert differences(init, seen) == []
    kinds = {prop for _, prop in seen}
    assert {"holding", "held", "attached_to", "fastened", "upside_down", "tool_docked"} <= kinds
    assert seen[(cell.root, "upside_down")] is True


def test_a_lost_grip_is_named_by_the_watch(cell_and_model) -> None:
    """A grasp constraint gone while the fingers stay closed: a slip, seen after 0.5 s."""
    from ikeabot.monitor import Watch, differences, world_state

    cell, model = cell_and_model
    w = cell.world
    r = cell.robots["deliverer"]
    part = next(p for p in cell.blueprint.spots.values())
    watch = Watch({"deliverer": r})
    r.grasp = type("G", (), {"part": part, "cid": -1})()  # as if it held the part
    assert watch.check(w, {}) == []
    seen = world_state(cell, model)
    assert seen[("deliverer.arm", "holding")] == part and seen[(part, "held")] is True
    assert differences({("deliverer.arm", "holding"): None}, seen) == [
        f"deliverer.arm.holding is {part}, expected None"
    ]
    r.grasp = None  # the grasp goes; the fingers are not opened
    out = []
    for _ in range(int(0.6 / w.dt)):
        w.step()
        out += watch.check(w, {})
    assert [(d.kind, d.robot, d.part) for d in out] == [("grip", "deliverer", part)]


def test_a_base_part_left_on_its_side_still_reads_as_upside_down(cell_and_model) -> None:
    """A flip that fails half-way can leave the top on its side: that is not turned over
    (the re-plan must not find the goal met and stop with the table on its side)."""
    import numpy as np
    import pybullet as pb
    from scipy.spatial.transform import Rotation

    from ikeabot.monitor.mapping import observe
    from ikeabot.transforms import rot4

    cell, _ = cell_and_model
    w, body = cell.world, cell.world.part_body(cell.root)
    pos, orn = pb.getBasePositionAndOrientation(body, physicsClientId=w.client)
    key = [(cell.root, "upside_down")]
    try:
        for angle, expected in ((90, True), (180 - 40, True), (180 - 10, False), (180, False)):
            R = rot4([1.0, 0.0, 0.0], np.radians(angle))[:3, :3]
            turned = (Rotation.from_matrix(R) * Rotation.from_quat(orn)).as_quat()
            pb.resetBasePositionAndOrientation(body, pos, turned, physicsClientId=w.client)
            assert observe(cell, key)[key[0]] is expected, angle
    finally:
        pb.resetBasePositionAndOrientation(body, pos, orn, physicsClientId=w.client)
