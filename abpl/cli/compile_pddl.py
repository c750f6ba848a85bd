"""`abpl compile`: ABPL to PDDL files (one program, or several instances of one domain)."""

from __future__ import annotations

import sys
from pathlib import Path


def register(sub) -> None:
    comp = sub.add_parser(
        "compile",
        help="lower ABPL to PDDL",
        description="Lower one ABPL program to domain.pddl, problem.pddl and names.json; or "
        "several instance files that import one domain file to one domain.pddl and a "
        "problem-NAME.pddl (and names-NAME.json) per instance, IPC style.",
    )
    comp.add_argument("files", nargs="+", metavar="FILE")
    comp.add_argument(
        "-o",
        "--out",
        required=True,
        metavar="DIR",
        help="folder for the PDDL files and the name tables",
    )
    comp.add_argument("--no-symmetry", action="store_true", help="keep group symmetry")
    comp.add_argument(
        "--no-counting", action="store_true", help="name every group member (no counts)"
    )
    comp.add_argument(
        "--explain",
        action="store_true",
        help="say what the lowering did, and which groups it counted",
    )
    comp.add_argument(
        "--optimal",
        action="store_true",
        help="accepted for compatibility: the PDDL is the same (plan length is the default "
        "metric, and action costs come with their own)",
    )
    comp.add_argument(
        "--strips", action="store_true", help="positive STRIPS: compile negative preconditions away"
    )
    comp.set_defaults(handler=cmd_compile)


def cmd_compile(args) -> int:
    from abpl.cli.common import (
        EXIT_ERRORS,
        EXIT_OK,
        EXIT_USAGE,
        output_dir_problem,
        print_diagnostics,
        read_input,
    )
    from abpl.lower import LowerOptions
    from abpl.lower.pddl import PddlText, save_pddl
    from abpl.pipeline import compile_files

    problem = output_dir_problem(args.out)
    if problem:
        print(f"error: -o {args.out}: {problem}", file=sys.stderr)
        return EXIT_USAGE
    if len(args.files) > 1 and "-" in args.files:
        print("error: several instances are read from files, not stdin", file=sys.stderr)
        return EXIT_USAGE
    if len({Path(f).stem for f in args.files}) != len(args.files):
        print(
            "error: the instance files need different names (one problem file each)",
            file=sys.stderr,
        )
        return EXIT_USAGE
    paths, sources = [], []
    for name in args.files:
        loaded = read_input(name)
        if loaded is None:
            return EXIT_ERRORS
        display, text, _ = loaded
        paths.append(Path(display))
        sources.append(text)
    options = LowerOptions(
        symmetry=not args.no_symmetry, counting=not args.no_counting, positive=args.strips
    )
    compiled = compile_files(paths, sources, options)
    print_diagnostics(compiled.sink)
    if compiled.sink.has_errors or not compiled.problems:
        return EXIT_ERRORS
    if args.explain:
        for line in dict.fromkeys(compiled.explain):
            print(f"note: {line}", file=sys.stderr)
    out = Path(args.out)
    written: list[Path] = []
    try:
        for stem, problem_text in compiled.problems.items():
            text = PddlText(compiled.domain, problem_text, compiled.names[stem])
            if len(compiled.problems) == 1:
                written += save_pddl(text, out)
            else:
                written += save_pddl(text, out, f"problem-{stem}.pddl", f"names-{stem}.json")
    except OSError as err:
        print(f"error: -o {args.out}: cannot write: {err.strerror or err}", file=sys.stderr)
        return EXIT_USAGE
    for path in dict.fromkeys(written):
        print(path)
    return EXIT_OK
