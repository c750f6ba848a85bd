"""The long explanation of each diagnostic code, read from docs/diagnostics.md.

The page is the one source: `abpl explain CODE`, the editor's hover and the docs all show the
same text. In a wheel the page is shipped as `abpl/_data/docs/diagnostics.md`.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent.parent
_HEADING = re.compile(r"^(#{2,3}) ?(.*?)\s*$", re.M)
CODE_PATTERN = re.compile(r"[EW]\d{4}")


def diagnostics_page() -> Path:
    """Where docs/diagnostics.md is: in the installed package, else in the source checkout."""
    for candidate in (
        _PACKAGE / "_data" / "docs" / "diagnostics.md",
        _PACKAGE.parent / "docs" / "diagnostics.md",
    ):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f"docs/diagnostics.md not found beside {_PACKAGE}")


@cache
def _sections(page: Path) -> dict[str, str]:
    text = page.read_text(encoding="utf-8")
    heads = list(_HEADING.finditer(text))
    out: dict[str, str] = {}
    for i, m in enumerate(heads):
        if m.group(1) != "###" or not CODE_PATTERN.fullmatch(m.group(2)):
            continue
        end = heads[i + 1].start() if i + 1 < len(heads) else len(text)
        out[m.group(2)] = text[m.end() : end].strip("\n")
    return out


def explanations() -> dict[str, str]:
    """Every documented code and its explanation (markdown, as on the page)."""
    return dict(_sections(diagnostics_page()))


def explanation(code: str) -> str | None:
    """The explanation of `code` (any case), or None when it is not documented."""
    return _sections(diagnostics_page()).get(code.strip().upper())
