"""`abpl lsp`: run the language server over stdin/stdout (for editors)."""

from __future__ import annotations

import sys

from abpl.cli.common import EXIT_OK, EXIT_USAGE


def register(sub) -> None:
    lsp = sub.add_parser("lsp", help="run the language server over stdio (for editors)")
    lsp.add_argument(
        "--stdio", action="store_true", help="accepted for editors that pass it (the default)"
    )
    lsp.set_defaults(handler=cmd_lsp)


def cmd_lsp(args) -> int:
    try:
        from abpl.lsp.server import serve
    except ImportError as err:
        print(
            f"error: the language server needs pygls ({err.name} is not installed)",
            file=sys.stderr,
        )
        print("  help: pip install 'ikeabot[lsp]'", file=sys.stderr)
        return EXIT_USAGE
    serve()
    return EXIT_OK
