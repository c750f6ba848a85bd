"""Costs read from a static number (abpl/lower/costs.py): one schema per action with
`(increase (total-cost) (dist ?from ?to))`, the values in the problem's init, a guard only
where a binding could read an undefined value, and every consumer (Fast Downward, UP, the
STRIPS profile) still right."""

from __future__ import annotations

from pathlib import Path

from cost_programs import WALK, WALKERS

from abpl.api import check_text
from abpl.conformance.readers import read_with_up
from abpl.lower import LowerOptions, lower_model
from abpl.lower.ir import CostTerm
from abpl.lower.pddl import save_pddl, write_pddl


def _lowered(text: str, **options):
    checked = check_text(text, "walk.abpl")
    assert checked.model is not None, checked.sink.sorted()
    return lower_model(checked.model, checked.sink, LowerOptions(**options))


def _walks(lowered):
    return [s for s in lowered.task.schemas if s.source == "walk"]


def test_one_schema_reads_the_number_as_ipc_domains_do(tmp_path: Path) -> None:
    lowered = _lowered(WALK.replace("ROAD", "road(from, to);"))
    (walk,) = _walks(lowered)
    assert walk.cost == CostTerm("dist", (walk.symbols["from"], walk.symbols["to"]))
    assert sorted(lowered.task.numbers.values()) == [2, 2, 2, 10]
    text = write_pddl(lowered)
    assert ":action-costs" in text.domain
    assert "(dist ?spot1 - spot ?spot2 - spot) - number" in text.domain
    assert "(increase (total-cost) (dist ?from ?to))" in text.domain
    assert "(= (dist a d) 10)" in text.problem
    assert "has_dist" not in text.domain  # `road(from, to)` already confines the binding
    save_pddl(text, tmp_path)
    up = read_with_up(tmp_path)  # UP reads the numeric cost as an action-cost metric
    (metric,) = up.quality_metrics
    assert metric.is_minimize_action_costs()
    assert "dist" in str(metric.get_action_cost(up.action("walk")))


def test_a_binding_without_a_value_is_guarded() -> None:
    lowered = _lowered(WALK.replace("ROAD", ""))  # walk anywhere: most pairs have no value
    (walk,) = _walks(lowered)
    guards = [lit.atom for lit in walk.pre if lit.atom.pred == "has_dist"]
    assert [g.args for g in guards] == [walk.cost.args]
    facts = {a.args for a in lowered.task.init if a.pred == "has_dist"}
    assert facts == {("a", "b"), ("b", "c"), ("c", "d"), ("a", "d")}


def test_a_number_given_for_every_tuple_needs_no_guard() -> None:
    spots = ["a", "b", "c", "d"]
    values = " ".join(
        f"dist({x}, {y}) = {1 + i};"
        for i, (x, y) in enumerate((x, y) for x in spots for y in spots)
    )
    text = WALK.replace("ROAD", "").replace("dist(a, b) = 2;", values)
    text = text.replace("dist(b, c) = 2; dist(c, d) = 2; dist(a, d) = 10;", "")
    (walk,) = _walks(_lowered(text))
    assert not any(lit.atom.pred == "has_dist" for lit in walk.pre)


def test_optimal_plan_minimises_the_summed_number() -> None:
    from abpl.pipeline import solve_text

    sol = solve_text(WALK.replace("ROAD", "road(from, to);"), "walk.abpl", optimal=True)
    assert sol.status == "solved-optimally", sol.detail
    assert sol.replayed
    assert sol.plan_cost == 6  # a-b-c-d (2+2+2), not the direct road (10)
    assert [s.args[1:] for s in sol.steps] == [("a", "b"), ("b", "c"), ("c", "d")]


def test_strips_profile_drops_the_costs_but_keeps_the_guard() -> None:
    lowered = _lowered(WALK.replace("ROAD", ""), positive=True)
    text = write_pddl(lowered)
    assert ":functions" not in text.domain and "total-cost" not in text.domain
    assert "has_dist" in text.domain  # an undefined binding still cannot apply
    assert any("no action costs" in note for note in lowered.notes)


def test_counted_groups_keep_the_cost_term() -> None:
    from abpl.pipeline import solve_text

    text = WALKERS
    lowered = _lowered(text)
    assert lowered.counted_groups() == ["walkers"]
    (walk,) = _walks(lowered)
    assert walk.counted is not None and set(walk.cost.args) <= {v for v, _ in walk.params}
    sol = solve_text(text, "walkers.abpl", optimal=True)
    assert sol.status == "solved-optimally" and sol.replayed, sol.detail
    assert sol.plan_cost == 6  # three walkers a-b-c at 1 + 1, not a-c at 5


def test_cost_variables_stay_with_the_part_that_pays() -> None:
    """Splitting moves a variable no effect mentions into a leading part (cost 0); one the
    cost reads stays in the last part, which carries the cost."""
    from abpl.lower.ir import Atom, Lit, Schema
    from abpl.lower.split import _components

    pre = [Lit(Atom("p", ("?x",))), Lit(Atom("q", ("?w",))), Lit(Atom("q", ("?v",)))]
    s = Schema("go", "go", [("?x", "t"), ("?w", "t"), ("?v", "t")], pre, [Atom("r", ("?x",))], [])
    s.cost = CostTerm("f", ("?w",))
    core, witnesses = _components(s, pre)
    assert core == {"?x", "?w"} and witnesses == [{"?v"}]


def test_a_domain_for_several_instances_always_has_the_guard() -> None:
    """Its text must not depend on which tuples one instance gives a value."""
    lowered = _lowered(WALK.replace("ROAD", "road(from, to);"), general=True)
    (walk,) = _walks(lowered)
    assert any(lit.atom.pred == "has_dist" for lit in walk.pre)


def test_a_strips_planner_is_not_called_optimal_on_costs_it_dropped() -> None:
    from abpl.pipeline import solve_text

    sol = solve_text(
        WALK.replace("ROAD", "road(from, to);"),
        "walk.abpl",
        optimal=True,
        planner="pyperplan-opt",
    )
    assert sol.replayed
    # pyperplan reads positive STRIPS only: the fewest steps (the direct road), not cost 6
    assert [s.args[1:] for s in sol.steps] == [("a", "d")]
    assert sol.status == "solved" and "costs dropped" in sol.detail
