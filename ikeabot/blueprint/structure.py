"""The symbolic structure of an assembly on the standard library's model (`import assembly;`).

Every part type becomes a subtype of one of the library's part types:

- the type of the first part (the assembly's frame) extends `Base`;
- a type whose every part is placed by one join through the same hole extends `Insert`: that
  hole is the library's `end` (a `Screw`), which `pick_up`, `hand_off`, `place` and `screw`
  handle, as for the Lack legs;
- any other type extends `Part`; its parts are placed through several joins at once, by the
  blueprint's own actions.

The other holes of a type are `Hole` attachment spots. Holes whose members ABPL may freely
interchange share a group: that is safe when, in every part of the type, each of those
holes takes a *pendant* part (one attached by this join alone) of the same type through the
same hole, as the four corner holes of the Lack table top take legs. Permuting such holes
only relabels identical parts sitting in the same poses. Every other hole is its own spot.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from ikeabot.preplan.model import Assembly, HoleRef

# What stdlib/assembly.abpl declares (tests/unit/blueprint checks these against the file).
STDLIB_TYPES = (
    "Fit",
    "AttachmentSpot",
    "Hole",
    "Screw",
    "Part",
    "Insert",
    "Base",
    "Tool",
    "Robot",
    "DeliveryRobot",
    "AssemblyRobot",
)
STDLIB_ACTIONS = (
    "pick_up",
    "hand_off",
    "place",
    "take_tool",
    "screw",
    "press_fit",
    "dock_tool",
    "carry_place",
)

PartKind = Literal["base", "insert", "part"]
PARENT: dict[str, str] = {"base": "Base", "insert": "Insert", "part": "Part"}
END = "end"  # the library's fastener end of an Insert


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
    """ABPL names of one part type: type name, object name, library kind and spots.

    `end` is the kit hole an Insert is placed by; `ends` are the holes the parts of a Base or
    Part type that get moved are placed by (what the blueprint's `screw_<type>` fastens).
    """

    part: str
    type_name: str
    count: int
    kind: PartKind
    slots: tuple[HoleSlot, ...]
    end: int | None = None
    ends: tuple[int, ...] = ()

    @property
    def parent(self) -> str:
        return PARENT[self.kind]

    @property
    def own_actions(self) -> bool:
        """Whether the blueprint declares pick-up, hand-off, place and screw actions for it."""
        return self.kind != "insert" and bool(self.ends)

    def slot_of(self, hole: int) -> tuple[HoleSlot, int]:
        """The slot holding kit hole `hole`, and the hole's rank within the slot."""
        for slot in self.slots:
            if hole in slot.holes:
                return slot, slot.holes.index(hole)
        raise KeyError(hole)

    def spot(self, hole: int, rank: int | None = None) -> str:
        """The member path of kit hole `hole` in a part of this type (`end`, `hole[2]`, ...);
        `rank` overrides the hole's own rank in a group (a symbolic index in an action)."""
        if hole == self.end:
            return END
        slot, own_rank = self.slot_of(hole)
        return slot.ref(own_rank if rank is None else rank)

    def instance_ref(self, index: int) -> str:
        """The global object path of part `index` of this type."""
        return self.part if self.count == 1 else f"{self.part}[{index}]"


def camel_case(name: str) -> str:
    return "".join(word[:1].upper() + word[1:] for word in name.split("_") if word) or "Part"


def part_symbols(assembly: Assembly) -> dict[str, PartSymbols]:
    """ABPL names for every part type of the assembly's kit, in kit order."""
    kit = assembly.kit
    taken = set(STDLIB_TYPES)
    symbols: dict[str, PartSymbols] = {}
    pendant_keys = _pendant_keys(assembly)
    joined_by = _joined_by(assembly)
    root_type = assembly.part(assembly.frame).type
    for part in kit.parts:
        type_name = camel_case(part.name)
        while type_name in taken:
            type_name += "Part"
        taken.add(type_name)
        moved = [
            placed.name
            for placed in assembly.parts
            if placed.type == part.name and placed.name != assembly.frame
        ]
        by = {joined_by[name] for name in moved}
        ends = tuple(sorted({hole for holes in by for hole in holes}))
        holes = [h.index for h in part.holes]
        if part.name != root_type and len(by) == 1 and len(next(iter(by))) == 1:
            end = next(iter(by))[0]
            slots = _slots([h for h in holes if h != end], pendant_keys.get(part.name, {}))
            symbols[part.name] = PartSymbols(
                part.name, type_name, part.count, "insert", slots, end=end
            )
            continue
        kind: PartKind = "base" if part.name == root_type else "part"
        slots = _slots(holes, pendant_keys.get(part.name, {}))
        symbols[part.name] = PartSymbols(part.name, type_name, part.count, kind, slots, ends=ends)
    return symbols


def spot_path(symbols: dict[str, PartSymbols], assembly: Assembly, ref: HoleRef) -> str:
    """The global ABPL path of the spot a join end uses: `table_top.hole[2]`, `leg[0].end`."""
    placed = assembly.part(ref.part)
    sym = symbols[placed.type]
    return f"{sym.instance_ref(placed.index)}.{sym.spot(ref.hole)}"


def _joined_by(assembly: Assembly) -> dict[str, tuple[int, ...]]:
    """Per part instance, the holes of its own that the mating placing it joined."""
    return {
        mating.part: tuple(sorted(assembly.joins[k].b.hole for k in mating.joins))
        for mating in assembly.matings
    }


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
    if not holes:
        return ()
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
