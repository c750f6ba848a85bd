"""The blueprint's choice of the two-robot carry, from the parts' simulated masses.

A part one arm cannot lift (the stool's 0.95 kg lower top, over the youBot arm's 0.5 kg) is
carried by two robots (`carry_lower_top_on_upper_leg`, kind `carry_place`) and never picked
up alone; light parts are fetched and handed over as before; a part over two arms' payload
is refused before simulation with exit 3, naming the part and the limit. No simulation.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ikeabot.blueprint.lift import (
    ARM_PAYLOAD,
    choose_grasp,
    load_for,
    load_of,
    placed_axis,
    wrist_model,
)
from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import check_part
from ikeabot.demo.run import solve_blueprint
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
TEST_KITS = Path(__file__).resolve().parent / "kits"
CREW = ("deliverer", "assembler", "assembler_2")


def _stool(tmp_path: Path, half: float | None = None) -> Path:
    """The stool kit, its lower top's square face of half side `half` if given."""
    kit = tmp_path / "stool"
    shutil.copytree(KITS / "stool", kit)
    if half is not None:
        xml = kit / "lower_top.xml"
        text = xml.read_text(encoding="utf-8").replace("0.3255 0.3255", f"{half} {half}")
        xml.write_text(text, encoding="utf-8")
    return kit / "stool.yaml"


def test_a_part_over_one_arms_payload_gets_the_team_carry() -> None:
    kit = load_kit(KITS / "stool" / "stool.yaml")
    load = load_of(kit.part("lower_top"))
    assert load.mass > ARM_PAYLOAD and load.arms == 2 and load.per_arm() <= ARM_PAYLOAD
    bp = make_blueprint(kit, CREW)
    assert bp.carried == frozenset({"lower_top"})
    assert bp.kinds["carry_lower_top_on_upper_leg"] == "carry_place"
    carry = bp.model.action("carry_lower_top_on_upper_leg")
    assert [(p.name, p.type, p.count) for p in carry.params][0] == ("robot", "Robot", 2)
    pre = [c.text() for c in carry.pre]
    # set down onto legs already screwed, before anything is joined to it; dowels seated
    assert "upper_leg[0].end.fastened;" in pre
    assert "lower_top.lower_leg_hole[0].attached_to == None;" in pre
    assert "lower_top.fastened" in [a.target for a in carry.post]
    assert "object lower_top(LowerTop) {\n  heavy = True;" in bp.abpl_text
    # the planner's recipe carries it with two robots, and never picks it up alone
    sol = solve_blueprint(bp)
    steps = [s.text() for s in sol.steps]
    carried = [s for s in steps if s.startswith("step carry_lower_top_on_upper_leg(robot,")]
    assert len(carried) == 1 and "robot[0] = " in carried[0] and "robot[1] = " in carried[0]
    assert not [s for s in steps if "(deliverer, lower_top)" in s]
    # the lower legs go into it only after it is on the upper legs, and those are screwed
    at = steps.index(carried[0])
    assert all(steps.index(f"step screw(assembler, upper_leg[{k}]);") < at for k in range(4))
    assert not [s for s in steps[:at] if s.startswith("step place(") and "lower_leg" in s]
    assert check_part(bp, "lower_top").mass == pytest.approx(load.mass)


def test_light_parts_are_not_carried() -> None:
    """The stool's legs (23 g), every part of the Lack and the small bookend board are lifted
    by one arm: no carry action, and the library's carry_place never used."""
    stool = make_blueprint(load_kit(KITS / "stool" / "stool.yaml"), CREW)
    assert not {p for p in stool.carried if "leg" in p}
    lack = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW)
    bookend = make_blueprint(load_kit(TEST_KITS / "bookend" / "bookend.yaml"), CREW)
    for bp in (lack, bookend):
        assert bp.carried == frozenset()
        assert sorted(k for k in bp.kinds.values() if k == "carry_place") == ["carry_place"]
        assert "heavy = True" not in bp.abpl_text
    assert not [s for s in solve_blueprint(lack).steps if s.action == "carry_place"]


@pytest.mark.parametrize(
    ("kit", "part"),
    [
        (TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml", "back"),
        (KITS / "bench" / "bench.yaml", "leg_panel"),
        (KITS / "bookshelf" / "bookshelf.yaml", "shelf"),
    ],
)
def test_one_rule_a_standing_panel_beyond_one_wrist_is_carried_by_two(kit: Path, part: str):
    """A light panel standing on its holes, held by one arm at a side edge, is within the
    arm's payload but not its wrist once the hand's own torque is counted (the kinematic
    model's); shared by two arms at its edges it is within both. The blueprint's carry
    decision and the capability check are the same rule (`Load.fits`)."""
    kit_ = load_kit(kit)
    wrist = wrist_model()
    assert 1.7 < wrist.hand < wrist.effort and 0.15 < wrist.tcp < 0.25
    bp = make_blueprint(kit_, CREW)
    name = next(p for p in bp.carried if p.split("[")[0] == part)
    ptype = bp.part_type(name)
    up = placed_axis(ptype, [j.join.b.hole for j in bp.joins if j.b_part == name])
    assert up is not None and up != choose_grasp(_half(ptype)).axis  # standing
    one, two = load_for(ptype, up, 1, wrist), load_for(ptype, up, 2, wrist)
    assert one.mass < ARM_PAYLOAD and one.over_wrist() and not one.fits()
    assert two.fits() and two.wrist_torque() < one.wrist_torque()
    assert load_of(ptype, up, wrist).arms == 2


def test_a_panel_beyond_one_wrist_without_a_carry_is_refused_with_the_wrist_numbers() -> None:
    """The capability check refuses the shelf's back board for one arm with the rule's
    numbers (the hand's torque from the kinematic model, the lever, the wrist's effort)."""
    from dataclasses import replace

    bp = make_blueprint(load_kit(TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml"), CREW)
    assert check_part(bp, "back").mass == pytest.approx(0.1458)  # the team carry passes
    single = replace(bp, carried=frozenset())
    with pytest.raises(BackendError) as err:
        check_part(single, "back")
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `back`" in text
    assert "280 mm from its centre of mass" in text and "hand's own 1.76 N m" in text
    assert "more than the youBot wrist's 2 N m (arm_joint_4)" in text
    assert "two youBots could carry it together" in text


def _half(ptype):
    import numpy as np

    lo, hi = ptype.bounds()
    return (np.asarray(hi) - np.asarray(lo)) / 2


def test_a_part_over_two_arms_payload_is_refused_naming_part_and_limit(tmp_path: Path) -> None:
    """A lower top of 0.95 x 0.95 m (2.0 kg simulated): more than two arms lift."""
    kit = load_kit(_stool(tmp_path, 0.475))
    assert load_of(kit.part("lower_top")).mass > 2 * ARM_PAYLOAD
    bp = make_blueprint(kit, CREW)
    assert "lower_top" in bp.carried
    with pytest.raises(BackendError) as err:
        check_part(bp, "lower_top")
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    text = err.value.render()
    assert "part `lower_top`" in text and "2.03 kg in simulation" in text
    assert "more than 2 youBot arms' 1 kg payload (0.5 kg each)" in text


@pytest.mark.slow
def test_a_heavy_top_is_carried_by_two_robots_in_the_demo(tmp_path: Path) -> None:
    """The stool without its lower legs (tests/unit/demo/kits/carried_top): the four upper
    legs are fetched, placed and screwed, then two robots carry the 0.95 kg lower top from
    its stand onto their dowels, each arm within its payload; the carry succeeds under the
    default stepping (it missed by 3.3 mm while its corrections moved the arms alone: one
    hand stayed 4 mm short across its arm's plane; now the bases take part). (The flip that
    follows is the flip skill's and fails today, docs/demo.md; so does the re-plan.)"""
    import json

    from ikeabot.cli import main

    kit = Path(__file__).resolve().parent / "kits" / "carried_top" / "carried_top.yaml"
    main(["demo", str(kit), "--out", str(tmp_path), "--no-progress"])
    report = json.loads((tmp_path / "report.json").read_text(encoding="utf-8"))
    carries = [s for s in report["steps"] if s["action"] == "carry_lower_top_on_upper_leg"]
    assert carries and carries[0]["ok"], carries and carries[0]["message"]
    assert len(carries[0]["robots"]) == 2
    screwed = [s["end"] for s in report["steps"] if s["action"] == "screw" and s["ok"]]
    assert len(screwed) == 4 and max(screwed) <= carries[0]["start"]
    err = report["final_pose_error"].get("lower_top")
    assert err is None or (err["position_m"] <= 0.005 and err["rotation_deg"] <= 3.0)
