"""Traceable, unique PDDL names for ABPL types, paths and properties.

`table_top.hole[2]` becomes `table_top_hole_2`; the table remembers the way back.
Names are lower case (PDDL is case-insensitive) and unique across all kinds.
"""

from __future__ import annotations

import re

# words PDDL readers treat specially; a name equal to one gets a trailing `_`
_RESERVED = {
    "object",
    "either",
    "and",
    "or",
    "not",
    "imply",
    "exists",
    "forall",
    "when",
    "define",
    "domain",
    "problem",
    "over",
    "start",
    "end",
    "all",
    "number",
    "total-cost",
    "increase",
    "decrease",
    "assign",
    "minimize",
    "maximize",
    "preference",
}


def mangle(text: str) -> str:
    out = re.sub(r"\[(\d+)\]", r"_\1", text)
    out = re.sub(r"[^0-9A-Za-z_]", "_", out).lower().strip("_") or "x"
    if out[0].isdigit():
        out = "n" + out
    if out in _RESERVED:
        out += "_"
    return out


class NameTable:
    """Fresh names in two namespaces, as PDDL has them: types, and everything else
    (objects, predicates, actions: one namespace, as unified-planning wants it). A type
    and an object may share a name (`hand - hand`)."""

    def __init__(self) -> None:
        self._taken: dict[str, set[str]] = {"type": {"object"}, "symbol": set()}
        self.origin: dict[str, str] = {}

    def fresh(self, wanted: str, origin: str | None = None, kind: str = "symbol") -> str:
        base = mangle(wanted)
        taken = self._taken[kind]
        name, n = base, 0
        while name in taken:
            n += 1
            name = f"{base}_{n}"
        taken.add(name)
        if origin is not None:
            self.origin[name] = origin
        return name

    def renamed(self) -> dict[str, str]:
        """Names that differ from the ABPL name they stand for (name -> ABPL name)."""
        return {n: o for n, o in self.origin.items() if n != o}
