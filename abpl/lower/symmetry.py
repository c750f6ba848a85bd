from __future__ import annotations


def break_symmetry(lowered) -> None:
    return None
