"""The conformance case format.

A case is an `.abpl` file. Its front matter is the run of `//! key: value` lines at the top:

    //! expect: ok | error            (required)
    //! description: one line saying what the case pins down
    //! optimal-length: 9             (solvable; the optimal plan has 9 steps)
    //! unsolvable: true              (proven unsolvable)
    //! snapshot: true                (compare the emitted PDDL with <case>.pddl/)

Every expected diagnostic is marked on the line it must point at by a comment containing
`error[CODE]` or `warning[CODE]` (several markers may share a line). A diagnostic that has
no line of its own (W0003, no goal) points at line 1: mark it at the end of the first
front-matter line, `//! expect: ok // warning[W0003]`. Files in folders starting with `_`
are helpers (imports), not cases.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parent
_FRONT = re.compile(r"^//!\s*([a-z-]+)\s*:\s*(.*?)\s*$")
_MARKER = re.compile(r"\b(error|warning)\[([EW]\d{4})\]")
_MARKER_COMMENT = re.compile(r"\s*//\s*(error|warning)\[[EW]\d{4}\].*$")
KNOWN_KEYS = {"expect", "description", "optimal-length", "unsolvable", "snapshot", "plan-length"}


@dataclass(frozen=True)
class Case:
    path: Path
    meta: dict[str, str]
    expected: frozenset[tuple[str, int]] = field(default_factory=frozenset)

    @property
    def name(self) -> str:
        return str(self.path.relative_to(ROOT))

    @property
    def expect(self) -> str:
        return self.meta["expect"]

    @property
    def optimal_length(self) -> int | None:
        value = self.meta.get("optimal-length")
        return int(value) if value is not None else None

    @property
    def unsolvable(self) -> bool:
        return self.meta.get("unsolvable", "false").lower() == "true"

    @property
    def snapshot(self) -> bool:
        return self.meta.get("snapshot", "false").lower() == "true"


def load_case(path: Path) -> Case:
    text = path.read_text(encoding="utf-8")
    meta: dict[str, str] = {}
    lines = text.splitlines()
    for line in lines:
        match = _FRONT.match(line)
        if not match:
            break
        key, value = match.groups()
        # a marker may close a front-matter line: W0003 points at line 1, which is front matter
        value = _MARKER_COMMENT.sub("", value).strip()
        if key not in KNOWN_KEYS:
            raise ValueError(f"{path}: unknown front-matter key {key!r}")
        meta[key] = value
    if meta.get("expect") not in ("ok", "error"):
        raise ValueError(f"{path}: front matter needs `//! expect: ok` or `//! expect: error`")
    expected = {
        (code, n)
        for n, line in enumerate(lines, start=1)
        for _, code in _MARKER.findall(_front_marker_part(line))
    }
    return Case(path, meta, frozenset(expected))


def _front_marker_part(line: str) -> str:
    """The part of a line that may hold markers: on a `//!` line, only a trailing `// ...`."""
    if not line.startswith("//!"):
        return line
    match = _MARKER_COMMENT.search(line[3:])
    return match.group(0) if match else ""


def all_cases(subdir: str | None = None) -> list[Case]:
    base = ROOT / subdir if subdir else ROOT
    paths = sorted(
        p
        for p in base.rglob("*.abpl")
        if not any(part.startswith("_") for part in p.relative_to(ROOT).parts[:-1])
    )
    return [load_case(p) for p in paths]
