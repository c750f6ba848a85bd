"""A heavy panel the cell slides along the platform is one robot's step in the recipe
(`ikeabot.blueprint.sliding`, `team_carry.slide_action`): decided from the build
orientation's geometry, the same the executor's slide uses (`carry_stage.slide_direction`)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.blueprint.robots import DEFAULT_ROBOTS
from ikeabot.blueprint.sliding import slid_types

ROOT = Path(__file__).resolve().parents[3]
BOOKSHELF = ROOT / "examples" / "kits" / "bookshelf" / "bookshelf.yaml"
CREW = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}


@pytest.fixture(scope="module")
def bookshelf():
    from ikeabot.demo.blueprint import make_blueprint
    from ikeabot.demo.cell import cell_work_frame
    from ikeabot.kit import load_kit

    kit = load_kit(BOOKSHELF)
    return (
        make_blueprint(kit, DEFAULT_ROBOTS),
        make_blueprint(kit, DEFAULT_ROBOTS, work=cell_work_frame),
    )


def test_the_bookshelf_shelves_are_slid_and_the_side_panel_carried(bookshelf) -> None:
    team, slid = bookshelf
    assert team.slid == frozenset() and "slide_place" not in team.kinds.values()
    assert slid.slid == {"shelf"}
    assert slid.carried == team.carried  # still too heavy to pick up: never lifted alone
    slides = [a for a in slid.model.actions if slid.kinds[a.name] == "slide_place"]
    carries = [a for a in slid.model.actions if slid.kinds[a.name] == "carry_place"]
    assert len(slides) == 3 and all(a.name.startswith("slide_shelf_on_") for a in slides)
    assert [a.name for a in carries] == ["carry_side_panel_on_shelf"]
    for a in slides:
        (robot,) = (p for p in a.params if p.type == "Robot")
        assert robot.count is None  # one robot
        assert ("robot.arm.holding", "None") in [(c.left, c.right) for c in a.pre]
        assert not any(c.left.startswith("robot[") for c in a.pre)
    # the text checks, and the planner's recipe slides each shelf with one robot
    assert "slide_shelf_on_side_panel" in slid.abpl_text


def test_the_recipe_slides_with_one_robot(bookshelf) -> None:
    from ikeabot.demo.run import solve_blueprint

    _team, bp = bookshelf
    sol = solve_blueprint(bp, "blueprint.abpl")
    slides = [s for s in sol.steps if bp.kinds.get(s.action) == "slide_place"]
    assert len(slides) == 3
    assert all("where" not in s.text() for s in slides)  # no robot[0], robot[1] team


def test_the_blueprint_agrees_with_the_cell_on_what_slides(bookshelf) -> None:
    """Every carried part is slid in the recipe exactly when the cell's layout slides it."""
    from ikeabot.demo.carry_stage import slide_direction
    from ikeabot.demo.cell import plan_layout

    _team, bp = bookshelf
    layout = plan_layout(bp, CREW | {"assembler_2": "AssemblyRobot"})
    for part in bp.carried:
        final = layout.root_pose @ bp.parts[part][1]
        d = slide_direction(bp, part, layout.models[part], final, layout.root_pose)
        assert (d is not None) == (bp.parts[part][0] in bp.slid), part


def test_lying_flat_nothing_is_slid(bookshelf) -> None:
    """Laid with the side panel flat (its joined face up), the shelves would stand on their
    ends, their dowels vertical: they are lowered, two robots carry them."""
    team, _slid = bookshelf
    heavy = {team.parts[p][0] for p in team.carried}
    assert slid_types(team.assembly, heavy, np.eye(4)) == frozenset()


def test_no_heavy_types_nothing_is_slid(bookshelf) -> None:
    team, _slid = bookshelf
    from ikeabot.demo.cell import cell_work_frame

    assert slid_types(team.assembly, (), cell_work_frame(team)) == frozenset()


@pytest.mark.slow
def test_the_executor_slides_a_one_robot_step_and_refuses_a_carry_with_one(bookshelf) -> None:
    """A `slide_place` step names one robot: the executor's builder gives that robot the
    `SlidePlace` and it pushes the shelf home; a one-robot step on the part two robots carry
    across its face (the second side panel) is a bug in the recipe (EXIT_BUG), not a carry."""
    from ikeabot.demo.carry_skill import slide_place
    from ikeabot.demo.cell import build_cell, plan_layout
    from ikeabot.demo.executor import SimExecutor
    from ikeabot.dispatch import StepRun
    from ikeabot.problems import EXIT_BUG, BackendError
    from ikeabot.sim.skills import run_skills
    from ikeabot.sim.skills.slide import SlidePlace
    from ikeabot.sim.world import World

    _team, bp = bookshelf
    action = next(a.name for a in bp.model.actions if bp.kinds[a.name] == "slide_place")
    layout = plan_layout(bp, CREW | {"assembler_2": "AssemblyRobot"})

    def run(part: str) -> StepRun:
        args = {"robot": "assembler_2", "shelf": part}
        return StepRun(0, None, action, ("assembler_2",), args, frozenset(), frozenset())

    with World() as w:
        cell = build_cell(w, bp, layout, 0)
        w.step(10)
        ex = SimExecutor(cell)
        with pytest.raises(BackendError) as err:
            slide_place(ex, run("side_panel[1]"))
        assert err.value.problem.exit_code == EXIT_BUG
        assert "does not slide `side_panel[1]`" in err.value.problem.message
        skill = slide_place(ex, run("shelf[0]"))
        assert isinstance(skill, SlidePlace) and skill.robot is cell.robots["assembler_2"]
        (res,) = run_skills(w, [skill], max_time=120.0)
        assert res.ok, res.message
        T = np.linalg.inv(w.part_pose(cell.root)) @ w.part_pose("shelf[0]")
        assert np.linalg.norm(T[:3, 3] - bp.parts["shelf[0]"][1][:3, 3]) <= 0.005
