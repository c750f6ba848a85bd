"""How long each assembly action takes: the paper's durations, read from one place.

The standard library declares them as action costs (`action screw(...) cost 45`: pick up
20 s, hand off 6 s, place 13 s, screw 45 s), so `abpl solve --optimal` minimises the robots'
summed time. A blueprint's own actions cost what the library action of their kind costs
(a part placed through several holes is a `place`), and its team action costs the paper's
flip, 50 s. The demo's report compares the simulated durations with the same numbers.
"""

from __future__ import annotations

from collections.abc import Mapping
from functools import cache
from types import MappingProxyType

from abpl.api import action_costs, check_file
from abpl.syntax.grammar_file import stdlib_dir

#: The paper's flip of the table by two robots (s): the blueprint's team action.
TEAM_SECONDS = 50
#: Blueprint action kinds that are a library action under another name.
_SAME_AS = {"place_joins": "place", "slide_place": "carry_place"}


@cache
def library_costs() -> Mapping[str, int]:
    """The standard library's action costs (`stdlib/assembly.abpl`), by action name."""
    checked = check_file(stdlib_dir() / "assembly.abpl")
    if checked.model is None:  # the shipped library always checks; a test guards it
        raise RuntimeError("stdlib/assembly.abpl does not check")
    return MappingProxyType(action_costs(checked.model))


def seconds_of_kind(kind: str) -> int:
    """The duration (= planning cost) of an action of this kind (`team`, `place_joins`,
    or a library action's name); 1 for a kind the library gives no cost."""
    if kind == "team":
        return TEAM_SECONDS
    return library_costs().get(_SAME_AS.get(kind, kind), 1)
