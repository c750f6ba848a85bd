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
import time
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import linear_sum_assignment

from ikeabot.kit.model import Kit
from ikeabot.preplan.collision import Collider
from ikeabot.preplan.congruence import hausdorff, shape_points
from ikeabot.preplan.contact import aligning_spins, contact_area, face_kinds, part_faces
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
    SearchStats,
)
from ikeabot.preplan.rigid import clean
from ikeabot.preplan.square import square_axes, square_pose
from ikeabot.preplan.tolerance import JoinPoint, allowance, overlap_penalty

EPSILON = 1e-9
PARALLEL_COSINE = math.cos(math.radians(1.0))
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
    instances: tuple[int, ...]  # placed part instances, in placement order
    poses: tuple[np.ndarray, ...]  # their poses
    bounds: np.ndarray  # their world bounding boxes, (n, 2, 3)
    next_index: tuple[int, ...]  # per part type: the first instance not yet placed
    open_ends: Ends  # ends of holes still free, in placement and hole order
    access_ends: Ends  # the far ends of pass-through holes in use: must stay uncovered
    joins: tuple[_Join, ...]
    matings: tuple[tuple[int, tuple[int, ...], float], ...]
    penalty: float
    key: tuple[object, ...] = ()  # the signatures of its matings: identifies the state
    ties: tuple[tuple[np.ndarray, ...], ...] = ()  # per mating, its tied alternatives
    aligned: int = 0  # faces lined up with the part each joined, summed over the matings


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
    orphans: int  # free holes of the new part in the plane of a hole it joined: a partial fit
    signature: tuple[object, ...]
    contact: float = 0.0  # face area (m^2) lying flush against the placed parts
    spread: float = 0.0  # compactness of the subassembly with this part (`_Search.spread`)
    ties: tuple[np.ndarray, ...] = ()  # poses of other matings of its step that tie with it
    bucket: int = 0  # its tie group: penalties within the tie margin of the group's least
    aligned: int = 0  # faces parallel to a face of the part it joins (squarely built)
    contact_rank: int = 0  # contact in tenths of the best contact among its ties
    against: int = 0  # its joins at the entry end of a pass-through hole (`_Search.against`)
    outward: int = 0  # its free holes facing away from the subassembly (`_outward`)

    def order(self) -> tuple[float, int, int, int, float, int, int, int, float, float]:
        """Search order: lower penalty first (to within the tie margin), then whole hole
        patterns, then more joins, then more free holes to build on (a part that carries
        the build on before one that ends it), then more face contact, then fewer free holes
        facing out of the subassembly (a leg turned so its rail holes face the other legs),
        then faces lined up with the part it joins, then fewer fasteners driven against their
        hole, then a more compact subassembly."""
        return (
            self.bucket,
            self.orphans,
            -len(self.joins),
            -len(self.open_ends),
            -self.contact_rank,
            self.outward,
            -self.aligned,
            self.against,
            round(self.spread, 6),
            round(self.penalty, 9),
        )

    def step(self) -> tuple[object, ...]:
        """Matings of one step that differ only in turn or side share this."""
        holes = tuple(sorted({(j.a_owner, j.a_hole) for j in self.joins}))
        return (self.type_index, holes, self.order()[:3])

    def ties_with(self, other: _Candidate) -> bool:
        """Equal to within the tie margin, 5 % of face contact and 1 % of compactness."""
        contact = max(self.contact, other.contact)
        spread = max(self.spread, other.spread)
        return (
            abs(self.contact - other.contact) <= 0.05 * contact
            and abs(self.spread - other.spread) <= 0.01 * spread
        )


class _Stop(Exception):
    """The evaluation budget or the time ran out."""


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


Progress = Callable[[int, int, bool], None]  # (matings evaluated, budget, found one yet)


def _with_ties(candidates: list[_Candidate]) -> list[_Candidate]:
    """Note on each candidate the other matings of its step that tie with it in every way."""
    steps: dict[tuple[object, ...], list[_Candidate]] = {}
    for candidate in candidates:
        steps.setdefault(candidate.step(), []).append(candidate)
    if all(len(group) == 1 for group in steps.values()):
        return candidates
    out = []
    for candidate in candidates:
        group = steps[candidate.step()]
        ties = tuple(
            other.pose for other in group if other is not candidate and candidate.ties_with(other)
        )
        out.append(replace(candidate, ties=ties) if ties else candidate)
    return out


def _tie_groups(candidates: list[_Candidate], margin: Callable[[float], float]) -> list[_Candidate]:
    """Number the candidates' tie groups: in penalty order, a group takes every candidate
    within `margin(penalty)` of its cheapest."""
    out: list[_Candidate] = []
    group, start = -1, -math.inf
    for candidate in sorted(candidates, key=lambda c: round(c.penalty, 9)):
        if candidate.penalty > start + margin(candidate.penalty):
            group, start = group + 1, candidate.penalty
        out.append(replace(candidate, bucket=group))
    return out


def _same_ends(a: Ends, b: Ends, tol: float) -> bool:
    """Whether two sets of free hole ends lie within `tol` of each other, pointing alike."""
    if len(a) == 0:
        return True
    gaps = np.linalg.norm(a.positions[:, None, :] - b.positions[None, :, :], axis=2)
    alike = (a.directions @ b.directions.T > 0.99) & (gaps <= tol)
    return bool(alike.any(axis=1).all() and alike.any(axis=0).all())


def _keys(ends: Ends) -> np.ndarray:
    """One integer per (owner, hole): the identity of a hole, whichever end."""
    return ends.owners * 100_000 + ends.holes


class _Search:
    def __init__(self, kit: Kit, params: PreplanParams, progress: Progress | None = None) -> None:
        self.kit = kit
        self.params = params
        self.progress = progress
        self.deadline = math.inf if params.timeout is None else time.monotonic() + params.timeout
        self.stop_reason = ""
        self.faces = [part_faces(part) for part in kit.parts]
        self.points = [shape_points(part) for part in kit.parts]
        self.axes = natural_axes(self.points[0])
        natural = [natural_axes(points) for points in self.points]
        self.box_axes = [
            square_axes(part, axes) for part, axes in zip(kit.parts, natural, strict=True)
        ]
        self.face_kinds = [
            face_kinds(part, axes, points, params.end_face_fraction)
            for part, axes, points in zip(kit.parts, natural, self.points, strict=True)
        ]
        self.through = [
            tuple(hole.pass_through is not None for hole in part.holes) for part in kit.parts
        ]
        self.cache: dict[tuple[object, ...], list[_Candidate]] = {}
        self.budget = params.beam_matings if params.beam_width > 0 else params.max_matings
        self.beam_states = 0
        self.tiebreaks: dict[int, tuple[_State, tuple[float, float]]] = {}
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
        self.hole_masks = [
            tuple(int(m) for m in np.unique(np.stack([ends.holes, ends.masks]), axis=1)[1])
            for ends in self.local
        ]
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
        """A beam search for a good assembly fast, then the exact depth-first search.

        The depth-first search starts with the beam's assembly as its bound (loosened by a
        hair, so that among equals its own first find wins, as without the beam): it proves
        the best or finds it. When the budget or time runs out, the best so far stands.
        """
        root = 0
        pose = np.eye(4)
        ends = self.local[0].owned(root)
        next_index = tuple(1 if t == 0 else 0 for t in range(len(self.kit.parts)))
        bounds = self.collider.bounds(self.kit.parts[0].name, pose)[None]
        state = _State((root,), (pose,), bounds, next_index, ends, EMPTY_ENDS, (), (), 0.0)
        try:
            if self.params.beam_width > 0:
                self.beam(state)
                self.budget = self.evaluated + self.params.max_matings  # the beam's are free
            self.expand(state)
        except _Stop:
            self.exhausted = True

    def beam(self, root: _State) -> None:
        """Keep the `beam_width` cheapest subassemblies of each size; grow them all."""
        level = [root]
        while level:
            children: list[tuple[tuple[object, ...], _State]] = []
            for state in level:
                self.beam_states += 1
                self.note_closest(state)
                if self.finished(state) or len(state.instances) == len(self.instances):
                    continue
                candidates = self.candidates(state)
                self.cache[state.key] = candidates
                for candidate in candidates:
                    children.append((candidate, self.apply(state, candidate)))
            # Rank by the subassembly's penalty (a bound on its assembly's: penalties only add,
            # and every assembly has the same joins, one per two holes), ties (within the
            # margin) by more joins (one mating that closes a cycle of six joins beats one
            # of two), then by the keys below. A subassembly with no free hole left, but
            # parts left over, is dead.
            children = [
                (c, child)
                for c, child in children
                if len(child.open_ends) or len(child.instances) == len(self.instances)
            ]
            children.sort(key=lambda item: (round(item[1].penalty, 9), -len(item[1].joins)))
            ranked, group, start = [], -1, -math.inf
            for candidate, child in children:
                if child.penalty > start + self.margin(child.penalty):
                    group, start = group + 1, child.penalty
                # The mating's own keys, then the whole subassembly's: squareness, fastener
                # direction and compactness summed over every mating, so that a child of a
                # better parent comes first among equal last steps.
                ranked.append(
                    (
                        (
                            group,
                            -len(child.joins),
                            candidate.orphans,
                            -len(candidate.joins),
                            -len(child.open_ends),  # a part that brings holes to build on
                            candidate.order()[4],
                            candidate.outward,
                            -child.aligned,
                            self.against(child),
                            round(self.spread(child.instances, child.poses), 6),
                            round(child.penalty, 9),
                        ),
                        child,
                    )
                )
            ranked.sort(key=lambda item: item[0])
            level = self.diverse([child for _, child in ranked])

    def bound(self, last: bool = False) -> float:
        """Branches whose penalty reaches this are pruned: the best's; for the mating that
        completes an assembly, the best's plus its tie margin, so that a tie the tie-breaks
        prefer (a side panel upright, not turned end for end and a hair better fitted) is
        still compared. (Exploring every tie higher up would walk the turns of every leg.)"""
        if self.best is None:
            return math.inf
        if last:
            return self.best_penalty + self.margin(self.best_penalty)
        return self.best_penalty - EPSILON

    def margin(self, penalty: float) -> float:
        """Penalties closer than this (to `penalty`, the larger) tie: `tie_margin`, plus
        `tie_fraction` of the penalty, since hole residuals of real models add up as noise."""
        return self.params.tie_margin + self.params.tie_fraction * max(penalty, 0.0)

    def diverse(self, ranked: list[_State]) -> list[_State]:
        """The beam's next level: `beam_width` states, taken in rank order from each build
        order (the part types in placement order) in turn, so that one kind of build that
        looks best early (two side panels doweled face to face) cannot crowd out the rest."""
        lineages: dict[tuple[int, ...], list[_State]] = {}
        for state in ranked:
            lineages.setdefault(tuple(self.type_of[k] for k in state.instances), []).append(state)
        level: list[_State] = []
        depth = 0
        while len(level) < min(self.params.beam_width, len(ranked)):
            for states in lineages.values():
                if depth < len(states) and len(level) < self.params.beam_width:
                    level.append(states[depth])
            depth += 1
        return level

    def finished(self, state: _State, count: bool = True) -> bool:
        """True for a whole assembly (noted if best); a state with no free hole ends a branch."""
        if len(state.open_ends) != 0:
            return False
        if len(state.instances) == len(self.instances):
            self.solutions += count
            if self.better(state):
                self.best, self.best_penalty = state, state.penalty
        return True

    def better(self, state: _State) -> bool:
        """Whether a whole assembly beats the best so far: a lower penalty, or a tie (within
        `tie_margin`) broken by more face contact (by 5 %), then more faces lined up, then
        fewer fasteners driven against their holes' direction, then compactness (by 0.1 %),
        then the lower penalty; among equals the first found stays."""
        if self.best is None:
            return True
        margin = self.margin(max(state.penalty, self.best_penalty))
        if state.penalty < self.best_penalty - margin:
            return True
        if state.penalty > self.best_penalty + margin:
            return False
        contact, spread = self.compactness(state)
        best_contact, best_spread = self.compactness(self.best)
        if abs(contact - best_contact) > 0.05 * max(contact, best_contact):
            return contact > best_contact
        if state.aligned != self.best.aligned:
            return state.aligned > self.best.aligned
        against, best_against = self.against(state), self.against(self.best)
        if against != best_against:
            return against < best_against
        if abs(spread - best_spread) > 0.001 * max(spread, best_spread):
            return spread < best_spread
        return state.penalty < self.best_penalty - EPSILON

    def against(self, state: _State) -> int:
        """Joins at the entry end of a pass-through hole: a fastener driven in from the
        exit, against the hole's direction (the kit gives a hole where its fastener goes in)."""
        return self.against_joins(state.joins)

    def against_joins(self, joins: tuple[_Join, ...]) -> int:
        count = 0
        for join in joins:
            for owner, hole, kind in (
                (join.a_owner, join.a_hole, join.a_kind),
                (join.b_owner, join.b_hole, join.b_kind),
            ):
                count += kind == 0 and self.through[self.type_of[owner]][hole]
        return count

    def compactness(self, state: _State) -> tuple[float, float]:
        """(face contact between all parts, volume of the bounding box), cached per state."""
        cached = self.tiebreaks.get(id(state))
        if cached is not None and cached[0] is state:
            return cached[1]
        gap = self.params.contact_gap
        faces = [
            self.faces[self.type_of[k]].moved(pose)
            for k, pose in zip(state.instances, state.poses, strict=True)
        ]
        low, high = state.bounds[:, 0], state.bounds[:, 1]
        area = 0.0
        for i in range(len(faces)):
            near = np.all(low[i] - gap <= high[i + 1 :], axis=1) & np.all(
                low[i + 1 :] <= high[i] + gap, axis=1
            )
            for j in np.flatnonzero(near) + i + 1:
                area += contact_area(faces[i], faces[j], gap) + contact_area(
                    faces[j], faces[i], gap
                )
        value = (area, self.spread(state.instances, state.poses))
        self.tiebreaks[id(state)] = (state, value)
        return value

    def expand(self, state: _State) -> None:
        self.nodes += 1
        self.note_closest(state)
        if self.finished(state) or len(state.instances) == len(self.instances):
            return
        candidates = self.cache.pop(state.key, None)
        if candidates is None:
            candidates = self.candidates(state)
        last = len(state.instances) + 1 == len(self.instances)
        for candidate in candidates:
            if state.penalty + candidate.penalty >= self.bound(last):
                continue  # cannot do better than the best found
            self.expand(self.apply(state, candidate))

    def note_closest(self, state: _State) -> None:
        if self.closest is None:
            self.closest = state
            return
        key = (len(state.instances), -len(state.open_ends))
        if key > (len(self.closest.instances), -len(self.closest.open_ends)):
            self.closest = state

    def candidates(self, state: _State) -> list[_Candidate]:
        ends = state.open_ends
        # The first free hole, in placement order: any choice is complete (every hole must be
        # filled in the end), and filling the oldest parts first closes cycles in one mating.
        owner, hole = int(ends.owners[0]), int(ends.holes[0])
        targets = [i for i in range(len(ends)) if ends.owners[i] == owner and ends.holes[i] == hole]
        # A pass-through fastener is driven in along the hole's direction: try the exit first.
        targets.sort(key=lambda i: -int(ends.kinds[i]))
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
        kept = [c for c in found.values() if self.completable(state, c)]
        grouped = _tie_groups(kept, self.margin)
        measured = self.break_ties(state, grouped)
        return _with_ties(self.distinct(sorted(measured, key=_Candidate.order)))

    def completable(self, state: _State, candidate: _Candidate) -> bool:
        """Whether the parts left have holes enough to fill every free hole after the mating:
        a free hole can only be filled by a part placed later (two placed parts' holes that
        meet were joined when the second came), so for every fastener set M, the free holes
        taking only fasteners in M are at most the holes left that take one of M. (A side
        joined by its end across the other side's face, its shelf holes then free, fails.)"""
        ends = candidate.open_ends
        free: dict[tuple[int, int], int] = {}
        for owner, hole, mask in zip(ends.owners, ends.holes, ends.masks, strict=True):
            free[(int(owner), int(hole))] = int(mask)
        left = [
            part.count - state.next_index[t] - (t == candidate.type_index)
            for t, part in enumerate(self.kit.parts)
        ]
        masks = list(free.values())
        if len(masks) > sum(n * len(h) for n, h in zip(left, self.hole_masks, strict=True)):
            return False
        for group in set(masks):
            needed = sum(1 for m in masks if m & ~group == 0)
            available = sum(
                n * sum(1 for h in holes if h & group)
                for n, holes in zip(left, self.hole_masks, strict=True)
            )
            if needed > available:
                return False
        return True

    def distinct(self, candidates: list[_Candidate]) -> list[_Candidate]:
        """Drop matings that leave the same shape as a better one, within CAD noise.

        A symmetric part turned (a shelf end for end) whose geometry differs by a millimetre
        is the same mating; without this its turns multiply the search.
        """
        tol = self.params.congruence_distance
        kept: list[_Candidate] = []
        clouds: list[np.ndarray] = []
        for candidate in candidates:
            points = self.points[candidate.type_index]
            cloud = points @ candidate.pose[:3, :3].T + candidate.pose[:3, 3]
            same = False
            for other, other_cloud in zip(kept, clouds, strict=True):
                if (
                    other.type_index == candidate.type_index
                    and other.signature[1] == candidate.signature[1]
                    and len(other.open_ends) == len(candidate.open_ends)
                    # Boxes apart by more than tol: so are the clouds (a cheap lower bound).
                    and np.abs(cloud.min(axis=0) - other_cloud.min(axis=0)).max() <= tol
                    and np.abs(cloud.max(axis=0) - other_cloud.max(axis=0)).max() <= tol
                    and hausdorff(cloud, other_cloud) <= tol
                    and _same_ends(other.open_ends, candidate.open_ends, tol)
                ):
                    same = True
                    break
            if not same:
                kept.append(candidate)
                clouds.append(cloud)
        return kept

    def break_ties(self, state: _State, candidates: list[_Candidate]) -> list[_Candidate]:
        """Measure face contact and compactness where the score alone ties candidates."""
        keys = [c.order()[:3] for c in candidates]
        out = []
        for candidate, key in zip(candidates, keys, strict=True):
            if keys.count(key) > 1:
                contact, spread = self.contact(
                    state, candidate.type_index, candidate.pose, candidate.bounds
                )
                candidate = replace(candidate, contact=contact, spread=spread)
            out.append(candidate)
        # Contact counts in steps of a tenth of the group's best: sampling noise does not.
        best: dict[tuple[object, ...], float] = {}
        for candidate, key in zip(out, keys, strict=True):
            best[key] = max(best.get(key, 0.0), candidate.contact)
        return [
            replace(c, contact_rank=round(c.contact / (0.1 * best[k]))) if best[k] > 0 else c
            for c, k in zip(out, keys, strict=True)
        ]

    def join_candidates(
        self, state: _State, a: int, type_index: int, instance: int, b: int
    ) -> list[_Candidate]:
        ends, local = state.open_ends, self.local[type_index]
        base = base_rotation(ends.directions[a], local.directions[b])
        axis = -ends.directions[a]
        anchor = state.instances.index(int(ends.owners[a]))
        fixed = self.faces[self.type_of[state.instances[anchor]]].moved(state.poses[anchor])
        moving = self.faces[type_index].normals @ base.T
        flush = aligning_spins(axis, moving, fixed.normals, self.params.square_angle_deg)
        first, fallback = candidate_spins(ends, a, local, b, base, self.params, flush)
        results: list[_Candidate] = []
        for spins in (first, fallback):
            for spin in spins:
                pose = pose_for_spin(ends.positions[a], axis, base, local.positions[b], spin)
                candidate = self.evaluate(state, a, type_index, instance, pose, b)
                if candidate is not None:
                    results.append(candidate)
            if results:
                break
        return results

    # ---- validation ----

    def evaluate(
        self, state: _State, a: int, type_index: int, instance: int, pose: np.ndarray, b: int
    ) -> _Candidate | None:
        """Fit, validate and score one proposed pose of `instance`; None when it is rejected."""
        self.evaluated += 1
        if self.evaluated > self.budget:
            self.stop_reason = f"the search budget ({self.budget} matings) ran out"
            raise _Stop
        if self.evaluated % 64 == 0:
            if time.monotonic() > self.deadline:
                self.stop_reason = f"the search timed out after {self.params.timeout:g} s"
                raise _Stop
            if self.progress is not None:
                self.progress(self.evaluated, self.budget, self.best is not None)
        p = self.params
        name = self.kit.parts[type_index].name
        # Fitting moves a part by at most about the pairing tolerance, so a pose that is
        # already deep in another part is hopeless: reject it before fitting.
        slack = 2 * p.pair_distance
        ends, local = state.open_ends, self.local[type_index]
        anchor = (JoinPoint(int(ends.owners[a]), ends.positions[a], ends.directions[a]),)
        if self.collision_penalty(state, name, pose, anchor, slack) is None:
            return None
        owner = int(ends.owners[a])
        anchor_pose = state.poses[state.instances.index(owner)]
        anchor_axes, axes = self.box_axes[self.type_of[owner]], self.box_axes[type_index]
        max_angle = math.radians(p.square_angle_deg)

        hole_axes = (ends.directions[a], local.directions[b])

        def settle(moving: np.ndarray, pivot: np.ndarray) -> np.ndarray:
            return square_pose(moving, anchor_pose, anchor_axes, axes, pivot, max_angle, hole_axes)

        pairing = pair_holes(ends, local, pose, a, p, b, settle)
        if pairing is None:
            return None
        joins = self.new_joins(ends, local, instance, pairing)
        if assign_fasteners([j.mask for j in state.joins + joins], self.counts) is None:
            return None
        pose = pairing.pose
        join_points = tuple(
            JoinPoint(int(ends.owners[i]), ends.positions[i], ends.directions[i])
            for i, _ in pairing.pairs
        )
        collision = self.collision_penalty(state, name, pose, join_points, 0.0)
        if collision is None:
            return None
        bounds = self.collider.bounds(name, pose)
        moved = local.moved(pose).owned(instance)
        paired_a = np.array([i for i, _ in pairing.pairs], dtype=np.int64)
        paired_b = np.array([j for _, j in pairing.pairs], dtype=np.int64)
        used_a = np.isin(_keys(ends), _keys(ends.take(paired_a)))
        used_b = np.isin(moved.holes, moved.holes[paired_b])
        # The far end of a pass-through hole just used stays open to drive the fastener in.
        access_a = used_a.copy()
        access_a[paired_a] = False
        access_b = used_b.copy()
        access_b[paired_b] = False
        open_a, open_b = ends.take(~used_a), moved.take(~used_b)
        new_access = Ends.concat([ends.take(access_a), moved.take(access_b)])
        # Free holes of the subassembly against the new part, and the new part's against it.
        near_a = self.probe(
            Ends.concat([open_a, state.access_ends, ends.take(access_a)]),
            (instance,),
            (pose,),
            bounds[None],
        )
        if near_a is None:
            return None
        near_b = self.probe(
            Ends.concat([open_b, moved.take(access_b)]), state.instances, state.poses, state.bounds
        )
        if near_b is None:
            return None
        used = sorted({(int(ends.owners[i]), int(ends.holes[i])) for i in paired_a})
        penalty = (
            self.alignment_penalty(pairing) + collision + near_a + near_b + self.odd_joins(joins)
        )
        return _Candidate(
            instance,
            type_index,
            pose,
            bounds,
            joins,
            Ends.concat([open_a, open_b]),
            Ends.concat([state.access_ends, new_access]),
            penalty,
            _orphans(open_b, moved.take(paired_b), p),
            self.signature(type_index, used, open_b, bounds),
            aligned=self.aligned(state, int(ends.owners[a]), type_index, pose),
            against=self.against_joins(joins),
            outward=_outward(open_b, np.concatenate([state.bounds, bounds[None]])),
        )

    def aligned(self, state: _State, owner: int, type_index: int, pose: np.ndarray) -> int:
        """How many faces of the placed part are parallel to a face of the part `owner`."""
        k = state.instances.index(owner)
        fixed = self.faces[self.type_of[owner]].normals @ state.poses[k][:3, :3].T
        moving = self.faces[type_index].normals @ pose[:3, :3].T
        return int(np.count_nonzero(np.abs(moving @ fixed.T).max(axis=1) > PARALLEL_COSINE))

    def contact(
        self, state: _State, type_index: int, pose: np.ndarray, bounds: np.ndarray
    ) -> tuple[float, float]:
        """(face contact with the placed parts, bounding volume of the subassembly with it)."""
        gap = self.params.contact_gap
        near = np.all(bounds[0] - gap <= state.bounds[:, 1], axis=1) & np.all(
            state.bounds[:, 0] <= bounds[1] + gap, axis=1
        )
        faces = self.faces[type_index].moved(pose)
        area = 0.0
        for k in np.flatnonzero(near):
            other = self.faces[self.type_of[state.instances[k]]].moved(state.poses[k])
            area += contact_area(faces, other, gap)
        spread = self.spread((*state.instances, self.first_id[type_index]), (*state.poses, pose))
        return area, spread

    def spread(self, instances: tuple[int, ...], poses: tuple[np.ndarray, ...]) -> float:
        """Compactness, whatever the kit's frames: the volume (m^3) of the box around the
        parts' sampled solids, square to the base part's own axes (its tightest box). A part
        turned out of line, shifted past its neighbours, or a panel turned end for end (whose
        holes fit, but whose ends no longer line up with its neighbours') grows it."""
        rotation = np.vstack(
            [
                self.points[self.type_of[k]] @ (self.axes @ pose[:3, :3]).T
                + self.axes @ pose[:3, 3]
                for k, pose in zip(instances, poses, strict=True)
            ]
        )
        return float(np.prod(np.ptp(rotation, axis=0)))

    def collision_penalty(
        self,
        state: _State,
        name: str,
        pose: np.ndarray,
        joins: tuple[JoinPoint, ...],
        slack: float,
    ) -> float | None:
        """Penalty for overlapping the placed parts, or None when an overlap is too deep.

        Each overlap is judged against its own allowance (`tolerance.allowance`): relative to
        the thinner part, larger near a join between the two; `slack` widens it (before fitting).
        """
        p = self.params
        bounds = self.collider.bounds(name, pose)
        near = np.all(bounds[0] <= state.bounds[:, 1], axis=1) & np.all(
            state.bounds[:, 0] <= bounds[1], axis=1
        )
        penalty = 0.0
        for k in np.flatnonzero(near):
            other = state.instances[k]
            other_name = self.type_name(other)
            overlap = self.collider.penetration(name, pose, other_name, state.poses[k])
            if overlap.depth <= p.flush_margin:
                continue
            thinner = min(self.collider.thickness(name), self.collider.thickness(other_name))
            mine = tuple(j for j in joins if j.owner == other)
            allowed = allowance(p, thinner, overlap, mine)
            if overlap.depth > allowed.limit + slack:
                return None
            penalty += overlap_penalty(p, overlap.depth, allowed)
        return penalty

    def type_name(self, instance: int) -> str:
        return self.kit.parts[self.type_of[instance]].name

    def new_joins(
        self, ends: Ends, local: Ends, instance: int, pairing: Pairing
    ) -> tuple[_Join, ...]:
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

    def odd_joins(self, joins: tuple[_Join, ...]) -> float:
        """Penalty for joins of two end faces (boards butted end to end, held by nothing but
        their dowels) or of two broad faces (two panels doubled face to face): furniture
        joins an end into a face (`contact.face_kinds`)."""
        count = 0
        for j in joins:
            kind = self.face_kinds[self.type_of[j.a_owner]][j.a_hole]
            count += kind != 0 and kind == self.face_kinds[self.type_of[j.b_owner]][j.b_hole]
        return self.params.weight_odd_join * count

    def alignment_penalty(self, pairing: Pairing) -> float:
        p = self.params
        limit = math.radians(p.pair_angle_deg)
        noise = math.radians(p.angle_noise_deg)
        total = sum(
            max(0.0, d - p.join_noise) / p.pair_distance + max(0.0, a - noise) / limit
            for d, a in zip(pairing.distances, pairing.angles, strict=True)
        )
        return p.weight_alignment * total if total > 1e-6 else 0.0

    def probe(
        self,
        ends: Ends,
        instances: tuple[int, ...],
        poses: tuple[np.ndarray, ...],
        bounds: np.ndarray,
    ) -> float | None:
        """Penalty for free hole ends near the given parts, or None when a part covers one.

        The probe is a ball of the hole's radius floating just off the surface over the hole.
        """
        p = self.params
        if len(ends) == 0 or len(instances) == 0:
            return 0.0
        centers = ends.positions - ends.directions * (ends.radii + p.probe_gap)[:, None]
        reach = (ends.radii + p.near_distance)[:, None]
        low, high = centers - reach, centers + reach
        near = np.all(low[:, None, :] <= bounds[None, :, 1], axis=2) & np.all(
            bounds[None, :, 0] <= high[:, None, :], axis=2
        )
        near &= ends.owners[:, None] != np.asarray(instances)[None, :]
        penalty = 0.0
        for k, m in zip(*np.nonzero(near), strict=True):
            other = instances[m]
            clearance = self.collider.clearance(
                self.type_name(other), poses[m], centers[k], float(ends.radii[k])
            )
            if clearance <= 0.0:
                return None
            if clearance < p.near_distance:
                penalty += p.weight_near * (1.0 - clearance / p.near_distance)
        return penalty

    @staticmethod
    def signature(
        type_index: int, used_a: list[tuple[int, int]], open_b: Ends, bounds: np.ndarray
    ) -> tuple[object, ...]:
        rows = np.round(np.hstack([open_b.positions, open_b.directions]), 4) + 0.0
        holes = tuple(sorted(tuple(float(v) for v in row) for row in rows))
        box = tuple(float(v) for v in (np.round(bounds, 4) + 0.0).ravel())
        return (type_index, tuple(used_a), holes, box)

    def apply(self, state: _State, candidate: _Candidate) -> _State:
        next_index = list(state.next_index)
        next_index[candidate.type_index] += 1
        first_join = len(state.joins)
        join_ids = tuple(range(first_join, first_join + len(candidate.joins)))
        return _State(
            state.instances + (candidate.instance,),
            state.poses + (candidate.pose,),
            np.concatenate([state.bounds, candidate.bounds[None]]),
            tuple(next_index),
            candidate.open_ends,
            candidate.access_ends,
            state.joins + candidate.joins,
            state.matings + ((candidate.instance, join_ids, candidate.penalty),),
            state.penalty + candidate.penalty,
            state.key + (candidate.signature,),
            state.ties + (candidate.ties,),
            state.aligned + candidate.aligned,
        )

    # ---- results ----

    def stats(self) -> SearchStats:
        return SearchStats(
            self.evaluated, self.nodes, self.solutions, self.exhausted, self.beam_states
        )

    def assembly(self, state: _State) -> Assembly:
        names = [inst.name for inst in self.instances]
        poses = dict(zip(state.instances, state.poses, strict=True))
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
        root = state.instances[0]
        matings = (Mating(names[root], (), 0.0),) + tuple(
            Mating(names[inst], ids, round(penalty, 9)) for inst, ids, penalty in state.matings
        )
        penalty = round(state.penalty, 9)
        return Assembly(self.kit, parts, joins, matings, round(len(joins) - penalty, 9), penalty)

    def failure(self) -> str:
        if self.exhausted and self.stop_reason.startswith("the search timed out"):
            head = f"no plausible assembly found: {self.stop_reason}"
        elif self.exhausted:
            head = f"no plausible assembly found within the search budget ({self.params.max_matings} matings)"
        else:
            head = "no plausible assembly exists"
        state = self.closest
        if state is None:
            return head
        placed = set(state.instances)
        left = [inst.name for k, inst in enumerate(self.instances) if k not in placed]
        names = [inst.name for inst in self.instances]
        free = sorted(
            {
                (int(o), int(h))
                for o, h in zip(state.open_ends.owners, state.open_ends.holes, strict=True)
            }
        )
        holes = [f"{names[o]} hole {h}" for o, h in free]
        parts = f"{len(placed)} of {len(self.instances)} parts attached"
        detail = f"; the closest subassembly has {parts}"
        if left:
            detail += f" ({', '.join(left[:4])}{', ...' if len(left) > 4 else ''} left over)"
        if holes:
            detail += f" and {len(holes)} holes unfilled ({', '.join(holes[:4])}{', ...' if len(holes) > 4 else ''})"
        return head + detail


def natural_axes(points: np.ndarray) -> np.ndarray:
    """The rotation (3x3) taking a part's frame to the axes of its tightest box (trimesh's
    oriented bounds): the axes the furniture is built square to, whatever frame it was drawn in."""
    from trimesh.bounds import oriented_bounds  # trimesh is slow to import

    try:
        to_origin, _extents = oriented_bounds(points)
    except Exception:  # noqa: BLE001 - too few or degenerate points: keep the part's frame
        return np.eye(3)
    return np.asarray(to_origin, dtype=float)[:3, :3]


def _outward(free: Ends, bounds: np.ndarray) -> int:
    """How many of the free ends face away from the centre of the subassembly's bounding
    box (`bounds`, (n, 2, 3)): a part attached there would grow the build outward."""
    if len(free) == 0:
        return 0
    centre = (bounds[:, 0].min(axis=0) + bounds[:, 1].max(axis=0)) / 2
    facing = np.einsum("ij,ij->i", -free.directions, centre - free.positions)
    return int(np.count_nonzero(facing < 0.0))


def _orphans(free: Ends, paired: Ends, params: PreplanParams) -> int:
    """Free ends facing the same way as, and in the plane of, an end just joined."""
    if len(free) == 0:
        return 0
    cos_limit = math.cos(math.radians(params.pair_angle_deg))
    same_way = free.directions @ paired.directions.T > cos_limit
    offsets = free.positions[:, None, :] - paired.positions[None, :, :]
    in_plane = np.abs(np.einsum("ijk,jk->ij", offsets, paired.directions)) < params.pair_distance
    return int(np.count_nonzero((same_way & in_plane).any(axis=1)))
