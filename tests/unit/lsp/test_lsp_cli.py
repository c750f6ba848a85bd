"""`abpl lsp` from the command line: without pygls it says what to install (exit 2)."""

from __future__ import annotations

import sys

from abpl.cli import main


def test_without_pygls_the_server_says_what_to_install(monkeypatch, capsys) -> None:
    for name in list(sys.modules):  # forget what is loaded, restored after the test
        if name.split(".")[0] == "pygls" or name.startswith("abpl.lsp."):
            monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "pygls", None)  # `import pygls` now fails
    assert main(["lsp"]) == 2
    err = capsys.readouterr().err
    assert "needs pygls" in err and "ikeabot[lsp]" in err
