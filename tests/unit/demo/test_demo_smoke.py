"""A short run of the demo's chain: preplanner blueprint, dispatcher agents, skills in pybullet.

Two recipe steps (a pick-up and a hand-off) run through the agents and the simulation
executor; the full demo is far too slow for the test suite (bench/bench_demo.py runs it).
"""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"
LACK = ROOT / "examples" / "abpl" / "lack_assembly.abpl"

pytestmark = pytest.mark.skipif(not KIT.is_file(), reason="the shared Lack kit is not here")


def _setup(tmp_path: Path):
    from abpl.api import check_file
    from abpl.diagnostics import DiagnosticSink
    from abpl.lift.reading import read_recipe
    from ikeabot.demo import make_blueprint
    from ikeabot.dispatch import DispatchPlan
    from ikeabot.kit import load_kit

    bp = make_blueprint(load_kit(KIT), ("deliverer", "assembler"))
    model = check_file(LACK).model
    steps = read_recipe(
        "step pick_up(deliverer, leg[0]);\nstep hand_off(deliverer, assembler, leg[0]);\n",
        "<t>",
        DiagnosticSink(),
    )
    return bp, DispatchPlan.build(model, steps)


def test_blueprint_gives_the_hole_targets(tmp_path: Path) -> None:
    import numpy as np

    from ikeabot.demo import make_blueprint
    from ikeabot.kit import load_kit

    bp = make_blueprint(load_kit(KIT), ("deliverer", "assembler"))
    assert bp.root == "table_top" and len(bp.spots) == 4
    assert bp.team_action == "flip_table" and bp.kinds["flip_table"] == "team"
    assert not list(tmp_path.iterdir())  # nothing written: files are outputs only
    T = bp.target("table_top.hole[1]")
    # legs stand perpendicular on the top, hole end in the hole (0.525, 0.026) of the top
    assert np.allclose(T[:3, 0], [0, 0, 1]) and np.allclose(T[:3, 3], [0.5, 0.001, 0.05])
    assert "import assembly;" in bp.abpl_text


def test_pick_up_and_hand_off_through_the_agents(tmp_path: Path) -> None:
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.demo.executor import SimExecutor, observe
    from ikeabot.dispatch import Crew
    from ikeabot.sim.world import World

    bp, plan = _setup(tmp_path)
    layout = plan_layout(bp, {r: i.type.name for r, i in plan.robots.items()})
    with World() as world:
        cell = build_cell(world, bp, layout)
        world.step(10)
        ex = SimExecutor(cell)
        crew = Crew(plan, ex)
        while not crew.over and world.time < 90.0:
            crew.tick(world.time)
            ex.tick()
            world.step()
        b = crew.observer
        assert b.finished and b.aborted is None, b.aborted
        assert [e.action for e in b.events] == ["pick_up", "hand_off"]
        assert all(e.ok for e in b.events) and not b.mismatches
        assert cell.robots["assembler"].holding == "leg[0]"
        assert cell.robots["deliverer"].holding is None
        seen = observe(
            cell,
            [
                ("assembler.arm", "holding"),
                ("leg[0]", "held"),
                ("leg[0].end", "attached_to"),
                ("table_top", "upside_down"),
            ],
        )
        assert seen == {
            ("assembler.arm", "holding"): "leg[0]",
            ("leg[0]", "held"): True,
            ("leg[0].end", "attached_to"): None,
            ("table_top", "upside_down"): True,
        }
        pick, hand = b.events
        assert 5.0 < pick.end - pick.start < 60.0 and 1.0 < hand.end - hand.start < 30.0
        assert hand.start >= pick.end  # the hand-off waited for the pick-up
        assert len(world.trace) >= 10 * world.time * 0.9  # >= 10 Hz of simulated time
