"""The symbolic structure of an assembly: ABPL names for part types and their holes.

Holes of a part type become ABPL attachment spots. Holes whose members ABPL may freely
interchange share a group: that is safe when, in every part of the type, each of those
holes takes a *pendant* part (one attached by this join alone) of the same type through the
same hole, as the four corner holes of the Lack table top take legs. Permuting such holes
only relabels identical parts sitting in the same poses. Every other hole is its own spot.
"""

from __future__ import annotations

from dataclasses import dataclass

from ikeabot.preplan.model import Assembly

PRELUDE_TYPES = ("Robot", "AttachmentSpot")


@dataclass(frozen=True)
class HoleSlot:
    """One attachment-spot member of a part type, covering the kit holes `holes`."""

    member: str
    holes: tuple[int, ...]
    grouped: bool

    def ref(self, rank: int) -> str:
        return f"{self.member}[{rank}]" if self.grouped else self.member


@dataclass(frozen=True)
class PartSymbols:
    """ABPL names of one part type: its type name, object name and hole slots."""

    part: str
    type_name: str
    count: int
    slots: tuple[HoleSlot, ...]

    def slot_of(self, hole: int) -> tuple[HoleSlot, int]:
        """The slot holding kit hole `hole`, and the hole's rank within the slot."""
        for slot in self.slots:
            if hole in slot.holes:
                return slot, slot.holes.index(hole)
        raise KeyError(hole)

    def instance_ref(self, index: int) -> str:
        """The global object path of part `index` of this type."""
        return self.part if self.count == 1 else f"{self.part}[{index}]"


def camel_case(name: str) -> str:
    return "".join(word[:1].upper() + word[1:] for word in name.split("_") if word) or "Part"


def part_symbols(assembly: Assembly) -> dict[str, PartSymbols]:
    """ABPL names for every part type of the assembly's kit, in kit order."""
    kit = assembly.kit
    taken = set(PRELUDE_TYPES)
    symbols: dict[str, PartSymbols] = {}
    pendant_keys = _pendant_keys(assembly)
    for part in kit.parts:
        type_name = camel_case(part.name)
        while type_name in taken:
            type_name += "Part"
        taken.add(type_name)
        slots = _slots([h.index for h in part.holes], pendant_keys.get(part.name, {}))
        symbols[part.name] = PartSymbols(part.name, type_name, part.count, slots)
    return symbols


def _pendant_keys(assembly: Assembly) -> dict[str, dict[int, tuple[object, ...] | None]]:
    """Per part type and hole: what the hole takes in every part, if always a pendant part."""
    joins_of: dict[str, int] = {}
    for join in assembly.joins:
        joins_of[join.a.part] = joins_of.get(join.a.part, 0) + 1
        joins_of[join.b.part] = joins_of.get(join.b.part, 0) + 1
    partner: dict[tuple[str, int], tuple[object, ...] | None] = {}
    type_of = {placed.name: placed.type for placed in assembly.parts}
    for join in assembly.joins:
        for mine, other in ((join.a, join.b), (join.b, join.a)):
            pendant = joins_of[other.part] == 1
            partner[(mine.part, mine.hole)] = (
                (type_of[other.part], other.hole, other.end, join.fastener) if pendant else None
            )
    keys: dict[str, dict[int, tuple[object, ...] | None]] = {}
    for part in assembly.kit.parts:
        names = [p.name for p in assembly.parts if p.type == part.name]
        per_hole: dict[int, tuple[object, ...] | None] = {}
        for hole in part.holes:
            takes = tuple(partner.get((name, hole.index)) for name in names)
            per_hole[hole.index] = takes if all(t is not None for t in takes) else None
        keys[part.name] = per_hole
    return keys


def _slots(holes: list[int], keys: dict[int, tuple[object, ...] | None]) -> tuple[HoleSlot, ...]:
    if len(holes) == 1:
        return (HoleSlot("hole", (holes[0],), False),)
    classes: list[list[int]] = []
    class_key: list[tuple[object, ...] | None] = []
    for hole in holes:
        key = keys.get(hole)
        if key is not None and key in class_key:
            classes[class_key.index(key)].append(hole)
        else:
            classes.append([hole])
            class_key.append(key)
    if len(classes) == 1:
        return (HoleSlot("hole", tuple(holes), True),)
    slots: list[HoleSlot] = []
    used: set[str] = set()
    for members, key in zip(classes, class_key, strict=True):
        if len(members) == 1:
            name = f"hole_{members[0]}"
        else:
            assert key is not None
            pendant_type = str(key[0][0])  # type: ignore[index]
            name = f"{pendant_type}_hole"
            if name in used:
                name = f"{name}_{members[0]}"
        used.add(name)
        slots.append(HoleSlot(name, tuple(members), len(members) > 1))
    return tuple(slots)
