"""The placing order of a floor build: the assembly standing on the parts joined to the base
part, the base part set on last (a bench on its leg panels, its seat on top).

The preplanner's matings place every part onto the base part or a part placed before it.
Built on the floor the order is theirs with the base part moved to the end
(`ikeabot.demo.floor_build`); walking it, a part joined to nothing placed before it stands
on the floor at its pose (`stood`: the leg panels), every other part is placed through its
joins to the parts before it, each join's ends turned so that `a` is the earlier part's hole
(`placed`: the stretcher onto the leg panels, then the seat onto their top edges). The base
part is carried by two robots when one arm cannot lift it (`ikeabot.blueprint.lift`), as
the moved parts are.

A part that would go between two parts placed before it, its holes at either end pointing
opposite ways along one axis (the stretcher between the leg panels, as long as the gap
between them), cannot be set down into that gap; the partners on its far side (those
placed later) come after it instead (`apart`), each then placed onto its end (the second leg
panel carried across its face onto the stretcher's end, as the bookshelf's second side
panel goes on). Only names and joins: the generator writes the actions
(`ikeabot.blueprint.generate`, `base_last=True`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ikeabot.blueprint.lift import load_of, placed_axis
from ikeabot.preplan.model import Assembly, Join

#: A hole direction within this cosine of a frame axis runs along it.
AXIS_COS = 0.99


@dataclass(frozen=True)
class BaseLast:
    """`order`: every part, the base part last; `stood`: the parts standing on the floor
    (joined to nothing before them); `placed`: each other part's joins to the parts before
    it, `a` on the earlier part; `heavy`: the base part's type when two robots carry it."""

    order: tuple[str, ...]
    stood: tuple[str, ...]
    placed: dict[str, tuple[Join, ...]]
    heavy: frozenset[str]


def base_last_order(assembly: Assembly) -> BaseLast:
    """The floor build's order of `assembly` (see the module's docstring)."""
    root = assembly.frame
    order = apart(assembly, (*(m.part for m in assembly.matings if m.part != root), root))
    rank = {part: k for k, part in enumerate(order)}
    stood: list[str] = []
    placed: dict[str, tuple[Join, ...]] = {}
    for part in order:
        joins = []
        for join in assembly.joins:
            ends = {join.a.part, join.b.part}
            if part not in ends or len(ends) != 2:
                continue
            other = join.b.part if join.a.part == part else join.a.part
            if rank[other] > rank[part]:
                continue  # made when the other part is placed
            joins.append(join if join.b.part == part else replace(join, a=join.b, b=join.a))
        if joins:
            placed[part] = tuple(joins)
        else:
            stood.append(part)
    types = {p.name: p.type for p in assembly.parts}
    root_type = assembly.kit.part(types[root])
    up = placed_axis(root_type, [j.b.hole for j in placed.get(root, ())])
    heavy = frozenset({root_type.name}) if load_of(root_type, up).arms > 1 else frozenset()
    return BaseLast(order, tuple(stood), placed, heavy)


def apart(assembly: Assembly, order: tuple[str, ...]) -> tuple[str, ...]:
    """`order` with the partners on the far side of each part that would go between two
    parts placed before it moved to just after it (see the module's docstring); the base
    part stays last."""
    out = list(order)
    poses = {p.name: np.asarray(p.transform, float) for p in assembly.parts}
    types = {p.name: assembly.kit.part(p.type) for p in assembly.parts}
    for part in order[:-1]:
        before = out[: out.index(part)]
        sides: dict[tuple[int, bool], list[str]] = {}  # (axis, +) -> the partners that way
        for join in assembly.joins:
            if join.b.part != part or join.a.part not in before:
                continue
            d = poses[part][:3, :3] @ np.asarray(types[part].holes[join.b.hole].direction, float)
            k = int(np.argmax(np.abs(d)))
            if abs(float(d[k])) > AXIS_COS * float(np.linalg.norm(d)):
                sides.setdefault((k, bool(d[k] > 0)), []).append(join.a.part)
        for (k, plus), partners in sorted(sides.items()):
            if not plus or (k, False) not in sides:
                continue
            far = max((partners, sides[(k, False)]), key=lambda ps: max(map(out.index, ps)))
            moved = [p for p in dict.fromkeys(far) if p != order[-1]]
            for p in moved:
                out.remove(p)
            at = out.index(part) + 1
            out[at:at] = moved
    return tuple(out)
