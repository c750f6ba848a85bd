"""The candidate matings of one step, in search order: every way an unplaced part can fill
the subassembly's first free hole, validated and scored, ties measured and numbered, turns
of a symmetric part that leave the same shape dropped.

A mixin of `search._Search` (through `scoring._Scoring`); it holds no state of its own.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ikeabot.preplan.congruence import hausdorff
from ikeabot.preplan.contact import aligning_spins
from ikeabot.preplan.matching import base_rotation, candidate_spins, pose_for_spin
from ikeabot.preplan.ordering import _same_ends, _tie_groups, _with_ties
from ikeabot.preplan.scoring import _Scoring
from ikeabot.preplan.state import EPSILON, _Candidate, _State


class _Proposals(_Scoring):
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
