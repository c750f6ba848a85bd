"""`abpl check`: parse and check ABPL files (imports no planner)."""

from __future__ import annotations

from abpl.cli.common import EXIT_ERRORS, EXIT_OK, print_diagnostics, read_input


def register(sub) -> None:
    check = sub.add_parser("check", help="parse and check ABPL files")
    check.add_argument("files", nargs="+", metavar="FILE", help="ABPL files; `-` reads stdin")
    check.add_argument("--format", choices=("text", "json"), default="text")
    check.add_argument("--recipe", metavar="RECIPE", help="also check a recipe against FILE")
    check.add_argument(
        "--explain",
        action="store_true",
        help="say what was inferred: static relations and properties, costs, named members",
    )
    check.set_defaults(handler=cmd_check)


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
        if args.explain and result.model is not None and args.format == "text":
            from abpl.sema.summary import summary

            for line in summary(result.model):
                print(f"note: {line}")
    print_diagnostics(sink, args.format)
    return EXIT_ERRORS if sink.has_errors or status else EXIT_OK
