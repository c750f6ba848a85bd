"""Depth-first search over plausible matings (paper, IV-C), validated and scored.

The search starts from the first part of the kit and grows one subassembly: at each step
it takes the first free hole of the subassembly (every hole must be filled in the end) and
tries every way a not-yet-placed part can fill it. Identical parts are interchangeable, so
only the first unplaced part of each type is tried; matings that leave the same geometry
(a symmetric part turned about its hole) are tried once. Each mating is validated:

- collision (coal): touching is fine, overlap up to its allowance (`tolerance.allowance`) costs
  a penalty, deeper overlap rejects the mating;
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

import numpy as np

from ikeabot.kit.model import Kit
from ikeabot.preplan.candidates import _Proposals
from ikeabot.preplan.collision import Collider
from ikeabot.preplan.congruence import shape_points
from ikeabot.preplan.contact import face_kinds, part_faces
from ikeabot.preplan.fasteners import assign_fasteners
from ikeabot.preplan.matching import EMPTY_ENDS, part_ends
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
from ikeabot.preplan.square import natural_axes, square_axes
from ikeabot.preplan.state import EPSILON, Progress, _Candidate, _State, _Stop

END_NAMES = ("entry", "exit")


class _Search(_Proposals):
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
