"""A lower bound on the makespan from step durations, the partial order and the crew.

- Critical path: the longest duration-weighted chain of the dispatch order.
- Robot work: a class C of robots (those of one type, and the whole crew) must fill every
  slot that only C's robots can fill, and of a step's k slots at least k - (eligible robots
  outside C) (a two-robot flip in a crew of two needs both). None of that work starts before the earliest start
  ES_C of those steps or ends after makespan - T_C (T_C: the shortest tail after them),
  so makespan >= ES_C + W_C / |C| + T_C; this holds for every subset of that work too, and
  the subsets {ES >= h, tail >= t} are tried.
- A class with a single robot runs its episodes one at a time, so an episode that needs
  another of that robot's episodes done comes wholly after it (edges added before all else).
The bound is the largest of these; `parts` says which one it was.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from ikeabot.dispatch.order import Edge, PartialOrder
from ikeabot.dispatch.plan import DispatchPlan


@dataclass(frozen=True)
class Bound:
    value: float
    critical_path: float
    chain: tuple[int, ...]
    parts: dict[str, float]  # "critical_path" and "work:<class>" -> bound

    def as_json(self) -> dict:
        return {
            "lower_bound_s": round(self.value, 3),
            "critical_path_s": round(self.critical_path, 3),
            "critical_chain": [j + 1 for j in self.chain],
            "parts": {k: round(v, 3) for k, v in self.parts.items()},
        }


def eligible(plan: DispatchPlan, j: int, planned: str) -> frozenset[str]:
    ep = plan.episode_of(j, planned)
    return frozenset(r for r in plan.robots if plan.type_fits(ep, r))


def forced_slots(plan: DispatchPlan, j: int, members: frozenset[str]) -> int:
    """How many of step j's slots robots of `members` must fill, whoever fills the rest."""
    only = sum(1 for sl in plan.slots[j] if eligible(plan, j, sl.robot) <= members)
    outside = set().union(*(eligible(plan, j, sl.robot) for sl in plan.slots[j])) - members
    return max(only, len(plan.slots[j]) - len(outside))


def _classes(plan: DispatchPlan) -> dict[str, frozenset[str]]:
    classes: dict[str, frozenset[str]] = {}
    for r, info in plan.robots.items():
        classes[info.type.name] = classes.get(info.type.name, frozenset()) | {r}
    classes["crew"] = frozenset(plan.robots)
    return classes


def bound_order(plan: DispatchPlan) -> PartialOrder:
    """The dispatch order plus what a lone robot of a class implies: it does its episodes
    one after the other, so an episode that waits for another comes after all of it."""
    order = PartialOrder(plan.order.n, dict(plan.order.edges))
    for members in _classes(plan).values():
        if len(members) != 1:
            continue
        units: list[tuple[int, ...]] = []
        for e in plan.episodes:
            if all(r in members for r in plan.robots if plan.type_fits(e, r)):
                units.append(e.steps)
        covered = {j for u in units for j in u}
        for j in range(len(plan.steps)):
            if (
                j not in covered
                and forced_slots(plan, j, members) >= 1
                and all(len(plan.episode_of(j, sl.robot).steps) == 1 for sl in plan.slots[j])
            ):
                units.append((j,))
        anc = [order.ancestors(j) for j in range(order.n)]
        for x in units:
            for y in units:
                if x is y or x[-1] >= y[0]:
                    continue
                if any(set(x) & anc[j] for j in y):
                    order.add(Edge(x[-1], y[0], "lone robot"))
    return order


def makespan_bound(plan: DispatchPlan, durations: Sequence[float]) -> Bound:
    order = bound_order(plan)
    cp, chain = order.critical_path(durations)
    es = order.earliest_starts(durations)
    tail = order.tails(durations)
    parts = {"critical_path": cp}
    for name, members in _classes(plan).items():
        work = {j: forced_slots(plan, j, members) * durations[j] for j in range(len(plan.steps))}
        work = {j: w for j, w in work.items() if w > 0}
        best = 0.0
        # Every subset {ES >= h, tail >= t} of the class's work fits between h and
        # makespan - t; the best such window is the bound (one-machine relaxation).
        for h in {es[j] for j in work}:
            for t in {tail[j] for j in work}:
                w = sum(v for j, v in work.items() if es[j] >= h - 1e-9 and tail[j] >= t - 1e-9)
                if w > 0:
                    best = max(best, h + w / len(members) + t)
        if best > 0:
            parts[f"work:{name}"] = best
    return Bound(max(parts.values()), cp, tuple(chain), parts)
