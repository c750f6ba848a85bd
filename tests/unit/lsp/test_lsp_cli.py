"""`abpl lsp` from the command line: without pygls it says what to install (exit 2)."""

from __future__ import annotations

import sys

from abpl.cli import main


def test_without_pygls_the_server_says_what_to_install(monkeypatch, capsys) -> None:
    monkeypatch.setitem(sys.modules, "pygls", None)  # `import pygls` now fails
    monkeypatch.delitem(sys.modules, "abpl.lsp.server", raising=False)
    assert main(["lsp"]) == 2
    err = capsys.readouterr().err
    assert "needs pygls" in err and "ikeabot[lsp]" in err
