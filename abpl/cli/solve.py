"""`abpl compile` and `abpl solve` (registered here; `abpl check` imports none of it)."""

from __future__ import annotations

import json
import sys
from pathlib import Path


def register(sub) -> None:
    comp = sub.add_parser("compile", help="lower an ABPL file to PDDL")
    comp.add_argument("file", metavar="FILE")
    comp.add_argument(
        "-o",
        "--out",
        required=True,
        metavar="DIR",
        help="folder for domain.pddl, problem.pddl and names.json",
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
        "--optimal", action="store_true", help="add a plan-length metric, as optimal planners need"
    )
    comp.add_argument(
        "--strips", action="store_true", help="positive STRIPS: compile negative preconditions away"
    )
    comp.set_defaults(handler=cmd_compile)

    solve = sub.add_parser("solve", help="compile, plan, and print the recipe")
    solve.add_argument("file", metavar="FILE")
    solve.add_argument("--optimal", action="store_true", help="optimal plan (astar(lmcut()))")
    solve.add_argument("--planner", metavar="NAME", help="any installed unified-planning engine")
    solve.add_argument("--timeout", type=float, metavar="S", help="planner time limit (seconds)")
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.add_argument("--no-symmetry", action="store_true", help="keep group symmetry")
    solve.add_argument(
        "--no-counting", action="store_true", help="name every group member (no counts)"
    )
    solve.add_argument("-o", "--out", metavar="FILE", help="also write the recipe to FILE")
    solve.set_defaults(handler=cmd_solve)


def _check(args):
    from abpl.api import check_text
    from abpl.cli.common import read_input

    loaded = read_input(args.file)
    if loaded is None:
        return None
    name, text, base = loaded
    return check_text(text, name, base)


def cmd_compile(args) -> int:
    from abpl.cli.common import EXIT_ERRORS, EXIT_OK, print_diagnostics
    from abpl.lower import LowerOptions
    from abpl.lower.pddl import save_pddl, write_pddl
    from abpl.pipeline import compile_checked

    checked = _check(args)
    if checked is None:
        return EXIT_ERRORS
    lowered = compile_checked(
        checked,
        LowerOptions(
            symmetry=not args.no_symmetry, counting=not args.no_counting, positive=args.strips
        ),
    )
    print_diagnostics(checked.sink)
    if lowered is None or checked.sink.has_errors:
        return EXIT_ERRORS
    if args.explain:
        for line in lowered.explain():
            print(f"note: {line}", file=sys.stderr)
    text, _ = write_pddl(lowered, optimal=args.optimal)
    for path in save_pddl(text, Path(args.out)):
        print(path)
    return EXIT_OK


def cmd_solve(args) -> int:
    from abpl.cli.common import (
        EXIT_ERRORS,
        EXIT_NO_ANSWER,
        EXIT_OK,
        EXIT_UNSOLVABLE,
        print_diagnostics,
    )
    from abpl.lift.recipe import recipe_text
    from abpl.lower import LowerOptions
    from abpl.pipeline import solve_checked
    from abpl.solve.engine import PlannerUnavailable

    checked = _check(args)
    if checked is None:
        return EXIT_ERRORS
    if args.timeout is not None and args.timeout <= 0:
        print("error: --timeout must be positive", file=sys.stderr)
        return EXIT_ERRORS
    try:
        sol = solve_checked(
            checked,
            planner=args.planner,
            optimal=args.optimal,
            timeout=args.timeout,
            options=LowerOptions(symmetry=not args.no_symmetry, counting=not args.no_counting),
        )
    except PlannerUnavailable as err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_NO_ANSWER
    print_diagnostics(checked.sink)
    if sol.status == "errors":
        if args.json:
            print(
                json.dumps(
                    {
                        "status": "errors",
                        "steps": [],
                        "planner": args.planner or "",
                        "time_s": 0.0,
                        "expanded_states": None,
                    }
                )
            )
        return EXIT_ERRORS
    if args.json:
        print(json.dumps(sol.as_json(), indent=2))
    elif sol.status in ("solved", "solved-optimally"):
        sys.stdout.write(recipe_text(sol.steps))
        kind = "optimal" if sol.status == "solved-optimally" else "plan"
        print(
            f"// {kind}: {len(sol.steps)} steps, {sol.planner}, {sol.time_s:.2f} s"
            + (
                f", {sol.expanded_states} states expanded"
                if sol.expanded_states is not None
                else ""
            ),
            file=sys.stderr,
        )
    elif sol.status == "unsolvable":
        print(f"unsolvable: {sol.planner} proved that no plan reaches the goals", file=sys.stderr)
    else:
        print(f"no answer: {sol.detail}", file=sys.stderr)
    if args.out and sol.steps:
        Path(args.out).write_text(recipe_text(sol.steps), encoding="utf-8")
    return {"solved": EXIT_OK, "solved-optimally": EXIT_OK, "unsolvable": EXIT_UNSOLVABLE}.get(
        sol.status, EXIT_NO_ANSWER
    )
