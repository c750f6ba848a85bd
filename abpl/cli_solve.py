"""`abpl compile` and `abpl solve` (registered here so `abpl check` imports none of it)."""

from __future__ import annotations


def add_solve_commands(sub) -> None:
    return None
