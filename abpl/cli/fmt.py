"""`abpl fmt`: print a program or recipe in canonical layout."""

from __future__ import annotations

import sys
from pathlib import Path

from abpl.cli.common import EXIT_ERRORS, EXIT_OK, print_diagnostics, read_input


def register(sub) -> None:
    fmt = sub.add_parser("fmt", help="print a file in canonical layout")
    fmt.add_argument("file", metavar="FILE")
    mode = fmt.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if the file is not formatted")
    mode.add_argument("--write", action="store_true", help="rewrite the file in place")
    fmt.set_defaults(handler=cmd_fmt)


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
    if out is None or sink.has_errors:  # e.g. two `pre` blocks (E0404): not merged silently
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
