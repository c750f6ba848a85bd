"""`abpl solve` (registered here; `abpl check` imports none of it)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path


def register(sub) -> None:
    solve = sub.add_parser("solve", help="compile, plan, and print the recipe")
    solve.add_argument("file", metavar="FILE")
    solve.add_argument("--optimal", action="store_true", help="optimal plan (astar(lmcut()))")
    solve.add_argument(
        "--planner",
        metavar="NAME",
        help="a unified-planning engine instead of Fast Downward run directly "
        "(an unknown name lists the installed ones)",
    )
    solve.add_argument(
        "--timeout",
        type=_argument("timeout"),
        metavar="S",
        help="time limit for the whole command, in seconds",
    )
    solve.add_argument(
        "--memory",
        type=_argument("memory"),
        metavar="SIZE",
        help="memory limit of the planner process, e.g. 2G or 512M (default: half the RAM)",
    )
    solve.add_argument("--json", action="store_true", help="print one JSON object")
    solve.add_argument("--no-symmetry", action="store_true", help="keep group symmetry")
    solve.add_argument(
        "--no-counting", action="store_true", help="name every group member (no counts)"
    )
    solve.add_argument("-o", "--out", metavar="FILE", help="also write the recipe to FILE")
    solve.set_defaults(handler=cmd_solve)


def _argument(what: str):
    """An argparse `type` for `--timeout`/`--memory`: `abpl.solve.limits.parse_WHAT`,
    imported only when the option is given (`abpl check` imports nothing of abpl.solve)."""

    def convert(text: str):
        from abpl.solve import limits

        try:
            return getattr(limits, f"parse_{what}")(text)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    convert.__name__ = what  # argparse names the type in its messages
    return convert


def _check(args):
    from abpl.api import check_text
    from abpl.cli.common import read_input

    loaded = read_input(args.file)
    if loaded is None:
        return None
    name, text, base = loaded
    return check_text(text, name, base)


def cmd_solve(args) -> int:
    """Check, lower, plan, lift and replay, all under `--timeout`; SIGTERM and Ctrl-C
    unwind through the planner runner, which kills its children and removes its scratch."""
    from abpl.cli.common import EXIT_USAGE, output_file_problem
    from abpl.solve.limits import Deadline, Terminated, TimeLimit, armed, sigterm_raises

    if args.out:
        problem = output_file_problem(args.out)
        if problem:
            print(f"error: -o {args.out}: {problem}", file=sys.stderr)
            return EXIT_USAGE
    deadline = Deadline(args.timeout)
    try:
        with sigterm_raises(), armed(deadline):
            return _solve(args, deadline)
    except TimeLimit:
        return _no_answer(args, f"the time limit ({deadline.seconds:g} s) ran out while checking")
    except Terminated:
        print("terminated", file=sys.stderr)
        return 128 + 15


def _solve(args, deadline) -> int:
    from abpl.cli.common import (
        EXIT_ERRORS,
        EXIT_NO_ANSWER,
        EXIT_OK,
        EXIT_UNSOLVABLE,
        EXIT_USAGE,
        print_diagnostics,
    )
    from abpl.lift.recipe import recipe_text
    from abpl.lower import LowerOptions
    from abpl.pipeline import solve_checked
    from abpl.solve.engine import PlannerUnavailable, UnknownPlanner
    from abpl.solve.limits import default_memory

    checked = _check(args)
    if checked is None:
        return EXIT_ERRORS
    try:
        sol = solve_checked(
            checked,
            planner=args.planner,
            optimal=args.optimal,
            options=LowerOptions(symmetry=not args.no_symmetry, counting=not args.no_counting),
            memory=args.memory or default_memory(),
            deadline=deadline,
        )
    except UnknownPlanner as err:
        print(f"error: {err}", file=sys.stderr)
        print("  = note: installed planners: " + ", ".join(err.available), file=sys.stderr)
        print(
            "  = help: leave out --planner to run Fast Downward directly (the default)",
            file=sys.stderr,
        )
        return EXIT_USAGE
    except PlannerUnavailable as err:
        print(f"error: {err}", file=sys.stderr)
        return EXIT_NO_ANSWER
    print_diagnostics(checked.sink)
    if sol.status == "errors":
        if args.json:
            print(_unplanned_json(args, "errors"))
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
        try:
            Path(args.out).write_text(recipe_text(sol.steps), encoding="utf-8")
        except OSError as err:
            print(f"error: -o {args.out}: cannot write: {err.strerror or err}", file=sys.stderr)
            return EXIT_USAGE
    return {"solved": EXIT_OK, "solved-optimally": EXIT_OK, "unsolvable": EXIT_UNSOLVABLE}.get(
        sol.status, EXIT_NO_ANSWER
    )


def _no_answer(args, why: str) -> int:
    from abpl.cli.common import EXIT_NO_ANSWER

    if args.json:
        print(_unplanned_json(args, "no-answer", detail=why))
    else:
        print(f"no answer: {why}", file=sys.stderr)
    return EXIT_NO_ANSWER


def _unplanned_json(args, status: str, **extra: str) -> str:
    """The --json answer of a solve that ran no planner (`status`), `extra` keys last."""
    return json.dumps(
        {
            "status": status,
            "steps": [],
            "planner": args.planner or "",
            "time_s": 0.0,
            "expanded_states": None,
            **extra,
        }
    )
