"""Locating the data shipped beside the code: `grammar/` and `stdlib/`.

In a wheel they live in `abpl/_data/`; in a source checkout at the repository root.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent.parent


def data_dir(name: str) -> Path:
    for candidate in (_PACKAGE / "_data" / name, _PACKAGE.parent / name):
        if candidate.is_dir():
            return candidate
    raise FileNotFoundError(f"ABPL data folder {name!r} not found beside {_PACKAGE}")


def grammar_path() -> Path:
    return data_dir("grammar") / "abpl.lark"


def stdlib_dir() -> Path:
    return data_dir("stdlib")
