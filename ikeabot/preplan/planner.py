"""`preplan(kit)`: checks, congruent classes, the search, and what the output should say."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from ikeabot.kit.model import Kit
from ikeabot.preplan.base import base_first
from ikeabot.preplan.checks import static_failure
from ikeabot.preplan.congruence import PartClass, find_classes, hausdorff, merged_kit, shape_points
from ikeabot.preplan.model import PreplanParams, PreplanResult
from ikeabot.preplan.refine import axes_off_square, refine_poses
from ikeabot.preplan.search import _Search
from ikeabot.preplan.state import Progress, _State
from ikeabot.problems import EXIT_OK, Problem


def _note(message: str, where: str = "") -> Problem:
    return Problem(message, where, "note", EXIT_OK)


def preplan(
    kit: Kit, params: PreplanParams | None = None, progress: Progress | None = None
) -> PreplanResult:
    """Find the best plausible assembly of `kit`: part poses in one frame, and the joins.

    `progress(evaluated, budget, found)` is called now and then during the search.
    """
    params = params or PreplanParams()
    listed = kit.parts[0].name
    kit = base_first(kit)
    reason = static_failure(kit)
    if reason is not None:
        return PreplanResult(None, _Search(kit, params).stats(), reason)
    classes = find_classes(kit, params.ambiguity_distance)
    searched = merged_kit(kit, classes)
    notes = [_note(c.describe(), kit.path.name) for c in classes]
    if kit.parts[0].name != listed:
        notes.append(
            _note(
                f"base part: built on `{kit.parts[0].name}`, not on `{listed}` listed first "
                "(its parts have one hole each)",
                kit.path.name,
            )
        )
    search = _Search(searched, params, progress)
    search.run()
    if search.best is None:
        return PreplanResult(None, search.stats(), search.failure(), classes, tuple(notes), False)
    if search.exhausted:
        notes.append(
            _note(
                f"{search.stop_reason}: this is the best assembly found so far, "
                "not proven the best",
                kit.path.name,
            )
        )
    notes += _ambiguities(search, search.best, params)
    return PreplanResult(
        search.assembly(_refined(search, search.best)),
        search.stats(),
        None,
        classes,
        tuple(notes),
        not search.exhausted,
    )


def _refined(search: _Search, state: _State) -> _State:
    """The best assembly with every part refitted to all its joins (`refine.refine_poses`)."""
    joins = [(j.a_owner, j.a_hole, j.a_kind, j.b_owner, j.b_hole, j.b_kind) for j in state.joins]
    off = axes_off_square(
        [ends.directions for ends in search.local],
        search.box_axes,
        np.radians(search.params.square_angle_deg),
    )
    poses = refine_poses(
        state.instances, state.poses, search.type_of, search.local, search.points, joins, not off
    )
    if poses is None:
        return state
    where = dict(zip(state.instances, poses, strict=True))
    refitted = []
    for join in state.joins:
        a = search.local[search.type_of[join.a_owner]].moved(where[join.a_owner])
        b = search.local[search.type_of[join.b_owner]].moved(where[join.b_owner])
        i = np.flatnonzero((a.holes == join.a_hole) & (a.kinds == join.a_kind))[0]
        k = np.flatnonzero((b.holes == join.b_hole) & (b.kinds == join.b_kind))[0]
        error = float(np.linalg.norm(a.positions[i] - b.positions[k]))
        refitted.append(replace(join, error=error))
    return replace(state, poses=poses, joins=tuple(refitted))


def _ambiguities(search: _Search, state: _State, params: PreplanParams) -> list[Problem]:
    """`ambiguous: ...` for parts held by one join that other turns or sides fit as well."""
    names = [inst.name for inst in search.instances]
    joined: dict[int, int] = {}
    for join in state.joins:
        joined[join.a_owner] = joined.get(join.a_owner, 0) + 1
        joined[join.b_owner] = joined.get(join.b_owner, 0) + 1
    notes = []
    for (instance, join_ids, _penalty), ties, pose in zip(
        state.matings, state.ties, state.poses[1:], strict=True
    ):
        if not ties or joined.get(instance, 0) != 1:
            continue
        points = shape_points(search.kit.parts[search.type_of[instance]])
        here = points @ pose[:3, :3].T + pose[:3, 3]
        distinct: list[np.ndarray] = []
        for other in ties:
            there = points @ other[:3, :3].T + other[:3, 3]
            if hausdorff(here, there) <= params.ambiguity_distance:
                continue  # the part's own symmetry: the same shape
            if any(
                hausdorff(there, points @ d[:3, :3].T + d[:3, 3]) <= params.ambiguity_distance
                for d in distinct
            ):
                continue
            distinct.append(other)
        if distinct:
            join = state.joins[join_ids[0]]
            notes.append(
                _note(
                    f"ambiguous: {names[instance]} is held by one join "
                    f"({names[join.a_owner]} hole {join.a_hole}) and fits "
                    f"{len(distinct) + 1} ways equally well (turned about the hole or on "
                    "its other side); the first was kept",
                    names[instance],
                )
            )
    return notes


__all__ = ["PartClass", "preplan"]
