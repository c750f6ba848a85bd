"""`abpl conformance`: run the conformance suite (the shipped one by default) against our
compiler or another implementation, and report per feature area (docs/conformance.md)."""

from __future__ import annotations

import sys
from collections import Counter
from pathlib import Path


def register(sub) -> None:
    conf = sub.add_parser(
        "conformance",
        help="run the conformance suite against this or another implementation",
        description="Run conformance cases and report per feature area. Exit status: 0 when "
        "every selected case passes, 1 when one fails, 2 for a usage error or a malformed case.",
    )
    conf.add_argument(
        "dirs", nargs="*", metavar="DIR", help="case folders or files (default: the shipped suite)"
    )
    conf.add_argument(
        "-k",
        dest="patterns",
        action="append",
        default=[],
        metavar="PATTERN",
        help="only cases whose name contains PATTERN or matches it as a glob (repeatable)",
    )
    conf.add_argument("--junit", metavar="FILE", help="write a JUnit XML report")
    conf.add_argument("--json", metavar="FILE", help="write a JSON report")
    conf.add_argument(
        "--impl",
        metavar="CMD",
        help='check command of another implementation, e.g. "x check {file}"',
    )
    conf.add_argument("--impl-solve", metavar="CMD", help="its optimal-solve command ({file})")
    conf.add_argument(
        "--impl-recipe", metavar="CMD", help="its recipe-check command ({file} and {recipe})"
    )
    conf.add_argument(
        "--timeout", type=float, default=120.0, metavar="S", help="limit per case (default 120)"
    )
    conf.add_argument(
        "--readers",
        action="store_true",
        help="also read our PDDL with the installed PDDL readers (our compiler only)",
    )
    conf.add_argument(
        "--bless", action="store_true", help="rewrite the PDDL snapshots (our compiler only)"
    )
    conf.add_argument(
        "--coverage",
        action="store_true",
        help="print the feature coverage table (Markdown) instead of running; exit 1 when a "
        "feature has no case",
    )
    conf.set_defaults(handler=cmd_conformance)


def cmd_conformance(args) -> int:
    from abpl.cli.common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE
    from abpl.conformance.case import CaseError, discover, suite_dir
    from abpl.conformance.runner import select

    roots = [Path(d) for d in args.dirs] or [suite_dir()]
    missing = [str(r) for r in roots if not r.exists()]
    if missing:
        print(f"error: no such case folder or file: {', '.join(missing)}", file=sys.stderr)
        return EXIT_USAGE
    try:
        cases = [c for root in roots for c in discover(root)]
    except CaseError as err:
        print(f"error: malformed case: {err}", file=sys.stderr)
        return EXIT_USAGE
    if args.coverage:
        from abpl.conformance.coverage import compute, markdown

        table = compute(cases)
        sys.stdout.write(markdown(table))
        return EXIT_OK if table.complete else EXIT_ERRORS
    cases = select(cases, args.patterns)
    if not cases:
        print("error: no case selected", file=sys.stderr)
        return EXIT_USAGE
    impl = _implementation(args)
    if impl is None:
        return EXIT_USAGE
    if args.timeout <= 0:
        print("error: --timeout must be positive", file=sys.stderr)
        return EXIT_USAGE
    outcomes = _run_with_progress(cases, impl, args.bless)
    _print_report(outcomes, impl.name)
    from abpl.conformance.reports import write_json, write_junit

    try:
        if args.json:
            write_json(outcomes, impl.name, Path(args.json))
        if args.junit:
            write_junit(outcomes, impl.name, Path(args.junit))
    except OSError as err:
        print(f"error: cannot write the report {err.filename}: {err.strerror}", file=sys.stderr)
        return EXIT_USAGE
    return EXIT_OK if all(o.status != "fail" for o in outcomes) else EXIT_ERRORS


def _implementation(args):
    from abpl.conformance.implementations import Builtin, Command

    if args.impl is None:
        extra = [
            f"--{n}" for n in ("impl-solve", "impl-recipe") if getattr(args, n.replace("-", "_"))
        ]
        if extra:
            print(f"error: {' and '.join(extra)} need --impl", file=sys.stderr)
            return None
        return Builtin(timeout=args.timeout, readers=args.readers)
    if args.readers:
        print(
            "error: --readers reads our compiler's PDDL; it cannot go with --impl", file=sys.stderr
        )
        return None
    templates = {
        "--impl": args.impl,
        "--impl-solve": args.impl_solve,
        "--impl-recipe": args.impl_recipe,
    }
    for option, template in templates.items():
        if template is not None and "{file}" not in template:
            print(f"error: {option}: the command needs a {{file}} placeholder", file=sys.stderr)
            return None
    if args.impl_recipe is not None and "{recipe}" not in args.impl_recipe:
        print("error: --impl-recipe: the command needs a {recipe} placeholder", file=sys.stderr)
        return None
    return Command(args.impl, args.impl_solve, args.impl_recipe, args.timeout)


def _run_with_progress(cases, impl, bless: bool):
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

    from abpl.conformance.runner import run_cases

    console = Console(stderr=True)
    with Progress(
        TextColumn("[bold]conformance"),
        BarColumn(),
        MofNCompleteColumn(),
        TextColumn("{task.description}"),
        console=console,
        transient=True,
        disable=not console.is_terminal,
    ) as progress:
        task = progress.add_task("", total=len(cases))

        def done(outcome) -> None:
            progress.update(task, advance=1, description=outcome.case.name)

        return run_cases(cases, impl, bless=bless, on_done=done)


def _print_report(outcomes, name: str) -> None:
    from rich.console import Console
    from rich.markup import escape
    from rich.table import Table

    from abpl.conformance.reports import by_area, summary

    console = Console(highlight=False)
    table = Table(title=f"ABPL conformance: {escape(name)}")
    table.add_column("feature area")
    for column in ("cases", "pass", "fail", "skip"):
        table.add_column(column, justify="right")
    for area, counts in by_area(outcomes).items():
        fail = counts["fail"]
        table.add_row(
            area,
            str(counts["cases"]),
            str(counts["pass"]),
            f"[bold red]{fail}[/]" if fail else "0",
            str(counts["skip"]),
        )
    console.print(table)
    for o in outcomes:
        if o.status == "fail":
            console.print(f"[bold red]FAIL[/] {escape(o.case.name)}")
            for problem in o.problems:
                console.print(f"  {escape(problem)}")
    skipped = Counter(reason for o in outcomes for reason in o.skipped)
    for reason, count in sorted(skipped.items()):
        console.print(f"skipped {count}x {escape(reason)}")
    total = summary(outcomes)
    console.print(
        f"{total['cases']} case{'s' if total['cases'] != 1 else ''}: {total['pass']} passed, {total['fail']} failed, "
        f"{total['skip']} skipped"
    )
