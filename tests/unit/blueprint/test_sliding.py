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
