"""`plan_cost` is the recipe's cost under the program's action costs (`abpl.api.recipe_cost`),
the same figure whichever planner found the plan: Fast Downward run directly (which also
reports a cost of its own, to agree with), a unified-planning engine (which reports none),
and a positive-STRIPS planner that never saw the costs."""

from __future__ import annotations

import pytest

from abpl.api import action_costs, check_text, recipe_cost
from abpl.lift.recipe import RecipeStep
from abpl.pipeline import solve_checked
from abpl.solve import engine

# two ways from a to c: the road a-b-c (3 + 4 by number) or the ferry (cost 20, constant)
FERRY = """
type Spot {}
type Walker { property(Spot) at; }
static relation road(Spot, Spot);
static number dist(Spot, Spot);
object a(Spot) {}
object b(Spot) {}
object c(Spot) {}
object w(Walker) { at = a; }
init { road(a, b); road(b, c); dist(a, b) = 3; dist(b, c) = 4; }
action walk(x(Walker), from(Spot), to(Spot)) cost dist(from, to) {
  pre { x.at == from; road(from, to); }
  post { x.at = to; }
}
action ferry(x(Walker)) cost 20 {
  pre { x.at == a; }
  post { x.at = c; }
}
goal there() { w.at == c; }
"""


def _checked():
    checked = check_text(FERRY, "ferry.abpl")
    assert checked.ok, [str(d) for d in checked.diagnostics]
    return checked


def test_recipe_cost_sums_constants_and_numbers_read() -> None:
    model = _checked().model
    assert action_costs(model) == {"walk": 1, "ferry": 20}  # `walk` reads its cost
    road = [RecipeStep("walk", ("w", "a", "b")), RecipeStep("walk", ("w", "b", "c"))]
    assert recipe_cost(model, road) == 7
    assert recipe_cost(model, [RecipeStep("ferry", ("w",))]) == 20
    assert recipe_cost(model, []) == 0
    # a step whose number has no value (c to a is not given): no figure, not a guess
    assert recipe_cost(model, [RecipeStep("walk", ("w", "c", "a"))]) is None


def test_fast_downward_reports_the_same_cost_as_the_recipe() -> None:
    results = []
    real = engine.solve

    def spy(*args, **kwargs):
        results.append(real(*args, **kwargs))
        return results[-1]

    from unittest import mock

    with mock.patch.object(engine, "solve", spy):
        sol = solve_checked(_checked(), optimal=True, timeout=60)
    assert sol.status == "solved-optimally" and sol.replayed, sol.detail
    assert sol.plan_cost == 7
    assert results[-1].cost == sol.plan_cost  # FD's own `; cost = 7` line


def _installed(name: str) -> bool:
    return name in engine.available_planners()


@pytest.mark.parametrize(
    "planner, optimal, cost",
    [
        ("fast-downward-opt", True, 7),  # through UP: it reports no cost, we compute it
        ("pyperplan-opt", True, 20),  # STRIPS: fewest steps is the ferry, which costs 20
    ],
)
def test_unified_planning_engines_report_the_recipes_cost(
    planner: str, optimal: bool, cost: int
) -> None:
    if not _installed(planner):
        pytest.skip(f"the UP engine {planner} is not installed")
    sol = solve_checked(_checked(), planner=planner, optimal=optimal, timeout=120)
    assert sol.replayed, sol.detail
    assert sol.plan_cost == cost == recipe_cost(_checked().model, sol.steps)
    assert sol.as_json()["plan_cost"] == cost
