"""Kits written as an outsider would (tests/unit/demo/kits/, sessions 9 and 10), none of them seen by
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
- `octagon_leg_table` (session 10): apron-less, a KinBody top framed at the centre of its
  underside (the legs hang below, as drawn standing), four octagonal OBJ legs framed at
  their foot with the hole at their far end going down, holes listed clockwise.
- `dowel_leg_bench` (session 10): a seat framed at a corner on four 16-sided round OBJ legs
  on dowels, the legs listed before the seat, numeric diameters (round legs placed at the
  quarters: placed 22.5 deg round, the press-fit's grasp missed one).
- `inch_stool` (session 10): OBJ meshes in inches scaled by their KinBodies (0.0254), the
  positions converted to metres, legs framed at their top end running down -z.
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
BUILT = (
    "four_dowel_bookshelf",
    "thick_leg_table",
    "legs_first_table",
    "octagon_leg_table",
    "dowel_leg_bench",
    "inch_stool",
)
#: Kits that should build but do not yet: the reason (the report of session 9, helper unseen).
NOT_YET = {
    "hex_stool": "exit 4: a press-fitted bar is placed only at the turns that leave it the "
    "same, now from its section's symmetry (ikeabot/sim/turns.py symmetric_turns: a hexagonal "
    "leg every 60 deg), and leg[0] is placed (1.1 deg); for leg[1] the base pose of every one "
    "of the six approaches overlaps the platform at the place reach, the base stops short and "
    "the bar ends 35 mm from the hole (6 re-plans)",
}
#: Kits that built in earlier sessions and fail on this machine (session 10, with session 9's
#: code too): not strict, since the outcome follows the machine's floating point.
SHOVED = {
    "low_table": "exit 4 here since session 10 (also on 044ec90, which built it in session 9 "
    "at 247.9 s): the deliverer driving to the hand-off pushes the assembler as it screws "
    "front_leg[2] (robot contact 105.9-108.5 s), the screw finds no IK solution and the top "
    "ends 685 mm off, so front_leg[3]'s place fails 9 times in a row; drives that brake for "
    "a robot standing in their path (docs/dispatcher.md, branch stool4) are the fix to try",
}
#: Kits the cell refuses before simulation that a different build could do: the reason.
REFUSED_NOT_YET = {
    "wall_shelf": "exit 3, part `back`: every way the shelf may lie refuses the back board: "
    "joined face up (the shelf on its front edge) the back would go on lying flat; lying flat "
    "or on an end (its rear edge level) the back goes onto its holes sideways, and on an end "
    "its screw rings would be 0.52 m up; the cell places parts from above only",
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
    [*BUILT, *NOT_YET, *SHOVED],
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


def test_the_session_10_blueprints_are_the_furniture_drawn() -> None:
    """The octagonal legs stand under the top, foot down; the bench is built on its seat
    though its legs come first; the inch stool's parts are in metres, its legs hung from the
    seat's underside at the converted positions."""
    table, _ = _blueprint("octagon_leg_table")
    assert table.root == "top" and len(table.joins) == 4
    for leg in (p for p in table.parts if p != table.root):
        assert _axis_in_root(table, leg, (0, 0, 1)) == pytest.approx([0, 0, 1], abs=1e-6)
        assert table.parts[leg][1][2, 3] == pytest.approx(-0.42, abs=1e-3)
    bench, _ = _blueprint("dowel_leg_bench")
    assert bench.root == "seat" and len(bench.joins) == 4
    stool, _ = _blueprint("inch_stool")
    lo, hi = stool.part_type("seat").bounds()
    assert hi - lo == pytest.approx([0.3556, 0.3556, 0.0254], abs=1e-4)
    corners = sorted(
        (round(float(T[0, 3]), 4), round(float(T[1, 3]), 4), round(float(T[2, 3]), 4))
        for p, (_, T) in stool.parts.items()
        if p != stool.root
    )
    assert corners == [(x, y, 0.0) for x in (-0.127, 0.127) for y in (-0.127, 0.127)]


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        *BUILT,
        *(
            pytest.param(k, marks=pytest.mark.xfail(reason=r, strict=True, raises=AssertionError))
            for k, r in NOT_YET.items()
        ),
        *(
            pytest.param(k, marks=pytest.mark.xfail(reason=r, strict=False, raises=AssertionError))
            for k, r in SHOVED.items()
        ),
    ],
)
def test_an_unseen_kit_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    built_report(KITS / kit / f"{kit}.yaml", tmp_path)
