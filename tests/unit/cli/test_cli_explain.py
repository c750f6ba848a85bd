"""`abpl explain CODE`: the text of docs/diagnostics.md for that code, and clear errors."""

from __future__ import annotations

import re
from pathlib import Path

from abpl.cli import main
from abpl.diagnostics.codes import CODES
from abpl.diagnostics.explain import diagnostics_page, explanation, explanations

DOC = Path(__file__).resolve().parents[3] / "docs" / "diagnostics.md"


def test_every_code_is_explained_from_the_docs_page() -> None:
    assert diagnostics_page().resolve() == DOC.resolve()
    assert sorted(explanations()) == sorted(CODES)
    text = DOC.read_text(encoding="utf-8")
    for code in CODES:
        body = explanation(code)
        assert body and body in text, code
        assert "### " not in body and not re.search(r"^## ", body, re.M), code


def test_explain_prints_title_and_section(capsys) -> None:
    assert main(["explain", "e0102"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("error[E0102]: undefined name\n")
    assert explanation("E0102") in out
    assert main(["explain", "W0002"]) == 0
    assert capsys.readouterr().out.startswith("warning[W0002]: unused action")


def test_explain_unknown_or_malformed_code(capsys) -> None:
    assert main(["explain", "E4242"]) == 1
    assert "no diagnostic has the code E4242" in capsys.readouterr().err
    assert main(["explain", "robot"]) == 2
    assert "is not a diagnostic code" in capsys.readouterr().err
