"""Which part type the assembly is built on (the base part, whose frame is the result's).

The kit's first part type, as in Listing 1 of the paper (`table_top` before `leg`), unless
its parts have one hole each (legs, pegs: a part with one hole joins one other part, and
furniture is not built on its leg): then the type with the most holes per part, the first
listed of those on a tie. A kit listing its legs before its top was otherwise built on
`leg[0]`, and the cell refused it (exit 3: "a hole ... that does not open upwards").
"""

from __future__ import annotations

from dataclasses import replace

from ikeabot.kit.model import Kit, PartType


def base_type(kit: Kit) -> PartType:
    """The part type to build on (see the module docstring)."""
    first = kit.parts[0]
    if len(first.holes) != 1:
        return first
    most = max(len(p.holes) for p in kit.parts)
    return next(p for p in kit.parts if len(p.holes) == most)


def base_first(kit: Kit) -> Kit:
    """`kit` with its base part type (`base_type`) moved to the front, the rest in order."""
    base = base_type(kit)
    if base is kit.parts[0]:
        return kit
    return replace(kit, parts=(base, *(p for p in kit.parts if p is not base)))
