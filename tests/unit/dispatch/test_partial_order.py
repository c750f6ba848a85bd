"""The partial order of the Lack recipe: causal links and threats, and what it allows."""

from __future__ import annotations

import random

from abpl.interp import Interpreter
from ikeabot.dispatch import DispatchPlan, bind_recipe, deorder


def test_read_write_sets_come_from_the_bound_action(lack_model, lack_steps) -> None:
    bound, states = bind_recipe(lack_model, lack_steps)
    assert len(bound) == 19 and len(states) == 20
    place = bound[3]
    assert place.step.action == "place"
    writes = {
        ("assembler.arm", "holding"),
        ("table_top.hole[0]", "attached_to"),
        ("leg[0].end", "attached_to"),
    }
    # The fits of the hole and the leg's end are read (static: they order nothing).
    assert place.reads == writes | {("table_top.hole[0]", "fits"), ("leg[0].end", "fits")}
    assert place.writes == writes
    flip = bound[18]
    assert ("leg[3].end", "fastened") in flip.reads
    assert ("deliverer.arm", "holding") in flip.reads
    assert flip.writes == {("table_top", "upside_down")}
    # group members written out, so robots can be renamed in the step text
    assert dict(flip.step.bindings)["robot[1]"] == "deliverer"
    assert dict(flip.step.bindings)["leg[2]"] == "leg[2]"


def test_plan_order_links_and_threats(lack_model, lack_steps) -> None:
    bound, _ = bind_recipe(lack_model, lack_steps)
    po = deorder(bound)
    e = po.edges
    assert e[(0, 1)].reason == "causal" and e[(0, 1)].fluent == ("deliverer.arm", "holding")
    assert e[(3, 13)].fluent == ("leg[0].end", "attached_to")  # place(leg0) -> screw(leg0)
    # screw(leg0) reads the assembler's arm holding the tool, which dock_tool overwrites
    assert e[(13, 17)].reason == "threat" and e[(13, 17)].fluent == ("assembler.arm", "holding")
    red = po.reduced()
    assert red.preds(2) == [1]  # the deliverer picks leg1 after handing leg0 over
    assert red.preds(12) == [11]  # take_tool once the last leg is placed
    assert red.preds(18) == [17]  # flip after docking the tool (which follows the last screw)
    assert po.is_linearisation(range(19))
    assert not po.is_linearisation([1, 0, *range(2, 19)])


def test_every_linearisation_of_the_plan_order_replays(lack_model, lack_steps) -> None:
    bound, _ = bind_recipe(lack_model, lack_steps)
    po = deorder(bound)
    interp = Interpreter(lack_model)
    rng = random.Random(5)
    seen = set()
    for _ in range(40):
        left, seq = set(range(19)), []
        while left:
            ready = sorted(j for j in left if all(i in seq for i in po.preds(j)))
            j = rng.choice(ready)
            seq.append(j)
            left.remove(j)
        seen.add(tuple(seq))
        assert interp.replay([bound[j].step for j in seq]).ok, seq
    assert len(seen) > 1


def test_dispatch_order_drops_the_robots_own_fluents(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    assert plan.rebinding
    red = plan.order.reduced()
    picks = [0, 2, 5, 8]
    assert all(red.preds(j) == [] for j in picks)  # any delivery robot may fetch any leg
    assert red.preds(12) == []  # take_tool waits for no leg ...
    assert red.preds(13) == [3, 12]  # ... but screw(leg0) waits for place(leg0)
    assert red.preds(3) == [1]  # the leg handed over is the leg placed (same episode)
    assert red.preds(18) == [16]  # the flip needs all four screws in (the last one is enough)
    assert all(e.reason != "causal" or "arm" not in e.fluent[0] for e in plan.order.edges.values())
    assert plan.plan_order.is_linearisation(range(19))


def test_critical_path_and_layers(lack_model, lack_steps) -> None:
    plan = DispatchPlan.build(lack_model, lack_steps)
    durations = [1.0] * 19
    cp, chain = plan.order.critical_path(durations)
    assert cp == len(chain)
    assert chain[-1] == 18 and chain[0] in (0, 12)
    assert plan.order.layers()[0] == [0, 2, 5, 8, 12]
