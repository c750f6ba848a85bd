"""One `abpl lsp` subprocess per test module, driven by a pygls client as an editor does."""

from __future__ import annotations

import shutil

import pytest

pytest.importorskip("pygls", reason="the language server needs the `lsp` extra (pygls)")

from reference_material import shared_file  # noqa: E402

from abpl.lsp.client import Editor  # noqa: E402


@pytest.fixture(scope="module")
def editor():
    ed = Editor(deadline=20.0)
    ed.start()
    try:
        yield ed
    finally:
        status = ed.stop()
        assert status == 0, f"the server exited with status {status}"


@pytest.fixture(scope="module")
def lack(tmp_path_factory):
    """Listing 2 and Listing 3 of the paper, side by side in a scratch folder."""
    folder = tmp_path_factory.mktemp("lack")
    for name in ("listing2-lack-blueprint.abpl", "listing3-lack-recipe.abpl"):
        shutil.copy(shared_file("paper", name), folder / name)
    return folder
