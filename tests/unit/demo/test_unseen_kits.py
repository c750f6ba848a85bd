"""Kits written as an outsider would (tests/unit/demo/kits/, session 9), none of them seen by
the code before: the preplanner, the blueprint, the recipe and the capability check on every
one (fast), and `ikeabot demo` end to end on those that build (slow).

- `hex_stool`: a round seat and three hexagonal, tapered legs, all binary STL; block-style
  YAML, numeric hole diameters, `center` before `file`, a `press_fit` beech dowel.
- `low_table`: a 0.70 x 0.55 m top on four 38 mm legs in two bags (`front_leg`, `back_leg`:
  congruent, merged), legs framed at their centre, holes listed before `file`, `6.0e-3`.
- `four_dowel_bookshelf`: a shelf board dowelled into an upright side's face by four dowels.
- `thick_leg_table`: 50 mm square legs (the gripper takes 52 mm), an STL in millimetres
  scaled by its KinBody, hanger bolts (a screw by name), frames at the parts' centres.
- `legs_first_table`: a night stand whose kit lists its four legs before its top (built on
  the top: `ikeabot.preplan.base`), legs screwed by their far end.
- `wall_shelf`: a back board screwed to a shelf's rear edge by level screws through it.
- `wide_leg_table`: 60 mm legs, beyond the gripper: refused before simulation, exit 3.
- `splayed_stool`: a KinBody cylinder seat on three OBJ legs splayed 10 degrees (its holes
  drilled off vertical, read as opening on the seat's underside, `blueprint/upright.py`):
  the hand-off and the place hold a bar square to its face; refused, exit 3, naming the leg
  and the tilt (let through, the run stops at the first hand-off: no IK solution).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from demo_runs import built_report

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import check_buildable
from ikeabot.demo.cell import cell_work_frame, plan_layout
from ikeabot.demo.run import DEFAULT_ROBOTS, solve_blueprint
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

KITS = Path(__file__).resolve().parent / "kits"
ROBOT_TYPES = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}

#: Kits that pass the capability check and build end to end.
BUILT = ("low_table", "four_dowel_bookshelf", "thick_leg_table", "legs_first_table")
#: Kits that should build but do not yet: the reason (the report of session 9, helper unseen).
NOT_YET = {
    "hex_stool": "exit 4: a press-fitted bar is now placed only at the quarter turns that leave "
    "it the same (ikeabot/sim/turns.py; a hexagonal leg: 0 and 180 deg), and for leg[0] neither "
    "is reachable from the place's stance (`place: bar end 53 mm from the hole`, 3 re-plans); "
    "before, a leg placed a quarter turn round ended 89.9 deg off its blueprint spin",
}
#: Kits the cell refuses before simulation that a different build could do: the reason.
REFUSED_NOT_YET = {
    "wall_shelf": "exit 3, part `back`: the shelf, joined on its rear edge, is laid on its back "
    "(ikeabot/demo/orientation.py), so the back board would go on lying flat; built as drawn "
    "(the shelf flat, the back standing behind it) its screws are level rings 9 mm up",
}
#: Kits the robots truly cannot build: the part and the limit the refusal names.
BEYOND = {
    "wide_leg_table": ("leg[0]", "60 mm across at its thinnest, wider than the youBot gripper"),
    "splayed_stool": ("leg[0]", "drilled 10.0 deg off the normal of the face it opens on"),
}


def _blueprint(kit: str):
    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), DEFAULT_ROBOTS, work=cell_work_frame)
    return bp, solve_blueprint(bp).steps


def _check(bp, steps) -> None:
    check_buildable(bp, steps, cell_work_frame(bp))
    plan_layout(bp, {r: ROBOT_TYPES.get(r, "AssemblyRobot") for r in DEFAULT_ROBOTS})


def _axis_in_root(bp, part: str, local: tuple[float, float, float]) -> np.ndarray:
    return bp.parts[part][1][:3, :3] @ np.asarray(local, float)


@pytest.mark.parametrize(
    "kit",
    [*BUILT, *NOT_YET],
)
def test_an_unseen_kit_is_planned_and_within_the_robots(kit: str) -> None:
    bp, steps = _blueprint(kit)
    assert steps
    kit_parts = load_kit(KITS / kit / f"{kit}.yaml").instances()
    assert len(bp.parts) == len(kit_parts)
    assert {j.b_part for j in bp.joins} | {bp.root} == set(bp.parts)
    _check(bp, steps)


@pytest.mark.parametrize(
    "kit",
    [
        pytest.param(k, marks=pytest.mark.xfail(reason=r, strict=True))
        for k, r in REFUSED_NOT_YET.items()
    ],
)
def test_an_unseen_kit_a_different_build_could_do_passes_the_check(kit: str) -> None:
    bp, steps = _blueprint(kit)
    _check(bp, steps)


@pytest.mark.parametrize(("kit", "part", "says"), [(k, *v) for k, v in BEYOND.items()])
def test_an_unseen_kit_beyond_the_robots_is_refused_naming_part_and_limit(
    kit: str, part: str, says: str
) -> None:
    bp, steps = _blueprint(kit)
    with pytest.raises(BackendError) as err:
        _check(bp, steps)
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    text = err.value.render()
    assert f"part `{part}`" in text and says in text


def test_the_blueprints_are_the_furniture_drawn() -> None:
    """Stool legs hang below the seat, the table's two bags are one class of four legs, the
    shelf board stands out level from the upright's face 0.25 m up."""
    stool, _ = _blueprint("hex_stool")
    for leg in ("leg[0]", "leg[1]", "leg[2]"):
        assert _axis_in_root(stool, leg, (0, 0, 1)) == pytest.approx([0, 0, -1], abs=1e-6)
    table, _ = _blueprint("low_table")
    legs = [p for p in table.parts if p != table.root]
    assert len(legs) == 4 and {table.parts[p][0] for p in legs} == {"front_leg"}
    for leg in legs:  # centred legs, standing on the top face (built upside down)
        assert table.parts[leg][1][2, 3] == pytest.approx(0.025 + 0.1225, abs=1e-3)
    stand, _ = _blueprint("legs_first_table")
    assert stand.root == "top" and len(stand.joins) == 4
    shelf, _ = _blueprint("four_dowel_bookshelf")
    assert len(shelf.joins) == 4
    board = shelf.parts["board"][1]
    assert abs(float(board[:3, 2] @ [0, 0, 1])) == pytest.approx(1.0, abs=1e-6)
    assert board[2, 3] == pytest.approx(0.25, abs=1e-3)
    assert board[0, 3] == pytest.approx(0.009 + 0.18, abs=1e-3)


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        *BUILT,
        *(
            pytest.param(k, marks=pytest.mark.xfail(reason=r, strict=True, raises=AssertionError))
            for k, r in NOT_YET.items()
        ),
    ],
)
def test_an_unseen_kit_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    built_report(KITS / kit / f"{kit}.yaml", tmp_path)
