"""The `abpl` command line: a thin layer over the Python API.

Each subcommand lives in its own module with a `register(sub)` function; this module only
builds the parser and guards the run. Exit status: 0 success, 1 compile errors (or
`fmt --check` found changes), 2 usage, 3 proven unsolvable, 4 no answer from the planner,
70 internal error (a bug).
"""

from __future__ import annotations

import argparse
import sys

from abpl import __version__
from abpl.cli import check, compile_pddl, conformance, explain, fmt, lsp, solve
from abpl.cli.common import EXIT_BUG, EXIT_OK, report_bug

# One entry per subcommand module, in the order `abpl --help` lists them.
COMMANDS = (check, fmt, compile_pddl, solve, explain, conformance, lsp)

__all__ = ["EXIT_BUG", "build_parser", "main"]


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="abpl", description="The ABPL planning-language compiler."
    )
    parser.add_argument("--version", action="version", version=f"abpl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    for command in COMMANDS:
        command.register(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.handler(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as err:  # noqa: BLE001 - the last line of defence: a bug, reported as such
        return report_bug(err)
