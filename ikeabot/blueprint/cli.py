"""`ikeabot blueprint KIT.yaml -o DIR [--robots ...]`: kit in; poses.json, blueprint.abpl,
blueprint.png out.

Exit status: 0 written, 1 bad input, 2 usage, 3 no plausible assembly, 70 internal error.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ikeabot.blueprint.generate import generate_abpl
from ikeabot.blueprint.poses import poses_json
from ikeabot.blueprint.robots import DEFAULT_ROBOTS, RobotDecl, parse_robots, robot_problem
from ikeabot.kit import KitError, load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.preplan.progress import search_progress
from ikeabot.problems import ProblemSink

EXIT_OK, EXIT_BAD_INPUT, EXIT_USAGE, EXIT_NO_ASSEMBLY, EXIT_BUG = 0, 1, 2, 3, 70


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ikeabot blueprint",
        description="Deduce how a kit's parts fit together and write its blueprint.",
    )
    parser.add_argument("kit", metavar="KIT.yaml", help="kit file (Listing 1 of the IkeaBot paper)")
    parser.add_argument(
        "-o", "--output", required=True, metavar="DIR", help="directory to write into"
    )
    parser.add_argument(
        "--robots",
        type=_robots,
        default=DEFAULT_ROBOTS,
        metavar="NAME[:TYPE],...",
        help="the robots of the blueprint (default: deliverer,assembler); a name starting with "
        "'deliver' is a DeliveryRobot, one starting with 'assembl' an AssemblyRobot, any "
        "other needs :DeliveryRobot or :AssemblyRobot",
    )
    parser.add_argument(
        "--timeout",
        type=_seconds,
        default=None,
        metavar="SECONDS",
        help="stop the search after this long and use the best assembly found so far",
    )
    return parser


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"not a number of seconds: '{text}'") from None
    if not value > 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"must be a positive number of seconds, got {text}")
    return value


def _robots(text: str) -> tuple[RobotDecl, ...]:
    try:
        robots = parse_robots(text)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    problem = robot_problem(robots, ())
    if problem is not None:
        raise argparse.ArgumentTypeError(problem)
    return robots


def cli_main(argv: list[str]) -> int:
    """Run the command with arguments `argv` (without the program name); return the exit status."""
    try:
        args = build_parser().parse_args(argv)
    except SystemExit as stop:  # --help, or a usage error argparse already explained
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    try:
        return _run(Path(args.kit), Path(args.output), args.robots, args.timeout)
    except KitError as err:
        print(err.render(), file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # noqa: BLE001 - the last line of defence: a bug, reported as such
        print(f"internal error (bug): {type(err).__name__}: {err}", file=sys.stderr)
        return EXIT_BUG


def _run(
    kit_path: Path, output: Path, robots: tuple[RobotDecl, ...], timeout: float | None = None
) -> int:
    from ikeabot.blueprint.render import render_assembly  # pybullet only when there is a picture

    problems = ProblemSink()
    kit = load_kit(kit_path, problems)
    for warning in problems.warnings:
        print(warning.render(), file=sys.stderr)
    problem = robot_problem(robots, (part.name for part in kit.parts))
    if problem is not None:
        print(f"error: --robots: {problem}", file=sys.stderr)
        return EXIT_USAGE
    with search_progress() as progress:
        result = preplan(kit, PreplanParams(timeout=timeout), progress)
    for note in result.notes:
        print(note.render(), file=sys.stderr)
    if result.assembly is None:
        print(f"error: {kit_path}: {result.failure}", file=sys.stderr)
        return EXIT_NO_ASSEMBLY
    assembly = result.assembly
    try:
        output.mkdir(parents=True, exist_ok=True)
        (output / "poses.json").write_text(poses_json(assembly), encoding="utf-8")
        (output / "blueprint.abpl").write_text(
            generate_abpl(assembly, robots=robots), encoding="utf-8"
        )
        render_assembly(assembly, output / "blueprint.png")
    except OSError as err:
        raise KitError(
            str(output), "-o", f"cannot write the blueprint: {err.strerror or err}"
        ) from None
    print(
        f"{kit_path}: {len(assembly.parts)} parts, {len(assembly.joins)} joins, score {assembly.score:g}; "
        f"wrote {output / 'poses.json'}, {output / 'blueprint.abpl'}, {output / 'blueprint.png'}"
    )
    return EXIT_OK
