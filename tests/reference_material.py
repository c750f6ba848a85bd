"""The reference material of ../shared (the paper's listings, IPC files), or a stated skip.

The repository runs alone; tests that compare with ../shared skip when it is not beside the
clone (CI has it, so they run there)."""

from __future__ import annotations

from pathlib import Path

import pytest

SHARED = Path(__file__).resolve().parent.parent.parent / "shared"


def shared_file(*parts: str) -> Path:
    """SHARED/parts, or skip the calling test (or module) with the reason."""
    path = SHARED.joinpath(*parts)
    if not path.exists():
        pytest.skip(
            f"reference material {path} is absent (../shared is not beside this clone)",
            allow_module_level=True,
        )
    return path
