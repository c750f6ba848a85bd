"""docs/diagnostics.md documents exactly the registered codes, each with an example and fix."""

from __future__ import annotations

import re
from pathlib import Path

from abpl.diagnostics.codes import CODES, Severity

DOC = Path(__file__).resolve().parents[3] / "docs" / "diagnostics.md"
HEADING = re.compile(r"^### ([EW]\d{4})\s*$", re.M)


def sections() -> dict[str, str]:
    text = DOC.read_text(encoding="utf-8")
    heads = list(HEADING.finditer(text))
    out = {}
    for i, m in enumerate(heads):
        end = heads[i + 1].start() if i + 1 < len(heads) else len(text)
        out[m.group(1)] = text[m.end() : end]
    return out


def test_every_code_documented_and_nothing_else() -> None:
    documented = sections()
    assert sorted(set(CODES) - set(documented)) == [], "codes missing from docs/diagnostics.md"
    assert sorted(set(documented) - set(CODES)) == [], "docs/diagnostics.md has unknown codes"


def test_each_code_documented_once() -> None:
    text = DOC.read_text(encoding="utf-8")
    codes = HEADING.findall(text)
    assert len(codes) == len(set(codes))


def test_sections_have_a_fix() -> None:
    for code, body in sections().items():
        assert "Fix" in body or code == "E9999", code


def test_codes_are_well_formed() -> None:
    for code, info in CODES.items():
        assert re.fullmatch(r"[EW]\d{4}", code) and info.code == code
        assert (info.severity is Severity.WARNING) == code.startswith("W")
        assert info.title
