"""What every `abpl` subcommand shares: exit codes, reading input, printing diagnostics."""

from __future__ import annotations

import os
import sys
import traceback
from pathlib import Path

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_UNSOLVABLE, EXIT_NO_ANSWER, EXIT_BUG = 0, 1, 2, 3, 4, 70


def report_bug(err: BaseException) -> int:
    print(f"error[E9999]: internal compiler error: {type(err).__name__}: {err}", file=sys.stderr)
    print(
        "  = note: this is a bug in abpl, not in your program; please report it with the input",
        file=sys.stderr,
    )
    if os.environ.get("ABPL_BACKTRACE"):
        traceback.print_exc()
    else:
        print("  = note: set ABPL_BACKTRACE=1 to see the backtrace", file=sys.stderr)
    return EXIT_BUG


def read_input(name: str) -> tuple[str, str, Path] | None:
    """(display name, text, base dir for imports), or None after printing why not."""
    if name == "-":
        return "<stdin>", sys.stdin.read().removeprefix("\ufeff"), Path.cwd()
    path = Path(name)
    try:
        return name, path.read_text(encoding="utf-8-sig"), path.parent
    except FileNotFoundError:
        print(f"error: {name}: no such file", file=sys.stderr)
    except IsADirectoryError:
        print(f"error: {name}: is a directory", file=sys.stderr)
    except UnicodeDecodeError as err:
        print(f"error: {name}: not UTF-8 text ({err.reason} at byte {err.start})", file=sys.stderr)
    except OSError as err:
        print(f"error: {name}: {err.strerror}", file=sys.stderr)
    return None


def print_diagnostics(sink, fmt: str = "text") -> None:
    from abpl.diagnostics.render import render_all_text, render_json, summary_line

    diags = sink.sorted()
    if fmt == "json":
        print(render_json(diags))
        return
    if diags:
        colour = sys.stderr.isatty() and not os.environ.get("NO_COLOR")
        print(render_all_text(diags, sink.sources, colour), file=sys.stderr)
        print(f"\n{summary_line(diags)}", file=sys.stderr)
