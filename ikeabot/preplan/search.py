"""Depth-first search over plausible matings (paper, IV-C), validated and scored.

The search starts from the first part of the kit and grows one subassembly: at each step
it takes the first free hole of the subassembly (every hole must be filled in the end) and
tries every way a not-yet-placed part can fill it. Identical parts are interchangeable, so
only the first unplaced part of each type is tried; matings that leave the same geometry
(a symmetric part turned about its hole) are tried once. Each mating is validated:

- collision (coal): touching is fine, overlap up to `max_penetration` costs a penalty,
  deeper overlap rejects the mating;
- a free hole covered by another part rejects it, a free hole near another part costs a
  penalty; the open end of a used pass-through hole counts as a free hole here;
- every join needs a fastener that fits both holes, within the kit's counts.

An assembly is plausible when every part is placed and no hole is free. Its penalty is the
sum of its matings' penalties and its score is joins minus penalty; branch and bound keeps
the best (first found among equals), which makes the result deterministic.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linear_sum_assignment

from ikeabot.kit.model import Kit
from ikeabot.preplan.collision import Collider
from ikeabot.preplan.matching import (
    EMPTY_ENDS,
    Ends,
    Pairing,
    base_rotation,
    candidate_spins,
    pair_holes,
    part_ends,
    pose_for_spin,
)
from ikeabot.preplan.model import (
    Assembly,
    HoleRef,
    Join,
    Mating,
    PlacedPart,
    PreplanParams,
    PreplanResult,
    SearchStats,
)
from ikeabot.preplan.rigid import clean

EPSILON = 1e-9
END_NAMES = ("entry", "exit")


@dataclass(frozen=True)
class _Join:
    a_owner: int
    a_hole: int
    a_kind: int
    b_owner: int
    b_hole: int
    b_kind: int
    mask: int
    error: float


@dataclass(frozen=True, eq=False)
class _State:
    placed: tuple[tuple[int, np.ndarray, np.ndarray], ...]  # (instance, pose, world bounds)
    next_index: tuple[int, ...]  # per part type: the first instance not yet placed
    open_ends: Ends  # ends of holes still free, in placement and hole order
    access_ends: Ends  # the far ends of pass-through holes in use: must stay uncovered
    joins: tuple[_Join, ...]
    matings: tuple[tuple[int, tuple[int, ...], float], ...]
    penalty: float


@dataclass(frozen=True, eq=False)
class _Candidate:
    instance: int
    type_index: int
    pose: np.ndarray
    bounds: np.ndarray
    joins: tuple[_Join, ...]
    open_ends: Ends
    access_ends: Ends
    penalty: float
    signature: tuple[object, ...]


class _Stop(Exception):
    """The evaluation budget ran out."""


def assign_fasteners(masks: list[int], counts: list[int]) -> list[int] | None:
    """A fastener index for every join (bit set `masks[i]`) within `counts`, or None."""
    if not masks:
        return []
    singles = [m for m in masks if m & (m - 1) == 0]
    if len(singles) == len(masks):
        used = [0] * len(counts)
        choice = []
        for m in masks:
            f = m.bit_length() - 1
            used[f] += 1
            if used[f] > counts[f]:
                return None
            choice.append(f)
        return choice
    slots = [f for f, n in enumerate(counts) for _ in range(n)]
    if len(slots) < len(masks):
        return None
    cost = np.array([[0.0 if m >> f & 1 else 1.0 for f in slots] for m in masks])
    rows, cols = linear_sum_assignment(cost)
    if cost[rows, cols].sum() > 0:
        return None
    choice = [0] * len(masks)
    for r, c in zip(rows, cols, strict=True):
        choice[r] = slots[c]
    return choice


def _overlap(a: np.ndarray, b: np.ndarray, margin: float) -> bool:
    return bool(np.all(a[0] - margin <= b[1]) and np.all(b[0] - margin <= a[1]))


class _Search:
    def __init__(self, kit: Kit, params: PreplanParams) -> None:
        self.kit = kit
        self.params = params
        self.instances = kit.instances()
        self.first_id: list[int] = []
        count = 0
        for part in kit.parts:
            self.first_id.append(count)
            count += part.count
        self.type_of = [kit.parts.index(inst.type) for inst in self.instances]
        self.fastener_bits = {f.name: 1 << k for k, f in enumerate(kit.fasteners)}
        self.counts = [f.count for f in kit.fasteners]
        self.local = [part_ends(part, self.fastener_bits) for part in kit.parts]
        self.collider = Collider(kit, params.flush_margin)
        self.best: _State | None = None
        self.best_penalty = math.inf
        self.closest: _State | None = None
        self.evaluated = 0
        self.nodes = 0
        self.solutions = 0
        self.exhausted = False

    # ---- search ----

    def run(self) -> None:
        root = 0
        pose = np.eye(4)
        ends = self.local[0].owned(root)
        next_index = tuple(1 if t == 0 else 0 for t in range(len(self.kit.parts)))
        bounds = self.collider.bounds(self.kit.parts[0].name, pose)
        state = _State(((root, pose, bounds),), next_index, ends, EMPTY_ENDS, (), (), 0.0)
        try:
            self.expand(state)
        except _Stop:
            self.exhausted = True

    def expand(self, state: _State) -> None:
        self.nodes += 1
        self.note_closest(state)
        all_placed = len(state.placed) == len(self.instances)
        if len(state.open_ends) == 0:
            if all_placed:
                self.solutions += 1
                if state.penalty < self.best_penalty - EPSILON:
                    self.best, self.best_penalty = state, state.penalty
            return
        if all_placed:
            return
        for candidate in self.candidates(state):
            if state.penalty + candidate.penalty >= self.best_penalty - EPSILON:
                break  # candidates come sorted by penalty: none after this can do better
            self.expand(self.apply(state, candidate))

    def note_closest(self, state: _State) -> None:
        if self.closest is None:
            self.closest = state
            return
        key = (len(state.placed), -len(state.open_ends))
        if key > (len(self.closest.placed), -len(self.closest.open_ends)):
            self.closest = state

    def candidates(self, state: _State) -> list[_Candidate]:
        ends = state.open_ends
        owner, hole = int(ends.owners[0]), int(ends.holes[0])
        targets = [i for i in range(len(ends)) if ends.owners[i] == owner and ends.holes[i] == hole]
        found: dict[tuple[object, ...], _Candidate] = {}
        for type_index, part in enumerate(self.kit.parts):
            if state.next_index[type_index] >= part.count:
                continue
            instance = self.first_id[type_index] + state.next_index[type_index]
            local = self.local[type_index]
            for b in range(len(local)):
                for a in targets:
                    if not ends.masks[a] & local.masks[b]:
                        continue
                    for candidate in self.join_candidates(state, a, type_index, instance, b):
                        kept = found.get(candidate.signature)
                        if kept is None or candidate.penalty < kept.penalty - EPSILON:
                            found[candidate.signature] = candidate
        return sorted(found.values(), key=lambda c: c.penalty)

    def join_candidates(self, state: _State, a: int, type_index: int, instance: int, b: int) -> list[_Candidate]:
        ends, local = state.open_ends, self.local[type_index]
        base = base_rotation(ends.directions[a], local.directions[b])
        axis = -ends.directions[a]
        first, fallback = candidate_spins(ends, a, local, b, base, self.params)
        results: list[_Candidate] = []
        for spins in (first, fallback):
            for spin in spins:
                pose = pose_for_spin(ends.positions[a], axis, base, local.positions[b], spin)
                candidate = self.evaluate(state, a, type_index, instance, pose)
                if candidate is not None:
                    results.append(candidate)
            if results:
                break
        return results

    # ---- validation ----

    def evaluate(self, state: _State, a: int, type_index: int, instance: int, pose: np.ndarray) -> _Candidate | None:
        self.evaluated += 1
        if self.evaluated > self.params.max_matings:
            raise _Stop
        p = self.params
        ends, local = state.open_ends, self.local[type_index]
        pairing = pair_holes(ends, local, pose, a, p)
        if pairing is None:
            return None
        pose = pairing.pose
        joins = self.new_joins(ends, local, instance, pairing)
        if assign_fasteners([j.mask for j in state.joins + joins], self.counts) is None:
            return None
        name = self.kit.parts[type_index].name
        bounds = self.collider.bounds(name, pose)
        penalty = self.alignment_penalty(pairing)
        for other, other_pose, other_bounds in state.placed:
            if not _overlap(bounds, other_bounds, 0.0):
                continue
            depth = self.collider.penetration(name, pose, self.type_name(other), other_pose)
            if depth > p.max_penetration:
                return None
            if depth > p.flush_margin:
                penalty += p.weight_penetration * depth / p.max_penetration
        used_a = {(int(ends.owners[i]), int(ends.holes[i])) for i, _ in pairing.pairs}
        used_b = {int(local.holes[j]) for _, j in pairing.pairs}
        keep_a = np.array([(int(o), int(h)) not in used_a for o, h in zip(ends.owners, ends.holes, strict=True)], dtype=bool)
        moved = local.moved(pose).owned(instance)
        keep_b = np.array([int(h) not in used_b for h in moved.holes], dtype=bool)
        access_a = [i for i in range(len(ends)) if not keep_a[i] and i not in {x for x, _ in pairing.pairs}]
        access_b = [j for j in range(len(moved)) if not keep_b[j] and j not in {y for _, y in pairing.pairs}]
        open_a, open_b = ends.take(keep_a), moved.take(keep_b)
        new_access = Ends.concat([ends.take(np.array(access_a, dtype=np.int64)), moved.take(np.array(access_b, dtype=np.int64))])
        # Holes of the subassembly (and open pass-through ends) against the new part ...
        near = self.probe(Ends.concat([open_a, state.access_ends, ends.take(np.array(access_a, dtype=np.int64))]), [(instance, pose, bounds)])
        if near is None:
            return None
        # ... and the new part's holes against the subassembly.
        near_b = self.probe(Ends.concat([open_b, moved.take(np.array(access_b, dtype=np.int64))]), list(state.placed))
        if near_b is None:
            return None
        penalty += near + near_b
        signature = self.signature(type_index, used_a, open_b, bounds)
        return _Candidate(
            instance,
            type_index,
            pose,
            bounds,
            joins,
            Ends.concat([open_a, open_b]),
            Ends.concat([state.access_ends, new_access]),
            penalty,
            signature,
        )

    def type_name(self, instance: int) -> str:
        return self.kit.parts[self.type_of[instance]].name

    def new_joins(self, ends: Ends, local: Ends, instance: int, pairing: Pairing) -> tuple[_Join, ...]:
        joins = []
        for (i, j), distance in zip(pairing.pairs, pairing.distances, strict=True):
            joins.append(
                _Join(
                    int(ends.owners[i]),
                    int(ends.holes[i]),
                    int(ends.kinds[i]),
                    instance,
                    int(local.holes[j]),
                    int(local.kinds[j]),
                    int(ends.masks[i] & local.masks[j]),
                    distance,
                )
            )
        return tuple(joins)

    def alignment_penalty(self, pairing: Pairing) -> float:
        p = self.params
        limit = math.radians(p.pair_angle_deg)
        total = sum(d / p.pair_distance + a / limit for d, a in zip(pairing.distances, pairing.angles, strict=True))
        return p.weight_alignment * total if total > 1e-6 else 0.0

    def probe(self, ends: Ends, parts: list[tuple[int, np.ndarray, np.ndarray]]) -> float | None:
        """Penalty for free hole ends near `parts`, or None when a part covers one."""
        p = self.params
        penalty = 0.0
        for k in range(len(ends)):
            radius = float(ends.radii[k])
            center = ends.positions[k] - ends.directions[k] * (radius + p.probe_gap)
            reach = radius + p.near_distance
            box = np.array([center - reach, center + reach])
            for other, other_pose, other_bounds in parts:
                if other == int(ends.owners[k]) or not _overlap(box, other_bounds, 0.0):
                    continue
                clearance = self.collider.clearance(self.type_name(other), other_pose, center, radius)
                if clearance <= 0.0:
                    return None
                if clearance < p.near_distance:
                    penalty += p.weight_near * (1.0 - clearance / p.near_distance)
        return penalty

    @staticmethod
    def signature(type_index: int, used_a: set[tuple[int, int]], open_b: Ends, bounds: np.ndarray) -> tuple[object, ...]:
        rows = np.round(np.hstack([open_b.positions, open_b.directions]), 4) + 0.0
        holes = tuple(sorted(tuple(float(v) for v in row) for row in rows))
        box = tuple(float(v) for v in (np.round(bounds, 4) + 0.0).ravel())
        return (type_index, tuple(sorted(used_a)), holes, box)

    def apply(self, state: _State, candidate: _Candidate) -> _State:
        next_index = list(state.next_index)
        next_index[candidate.type_index] += 1
        first_join = len(state.joins)
        join_ids = tuple(range(first_join, first_join + len(candidate.joins)))
        return _State(
            state.placed + ((candidate.instance, candidate.pose, candidate.bounds),),
            tuple(next_index),
            candidate.open_ends,
            candidate.access_ends,
            state.joins + candidate.joins,
            state.matings + ((candidate.instance, join_ids, candidate.penalty),),
            state.penalty + candidate.penalty,
        )

    # ---- results ----

    def stats(self) -> SearchStats:
        return SearchStats(self.evaluated, self.nodes, self.solutions, self.exhausted)

    def assembly(self, state: _State) -> Assembly:
        names = [inst.name for inst in self.instances]
        poses = {inst: pose for inst, pose, _ in state.placed}
        parts = tuple(
            PlacedPart(inst.name, inst.type.name, inst.index, clean(poses[k]))
            for k, inst in enumerate(self.instances)
        )
        choice = assign_fasteners([j.mask for j in state.joins], self.counts)
        assert choice is not None  # every accepted mating kept the assignment feasible
        fastener_names = [f.name for f in self.kit.fasteners]
        joins = tuple(
            Join(
                HoleRef(names[j.a_owner], j.a_hole, END_NAMES[j.a_kind]),
                HoleRef(names[j.b_owner], j.b_hole, END_NAMES[j.b_kind]),
                fastener_names[f],
                round(j.error, 9),
            )
            for j, f in zip(state.joins, choice, strict=True)
        )
        root = state.placed[0][0]
        matings = (Mating(names[root], (), 0.0),) + tuple(
            Mating(names[inst], ids, round(penalty, 9)) for inst, ids, penalty in state.matings
        )
        penalty = round(state.penalty, 9)
        return Assembly(self.kit, parts, joins, matings, round(len(joins) - penalty, 9), penalty)

    def failure(self) -> str:
        if self.exhausted:
            head = f"no plausible assembly found within the search budget ({self.params.max_matings} matings)"
        else:
            head = "no plausible assembly exists"
        state = self.closest
        if state is None:
            return head
        placed = {inst for inst, _, _ in state.placed}
        left = [inst.name for k, inst in enumerate(self.instances) if k not in placed]
        names = [inst.name for inst in self.instances]
        free = sorted({(int(o), int(h)) for o, h in zip(state.open_ends.owners, state.open_ends.holes, strict=True)})
        holes = [f"{names[o]} hole {h}" for o, h in free]
        parts = f"{len(placed)} of {len(self.instances)} parts attached"
        detail = f"; the closest subassembly has {parts}"
        if left:
            detail += f" ({', '.join(left[:4])}{', ...' if len(left) > 4 else ''} left over)"
        if holes:
            detail += f" and {len(holes)} holes unfilled ({', '.join(holes[:4])}{', ...' if len(holes) > 4 else ''})"
        return head + detail


def _static_failure(kit: Kit) -> str | None:
    """Reasons no search can succeed, found without searching."""
    total = sum(part.count for part in kit.parts)
    holes = sum(part.count * len(part.holes) for part in kit.parts)
    if total > 1:
        for part in kit.parts:
            if not part.holes:
                return f"no plausible assembly exists: part type '{part.name}' has no holes, so it cannot be attached"
    if holes % 2:
        return f"no plausible assembly exists: the kit has {holes} holes, an odd number cannot be filled in pairs"
    return None


def preplan(kit: Kit, params: PreplanParams | None = None) -> PreplanResult:
    """Find the best plausible assembly of `kit`: part poses in one frame, and the joins."""
    params = params or PreplanParams()
    search = _Search(kit, params)
    reason = _static_failure(kit)
    if reason is not None:
        return PreplanResult(None, search.stats(), reason)
    search.run()
    if search.best is None:
        return PreplanResult(None, search.stats(), search.failure())
    return PreplanResult(search.assembly(search.best), search.stats(), None)
