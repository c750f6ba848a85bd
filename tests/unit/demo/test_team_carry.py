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

from ikeabot.blueprint.lift import ARM_PAYLOAD, load_of
from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import check_part
from ikeabot.demo.run import solve_blueprint
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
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
    """The stool's legs (23 g) and every part of the Lack and the bookshelf are lifted by one
    arm: no carry action, and the library's carry_place never used."""
    stool = make_blueprint(load_kit(KITS / "stool" / "stool.yaml"), CREW)
    assert not {p for p in stool.carried if "leg" in p}
    for name in ("lack", "bookshelf"):
        bp = make_blueprint(load_kit(KITS / name / f"{name}.yaml"), CREW)
        assert bp.carried == frozenset()
        assert sorted(k for k in bp.kinds.values() if k == "carry_place") == ["carry_place"]
        assert "heavy = True" not in bp.abpl_text
    lack = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), CREW)
    assert not [s for s in solve_blueprint(lack).steps if s.action == "carry_place"]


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
@pytest.mark.xfail(
    strict=True,
    reason="with the default stepping (bodies at rest sleep) the carry lowers the top 3.3 mm "
    "off one leg's dowel axis (capture 3 mm): 'carry: a hole pair of lower_top is 3.3 mm off "
    "its axis'; extra corrections of the panel's pose do not reduce it (measured 2026-12-16)",
)
def test_a_heavy_top_is_carried_by_two_robots_in_the_demo(tmp_path: Path) -> None:
    """The stool without its lower legs (tests/unit/demo/kits/carried_top): the four upper
    legs are fetched, placed and screwed, then two robots carry the 0.95 kg lower top from
    its stand onto their dowels, each arm within its payload; the carry succeeds. (The flip
    that follows is the flip skill's and fails today, docs/demo.md; so does the re-plan.)"""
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
