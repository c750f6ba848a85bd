from __future__ import annotations


def split_schemas(lowered) -> None:
    return None
