"""`plan_cost` is the recipe's cost under the program's action costs (`abpl.api.recipe_cost`),
the same figure whichever planner found the plan: Fast Downward run directly (which also
reports a cost of its own, to agree with), a unified-planning engine (which reports none),
and a positive-STRIPS planner that never saw the costs."""

from __future__ import annotations

from unittest import mock

import pytest
from cost_programs import WALK

from abpl.api import action_costs, check_text, recipe_cost
from abpl.lift.recipe import RecipeStep
from abpl.pipeline import solve_checked
from abpl.solve import engine

ROADS = WALK.replace("ROAD", "road(from, to);")
# a constant cost beside the number read: a ferry straight from a to d
FERRY = ROADS + "action ferry(x(Walker)) cost 7 { pre { x.at == a; } post { x.at = d; } }\n"


def _checked(text: str = ROADS):
    checked = check_text(text, "walk.abpl")
    assert checked.ok, [str(d) for d in checked.diagnostics]
    return checked


def _walk(*spots: str) -> list[RecipeStep]:
    return [RecipeStep("walk", ("w", a, b)) for a, b in zip(spots, spots[1:])]


def test_recipe_cost_sums_constants_and_numbers_read() -> None:
    model = _checked(FERRY).model
    assert action_costs(model) == {"walk": 1, "ferry": 7}  # `walk` reads its cost
    assert recipe_cost(model, _walk("a", "b", "c", "d")) == 6
    assert recipe_cost(model, _walk("a", "d")) == 10
    assert recipe_cost(model, _walk("a", "b") + [RecipeStep("ferry", ("w",))]) == 9
    assert recipe_cost(model, []) == 0
    # a step whose number has no value (d to a is not given): no figure, not a guess
    assert recipe_cost(model, _walk("d", "a")) is None


def test_fast_downward_reports_the_same_cost_as_the_recipe() -> None:
    results = []
    real = engine.solve

    def spy(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    with mock.patch.object(engine, "solve", spy):
        sol = solve_checked(_checked(), optimal=True, timeout=60)
    assert sol.status == "solved-optimally" and sol.replayed, sol.detail
    assert sol.plan_cost == 6
    assert results[-1].cost == sol.plan_cost  # FD's own `; cost = 6` line


@pytest.mark.parametrize(
    "planner, cost",
    [
        ("fast-downward-opt", 6),  # through UP: it reports no cost, we compute it
        ("pyperplan-opt", 10),  # STRIPS, costs dropped: fewest steps, the direct road
    ],
)
def test_unified_planning_engines_report_the_recipes_cost(planner: str, cost: int) -> None:
    if planner not in engine.available_planners():
        pytest.skip(f"the UP engine {planner} is not installed")
    checked = _checked()
    sol = solve_checked(checked, planner=planner, optimal=True, timeout=120)
    assert sol.replayed, sol.detail
    assert sol.plan_cost == cost == recipe_cost(checked.model, sol.steps)
    assert sol.as_json()["plan_cost"] == cost
