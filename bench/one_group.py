"""A program with one interchangeable group of N balls (the symmetry encoding applies to
it): what bench/bench_compile_scaling.py times and tests/unit/lower/test_pddl_scaling.py
keeps linear."""

from __future__ import annotations

_PROGRAM = """
type Room {{}}
type Ball {{ property(bool) carried; property(Room) at; }}
object left(Room){{}}
object right(Room){{}}
group ball(Ball)[{n}]{{ at = left; }}
action carry(b(Ball), to(Room)) {{
  pre {{ !b.carried; }}
  post {{ b.at = to; b.carried = True; }}
}}
goal moved() {{ ball[0].at == right; }}
"""


def one_group(n: int) -> str:
    """The program with a group of `n` balls."""
    return _PROGRAM.format(n=n)
