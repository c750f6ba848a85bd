"""A team carry that fails with its heavy part in both hands (the stool's lower top): the
hands still on it let go (`let_go`), so that the step's preconditions (hands free) hold for
its retry or a re-plan; the retry backs the hands off first (`after_let_go`). Before, the
hands kept the part, the retry's preconditions failed and the re-plan from a part held by
two robots found no recipe (`trials stool --seed 5`: seed 6, exit 4 at 313 s).

The end-to-end case is a full stool run (minutes here): marked slow."""

from __future__ import annotations

from pathlib import Path

import pytest
from sim_scenes import STOOL_KIT, kit_demo

from ikeabot.recovery.local import BackOff, after_let_go
from ikeabot.sim.skills.base import Chain, Skill


class _Team(Skill):
    name = "carry"

    def plan(self, world):  # pragma: no cover - never started here
        return []


def test_a_retried_team_carry_backs_its_hands_off_first() -> None:
    team = _Team(["a", "b"])  # type: ignore[list-item]
    assert after_let_go(team, 1) is team  # the first attempt as it is
    retry = after_let_go(team, 2)
    assert isinstance(retry, Chain) and retry.name == "carry"
    assert isinstance(retry.skills[0], BackOff) and retry.skills[1] is team
    one = _Team(["a"])  # type: ignore[list-item]
    assert after_let_go(one, 2) is one  # a one-robot slide has no grip to back off from


@pytest.mark.slow
@pytest.mark.skipif(not STOOL_KIT.is_file(), reason="the stool kit is not here")
def test_a_carry_stopped_by_a_breakdown_lets_go_and_the_crew_left_re_plans(
    tmp_path: Path,
) -> None:
    """The assembler breaks down as the lifted lower top's load is read: the deliverer's
    hand lets go of it, and the re-plan for the deliverer and assembler_2 finds a recipe once
    assembler_2 has let go of the lower leg it was handed (no action puts a part down: with
    the leg in hand no recipe exists). Before: both re-plans found none (exit 4 at 313 s)."""
    from ikeabot.sim.world import DEFAULT_STEPPING

    r = kit_demo(
        STOOL_KIT,
        tmp_path / "out",
        "breakdown=assembler@carry_place/share_load",
        max_time=1500.0,
        stepping=DEFAULT_STEPPING,
    )
    f = r["faults"]
    assert [x["kind"] for x in f["injected"]] == ["breakdown"]
    assert f["broken"] == ["assembler"]
    details = [x["detail"] for x in f["local_recoveries"] if x["kind"] == "let_go"]
    assert "deliverer let go of lower_top to carry again" in details
    assert "assembler_2 let go of lower_leg[0] to re-plan" in details
    assert f["replans"] and f["replans"][0]["robots"] == ["deliverer", "assembler_2"]
    recipe = f["replans"][0]["recipe"]
    assert "step pick_up(deliverer, lower_leg[0]);" in recipe  # taken again as it lies
