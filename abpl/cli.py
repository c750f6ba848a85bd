"""The `abpl` command line: a thin layer over the Python API.

Exit status: 0 success, 1 compile errors (or `fmt --check` found changes), 2 usage,
3 proven unsolvable, 4 no answer from the planner, 70 internal error (a bug).
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from pathlib import Path

from abpl import __version__

EXIT_OK, EXIT_ERRORS, EXIT_USAGE, EXIT_UNSOLVABLE, EXIT_NO_ANSWER, EXIT_BUG = 0, 1, 2, 3, 4, 70


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="abpl", description="The ABPL planning-language compiler."
    )
    parser.add_argument("--version", action="version", version=f"abpl {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    check = sub.add_parser("check", help="parse and check ABPL files")
    check.add_argument("files", nargs="+", metavar="FILE", help="ABPL files; `-` reads stdin")
    check.add_argument("--format", choices=("text", "json"), default="text")
    check.add_argument("--recipe", metavar="RECIPE", help="also check a recipe against FILE")

    fmt = sub.add_parser("fmt", help="print a file in canonical layout")
    fmt.add_argument("file", metavar="FILE")
    mode = fmt.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if the file is not formatted")
    mode.add_argument("--write", action="store_true", help="rewrite the file in place")

    from abpl.cli_solve import add_solve_commands

    add_solve_commands(sub)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        return args.handler(args) if hasattr(args, "handler") else _dispatch(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return EXIT_OK
    except Exception as err:  # noqa: BLE001 - the last line of defence: a bug, reported as such
        return report_bug(err)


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


def _dispatch(args) -> int:
    if args.command == "check":
        return cmd_check(args)
    return cmd_fmt(args)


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


def cmd_check(args) -> int:
    from abpl.api import check_text
    from abpl.diagnostics import DiagnosticSink

    sink = DiagnosticSink()
    status = EXIT_OK
    for name in args.files:
        loaded = read_input(name)
        if loaded is None:
            status = EXIT_ERRORS
            continue
        display, text, base = loaded
        result = check_text(text, display, base, sink)
        if args.recipe and result.model is not None:
            from abpl.lift.reading import check_recipe_file

            check_recipe_file(result.model, args.recipe, sink)
    print_diagnostics(sink, args.format)
    return EXIT_ERRORS if sink.has_errors or status else EXIT_OK


def cmd_fmt(args) -> int:
    from abpl.diagnostics import DiagnosticSink, SourceFile
    from abpl.fmt import format_program, format_recipe
    from abpl.syntax.parser import parse_program, parse_recipe

    loaded = read_input(args.file)
    if loaded is None:
        return EXIT_ERRORS
    display, text, _ = loaded
    sink = DiagnosticSink()
    source = SourceFile(display, text)
    if _looks_like_recipe(text):
        tree = parse_recipe(source, sink)
        out = format_recipe(tree, text) if tree is not None else None
    else:
        tree = parse_program(source, sink)
        out = format_program(tree, text) if tree is not None else None
    if out is None:
        print_diagnostics(sink)
        return EXIT_ERRORS
    if args.check:
        if out != text:
            print(
                f"{display}: not in canonical layout (run `abpl fmt --write {display}`)",
                file=sys.stderr,
            )
            return EXIT_ERRORS
        return EXIT_OK
    if args.write and args.file != "-":
        if out != text:
            Path(args.file).write_text(out, encoding="utf-8")
        return EXIT_OK
    sys.stdout.write(out)
    return EXIT_OK


def _looks_like_recipe(text: str) -> bool:
    from abpl.syntax.parser import first_word

    return first_word(text) == "step"
