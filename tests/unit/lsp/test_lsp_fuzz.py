"""Replaying edits as an editor sends them: typing a conformance case character by character,
then deleting its lines. Every prefix is answered (possibly with nothing) within the deadline
and the server never dies. The default run types a few cases; the slow one types them all."""

from __future__ import annotations

import random
from pathlib import Path

import pytest

from abpl.conformance.case import suite_dir
from abpl.lsp.client import Editor

FRONTEND = suite_dir() / "frontend"  # the front-end conformance cases
CASES = sorted(FRONTEND.glob("*.abpl"))
DEADLINE = 10.0  # seconds for any one answer; far above the ~10 ms a request takes


def replay(editor: Editor, case: Path, text_limit: int | None, probe_every: int) -> int:
    """Type `case` into a fresh document, probing requests as one goes; returns the steps."""
    text = case.read_text(encoding="utf-8").replace("\r\n", "\n")
    if text_limit is not None:
        text = text[:text_limit]
    uri = editor.open(case.parent / f"typed-{case.name}", "")
    editor.wait_diagnostics(uri)
    line = col = steps = 0
    for i, ch in enumerate(text):
        editor.edit(uri, line, col, line, col, ch)
        line, col = (line + 1, 0) if ch == "\n" else (line, col + 1)
        editor.wait_diagnostics(uri)
        steps += 1
        if i % probe_every == 0:
            probe(editor, uri, line, col)
    lines = text.split("\n")
    rng = random.Random(case.name)
    while len(lines) > 1:  # delete lines, from random places, until one is left
        k = rng.randrange(len(lines) - 1)
        editor.edit(uri, k, 0, k + 1, 0, "")
        del lines[k]
        editor.wait_diagnostics(uri)
        probe(editor, uri, min(k, len(lines) - 1), 0)
        steps += 1
    editor.close(uri)
    return steps


def probe(editor: Editor, uri: str, line: int, col: int) -> None:
    editor.hover(uri, line, max(0, col - 1))
    editor.completion(uri, line, col)
    editor.definition(uri, line, max(0, col - 1))
    editor.references(uri, line, max(0, col - 1))
    editor.symbols(uri)
    editor.semantic_tokens(uri)
    editor.formatting(uri)


def run(cases: list[Path], text_limit: int | None, probe_every: int) -> None:
    editor = Editor(deadline=DEADLINE)
    editor.start()
    try:
        for case in cases:
            assert replay(editor, case, text_limit, probe_every) > 0
            assert editor.alive, f"the server died while typing {case.name}"
        assert not any("internal error" in m for m in editor.logs), editor.logs
    finally:
        assert editor.stop() == 0


def test_typing_and_deleting_a_few_cases() -> None:
    picks = [c for c in CASES if c.stem.startswith(("e0102", "e0004", "e0302"))][:3]
    assert picks, "no conformance cases found"
    run(picks, text_limit=300, probe_every=15)


@pytest.mark.slow
def test_typing_and_deleting_every_case() -> None:
    run(CASES, text_limit=None, probe_every=7)
