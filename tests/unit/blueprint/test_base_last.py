"""The floor build's blueprint: the base part set on last (`ikeabot.blueprint.base_last`,
`generate(..., base_last=True)`): the bench's first leg panel stands on the floor, the
stretcher goes onto it, the second leg panel onto the stretcher's far end, the seat is
carried on and every screw driven; nothing is turned over."""

from __future__ import annotations

from functools import cache
from pathlib import Path

import pytest
from assemblies import assembly_of

from abpl.api import CheckResult, check_text
from abpl.diagnostics import DiagnosticSink
from abpl.lift.reading import check_recipe
from abpl.pipeline import solve_text
from ikeabot.blueprint.abpl_ir import format_blueprint
from ikeabot.blueprint.base_last import base_last_order
from ikeabot.blueprint.generate import Generated, generate

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "kits"
BENCH = EXAMPLES / "bench" / "bench.yaml"


@cache
def bench_floor() -> Generated:
    return generate(assembly_of(BENCH), base_last=True)


def checked(gen: Generated) -> CheckResult:
    result = check_text(format_blueprint(gen.model), "blueprint.abpl", ROOT)
    assert result.ok, result.diagnostics
    return result


def recipe(gen: Generated) -> str:
    return "".join(step.text() + "\n" for step in gen.witness)


def test_the_bench_order_puts_the_stretcher_between_its_leg_panels_and_the_seat_last() -> None:
    floor = base_last_order(assembly_of(BENCH))
    # the stretcher is as long as the gap between the leg panels: the second one after it
    assert floor.order == ("leg_panel[0]", "stretcher", "leg_panel[1]", "seat")
    assert floor.stood == ("leg_panel[0]",)
    assert set(floor.placed) == {"stretcher", "leg_panel[1]", "seat"}
    # every join is made once, by the later of its two parts, `a` on the earlier one
    made = [j for joins in floor.placed.values() for j in joins]
    assert len(made) == len(assembly_of(BENCH).joins)
    assert {j.b.part for j in floor.placed["seat"]} == {"seat"}
    assert {j.a.part for j in floor.placed["seat"]} == {"leg_panel[0]", "leg_panel[1]"}
    assert {j.a.part for j in floor.placed["stretcher"]} == {"leg_panel[0]"}
    assert {j.a.part for j in floor.placed["leg_panel[1]"]} == {"stretcher"}
    # the seat, 1.0 x 0.3 m, is beyond one arm as the leg panels are
    assert floor.heavy == {"seat"}


def test_the_bench_floor_blueprint_checks_and_replays_its_recipe() -> None:
    gen = bench_floor()
    result = checked(gen)
    assert gen.team_action == "" and "team" not in gen.kinds.values()
    assert gen.carried == {"seat", "leg_panel[0]", "leg_panel[1]"}
    kinds = {step.action: gen.kinds[step.action] for step in gen.witness}
    assert kinds["stand_leg_panel"] == "stand"
    assert kinds["carry_leg_panel_on_stretcher"] == "carry_place"
    assert kinds["carry_seat_on_leg_panel"] == "carry_place"
    assert kinds["place_stretcher_on_leg_panel"] == "place_joins"
    actions = [step.action for step in gen.witness]
    assert actions.index("screw_stretcher") > actions.index("carry_leg_panel_on_stretcher")
    assert actions.index("carry_seat_on_leg_panel") > actions.index("screw_stretcher")
    assert actions.index("screw_leg_panel") > actions.index("carry_seat_on_leg_panel")
    sink = DiagnosticSink()
    assert check_recipe(result.model, recipe(gen), "witness", sink), [
        d.message for d in sink.diagnostics
    ]


def test_nothing_goes_onto_a_leg_panel_before_it_stands() -> None:
    """The stretcher placed before the leg panel stands is refused (the `in_place` guard)."""
    gen = bench_floor()
    steps = [s.text() for s in gen.witness]
    stands = [s for s in steps if s.startswith("step stand_")]
    rest = [s for s in steps if not s.startswith("step stand_")]
    sink = DiagnosticSink()
    text = "".join(line + "\n" for line in (*rest[:3], *stands, *rest[3:]))
    assert not check_recipe(checked(gen).model, text, "early", sink)


def test_the_bench_floor_blueprint_solves_with_the_seat_carried_on_last() -> None:
    text = format_blueprint(bench_floor().model)
    solution = solve_text(text, "blueprint.abpl", ROOT, timeout=60)
    assert solution.status in ("solved", "solved-optimally") and solution.replayed
    actions = [step.action for step in solution.steps]
    assert actions.count("stand_leg_panel") == 1
    assert (
        actions.index("stand_leg_panel")
        < actions.index("place_stretcher_on_leg_panel")
        < actions.index("carry_leg_panel_on_stretcher")
        < actions.index("carry_seat_on_leg_panel")
    )
    assert actions.count("screw_leg_panel") == 2 and "screw_stretcher" in actions
    assert not any(a.startswith("flip_") for a in actions)


def test_a_kit_joined_by_inserts_has_no_base_last_blueprint() -> None:
    with pytest.raises(ValueError, match="joined by its end"):
        generate(assembly_of(EXAMPLES / "lack" / "lack.yaml"), base_last=True)


def test_the_default_blueprint_is_unchanged_by_the_floor_build() -> None:
    """base_last is off unless asked: the bench keeps its flip."""
    assert generate(assembly_of(BENCH)).team_action == "flip_seat"


KITS = sorted(EXAMPLES.glob("*/*.yaml")) + sorted((ROOT / "tests/unit/demo/kits").glob("*/*.yaml"))


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_every_kit_of_panels_has_a_base_last_blueprint_that_replays(kit: Path) -> None:
    """Every kit: a base-last blueprint that checks and whose recipe replays, the base part
    placed last; or, joined by an insert, the ValueError naming it."""
    assembly = assembly_of(kit)
    try:
        gen = generate(assembly, base_last=True)
    except ValueError as err:
        assert "is joined by its end (an insert)" in str(err)
        return
    sink = DiagnosticSink()
    assert check_recipe(checked(gen).model, recipe(gen), "witness", sink), [
        d.message for d in sink.diagnostics
    ]
    placing = [s for s in gen.witness if gen.kinds[s.action] in ("place_joins", "carry_place")]
    assert assembly.frame in placing[-1].args


def test_a_light_part_is_stood_by_the_robot_holding_it() -> None:
    """The screwed rail: the rail fetched, handed over and stood by the assembler; the base
    board placed onto it."""
    gen = generate(
        assembly_of(ROOT / "tests/unit/demo/kits/screwed_rail/screwed_rail.yaml"), base_last=True
    )
    checked(gen)
    actions = [s.action for s in gen.witness]
    assert actions[:3] == ["pick_up", "hand_off", "stand_rail"]
    (stand,) = [a for a in gen.model.actions if a.name == "stand_rail"]
    assert [p.type for p in stand.params][0] == "AssemblyRobot"


@pytest.mark.parametrize("kit", KITS, ids=lambda p: p.stem)
def test_only_a_part_between_two_earlier_ones_moves_the_order(kit: Path) -> None:
    """`apart` reorders only the bench (its stretcher between the leg panels): every other
    kit keeps its matings' order, the base part moved to the end."""
    assembly = assembly_of(kit)
    root = assembly.frame
    matings = (*(m.part for m in assembly.matings if m.part != root), root)
    order = base_last_order(assembly).order
    assert (order != matings) == (kit == BENCH)
    assert sorted(order) == sorted(matings) and order[-1] == root
