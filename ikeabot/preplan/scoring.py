"""Validating and scoring one proposed mating (paper, IV-C): fit it, reject it on deep
overlap, a covered hole or no fastener; else its penalty and its tie-break measures.

A mixin of `search._Search`, whose attributes (kit, params, collider, faces, points, local,
...) it reads; it holds no state of its own.
"""

from __future__ import annotations

import math
import time

import numpy as np

from ikeabot.preplan.contact import contact_area
from ikeabot.preplan.fasteners import assign_fasteners
from ikeabot.preplan.matching import Ends, Pairing, pair_holes
from ikeabot.preplan.ordering import _keys, _orphans, _outward
from ikeabot.preplan.square import square_pose
from ikeabot.preplan.state import _Candidate, _Join, _State, _Stop
from ikeabot.preplan.tolerance import JoinPoint, allowance, overlap_penalty

PARALLEL_COSINE = math.cos(math.radians(1.0))


class _Scoring:
    def margin(self, penalty: float) -> float:
        """Penalties closer than this (to `penalty`, the larger) tie: `tie_margin`, plus
        `tie_fraction` of the penalty, since hole residuals of real models add up as noise."""
        return self.params.tie_margin + self.params.tie_fraction * max(penalty, 0.0)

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
