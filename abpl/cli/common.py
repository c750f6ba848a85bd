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
    """(display name, text, base dir for imports), or None after printing why not.

    stdin and files are read alike: as bytes, at most the source limit, decoded as UTF-8
    (a leading byte-order mark dropped)."""
    from abpl.sema.loader import MAX_SOURCE_CHARS

    limit = 4 * MAX_SOURCE_CHARS  # bytes: a character is at most 4
    display = "<stdin>" if name == "-" else name
    try:
        if name == "-":
            data = sys.stdin.buffer.read(limit + 1)
        else:
            with Path(name).open("rb") as f:
                data = f.read(limit + 1)
        if len(data) > limit:
            print(
                f"error: {display}: larger than {limit:,} bytes, the limit for ABPL source "
                "(docs/limits.md)",
                file=sys.stderr,
            )
            return None
        text = data.decode("utf-8-sig")
    except FileNotFoundError:
        print(f"error: {name}: no such file", file=sys.stderr)
    except IsADirectoryError:
        print(f"error: {name}: is a directory", file=sys.stderr)
    except UnicodeDecodeError as err:
        print(
            f"error: {display}: not UTF-8 text ({err.reason} at byte {err.start})",
            file=sys.stderr,
        )
    except OSError as err:
        print(f"error: {display}: {err.strerror}", file=sys.stderr)
    else:
        return display, text, Path.cwd() if name == "-" else Path(name).parent
    return None


def output_file_problem(name: str) -> str | None:
    """Why FILE cannot be written as an output file (checked before the work), or None."""
    path = Path(name)
    if path.is_dir():
        return "is a directory"
    parent = path.parent if str(path.parent) else Path(".")
    if not parent.is_dir():
        return f"{parent} is not a folder" if parent.exists() else f"no folder {parent}"
    if path.exists() and not path.is_file():
        return "is not a regular file"
    if not os.access(parent, os.W_OK) or (path.exists() and not os.access(path, os.W_OK)):
        return "not writable"
    return None


def output_dir_problem(name: str) -> str | None:
    """Why DIR cannot be an output folder (made if missing), or None."""
    path = Path(name)
    if path.exists():
        if not path.is_dir():
            return "exists and is not a folder"
        return None if os.access(path, os.W_OK) else "not writable"
    for parent in path.parents:  # the nearest existing ancestor must take a new folder
        if parent.exists():
            if not parent.is_dir():
                return f"{parent} is not a folder"
            return None if os.access(parent, os.W_OK) else f"cannot create it in {parent}"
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
