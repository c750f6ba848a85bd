"""A partial order from a sequential plan: causal links and threats over read/write sets.

Step j must follow step i (i before j in the plan) when
- i writes a fluent j reads, and i is its last writer before j (a causal link), or
- j writes a fluent i reads (j would threaten the link that served i), or
- both write the same fluent (the later value must win).
Every linearisation of the result reaches the same values the plan does on every fluent
considered, so any of them is a valid plan when those are all the fluents.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field

from ikeabot.dispatch.effects import BoundStep, Fluent


@dataclass(frozen=True)
class Edge:
    before: int
    after: int
    reason: str  # "causal" / "threat" / "write" / "episode"
    fluent: Fluent | None = None


@dataclass
class PartialOrder:
    """Steps 0..n-1 with ordering constraints (a DAG whose edges go forward in the plan)."""

    n: int
    edges: dict[tuple[int, int], Edge] = field(default_factory=dict)

    def add(self, e: Edge) -> None:
        if e.before == e.after:
            return
        if e.before > e.after:
            raise ValueError(f"edge {e.before} -> {e.after} goes backwards in the plan")
        self.edges.setdefault((e.before, e.after), e)

    def preds(self, j: int) -> list[int]:
        return sorted(i for (i, k) in self.edges if k == j)

    def succs(self, i: int) -> list[int]:
        return sorted(k for (j, k) in self.edges if j == i)

    def ancestors(self, j: int) -> set[int]:
        out: set[int] = set()
        todo = self.preds(j)
        while todo:
            i = todo.pop()
            if i not in out:
                out.add(i)
                todo += self.preds(i)
        return out

    def precedes(self, i: int, j: int) -> bool:
        return i in self.ancestors(j)

    def reduced(self) -> PartialOrder:
        """The transitive reduction (the Hasse diagram): same order, fewest edges."""
        out = PartialOrder(self.n)
        anc = [self.ancestors(j) for j in range(self.n)]
        for (i, j), e in sorted(self.edges.items()):
            if not any(i in anc[k] for k in self.preds(j) if k != i):
                out.add(e)
        return out

    def earliest_starts(self, durations: Sequence[float]) -> list[float]:
        es = [0.0] * self.n
        for j in range(self.n):  # edges go forward: plan order is a topological order
            es[j] = max((es[i] + durations[i] for i in self.preds(j)), default=0.0)
        return es

    def tails(self, durations: Sequence[float]) -> list[float]:
        """Longest path from the end of each step to the end of the plan."""
        tail = [0.0] * self.n
        for i in reversed(range(self.n)):
            tail[i] = max((durations[k] + tail[k] for k in self.succs(i)), default=0.0)
        return tail

    def critical_path(self, durations: Sequence[float]) -> tuple[float, list[int]]:
        """Length of the longest duration-weighted chain, and the chain."""
        if self.n == 0:
            return 0.0, []
        es = self.earliest_starts(durations)
        end = max(range(self.n), key=lambda j: (es[j] + durations[j], j))
        chain = [end]
        while True:
            j = chain[-1]
            prev = [i for i in self.preds(j) if abs(es[i] + durations[i] - es[j]) < 1e-9]
            if not prev:
                break
            chain.append(max(prev))
        return es[end] + durations[end], chain[::-1]

    def layers(self) -> list[list[int]]:
        """Steps grouped by depth (the longest chain of predecessors)."""
        depth = [0] * self.n
        for j in range(self.n):
            depth[j] = max((depth[i] + 1 for i in self.preds(j)), default=0)
        out: list[list[int]] = [[] for _ in range(max(depth, default=-1) + 1)]
        for j, d in enumerate(depth):
            out[d].append(j)
        return out

    def is_linearisation(self, sequence: Iterable[int]) -> bool:
        pos = {s: k for k, s in enumerate(sequence)}
        return all(pos[i] < pos[j] for (i, j) in self.edges)

    def as_json(self) -> list[dict]:
        return [
            {
                "before": e.before,
                "after": e.after,
                "reason": e.reason,
                "fluent": None if e.fluent is None else ".".join(e.fluent),
            }
            for _, e in sorted(self.edges.items())
        ]


def deorder(
    steps: Sequence[BoundStep],
    keep: Callable[[Fluent], bool] | None = None,
    extra: Mapping[tuple[int, int], str] | None = None,
) -> PartialOrder:
    """Causal links and threats over the fluents for which `keep` holds (all by default)."""
    po = PartialOrder(len(steps))
    last_writer: dict[Fluent, int] = {}
    readers: dict[Fluent, list[int]] = {}  # readers of the current value
    for j, s in enumerate(steps):
        reads = [f for f in sorted(s.reads) if keep is None or keep(f)]
        writes = [f for f in sorted(s.writes) if keep is None or keep(f)]
        for f in reads:
            if f in last_writer:
                po.add(Edge(last_writer[f], j, "causal", f))
        for f in writes:
            for i in readers.get(f, []):
                po.add(Edge(i, j, "threat", f))
            if f in last_writer:
                po.add(Edge(last_writer[f], j, "write", f))
        for f in reads:
            readers.setdefault(f, []).append(j)
        for f in writes:
            last_writer[f] = j
            readers[f] = []  # the write-write edge orders later writers after j
    for (i, j), why in (extra or {}).items():
        po.add(Edge(i, j, why))
    return po
