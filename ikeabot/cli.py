"""The `ikeabot` command line: a thin layer over the demo and the preplanner.

    ikeabot demo lack --out DIR [--seed N] [--gui] [--kit KIT.yaml] [--robots NAME,...]
    ikeabot blueprint KIT.yaml -o DIR [--robots ...]

Exit status: 0 success, 1 the run failed or bad input, 2 usage, 3 no assembly or no recipe,
70 internal error (a bug).
"""

from __future__ import annotations

import argparse
import os
import sys
import traceback
from pathlib import Path

EXIT_OK, EXIT_FAILED, EXIT_USAGE, EXIT_BUG = 0, 1, 2, 70
ROOT = Path(__file__).resolve().parents[1]
KITS = {"lack": ("examples/kits/lack/lack.yaml",)}


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ikeabot",
        description="IkeaBot: furniture assembly from part geometry to robots in simulation.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    demo = sub.add_parser("demo", help="run the whole chain in simulation and report on it")
    demo.add_argument("kit", choices=sorted(KITS), help="which furniture (lack)")
    demo.add_argument("--out", required=True, metavar="DIR", help="directory to write into")
    demo.add_argument(
        "--seed",
        type=_seed,
        default=0,
        metavar="N",
        help="moves the parts and robots a little (0: the nominal cell)",
    )
    demo.add_argument("--gui", action="store_true", help="show the pybullet window")
    demo.add_argument(
        "--kit",
        dest="kit_file",
        metavar="KIT.yaml",
        help="the kit file (default: the project's Lack kit)",
    )
    demo.add_argument(
        "--robots",
        default=None,
        metavar="NAME,...",
        help="the robots of the blueprint (default: deliverer,assembler,"
        "assembler_2; the paper had deliverer,assembler)",
    )
    demo.add_argument("--no-gif", action="store_true", help="skip the animation (faster)")
    demo.add_argument("--no-progress", action="store_true", help="no progress bar")
    blueprint = sub.add_parser(
        "blueprint", add_help=False, help="the geometric preplanner: KIT.yaml -o DIR"
    )
    blueprint.add_argument("args", nargs=argparse.REMAINDER)
    return parser


def _seed(text: str) -> int:
    """A seed for numpy's generator: a whole number, 0 or more."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"must be 0 or more, got {value}")
    return value


def _robots_problem(robots: tuple[str, ...]) -> str | None:
    """Why `--robots` cannot be used, in the demo's own words (not the preplanner's usage)."""
    from ikeabot.blueprint.robots import parse_robots, robot_problem

    try:
        return robot_problem(parse_robots(",".join(robots)), ())
    except ValueError as err:
        return str(err)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv[:1] == ["blueprint"]:
        return cmd_blueprint(argv[1:])
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as stop:
        return stop.code if isinstance(stop.code, int) else EXIT_USAGE
    try:
        return cmd_demo(args)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    except Exception as err:  # noqa: BLE001 - the last line of defence: a bug, reported as such
        return report_bug(err)


def report_bug(err: BaseException) -> int:
    print(f"error: internal error: {type(err).__name__}: {err}", file=sys.stderr)
    print(
        "  = note: this is a bug in ikeabot; please report it with the command line",
        file=sys.stderr,
    )
    if os.environ.get("IKEABOT_BACKTRACE"):
        traceback.print_exc()
    else:
        print("  = note: set IKEABOT_BACKTRACE=1 to see the backtrace", file=sys.stderr)
    return EXIT_BUG


def cmd_blueprint(argv: list[str]) -> int:
    try:
        from ikeabot.blueprint import cli_main
    except ImportError as err:
        print(
            f"error: the geometric preplanner (ikeabot.blueprint) cannot be loaded: {err}",
            file=sys.stderr,
        )
        return EXIT_BUG
    try:
        return cli_main(argv)
    except Exception as err:  # noqa: BLE001
        return report_bug(err)


def default_kit(name: str) -> Path | None:
    for rel in KITS[name]:
        path = (ROOT / rel).resolve()
        if path.is_file():
            return path
    return None


def cmd_demo(args) -> int:
    from ikeabot.demo import DemoError

    kit = Path(args.kit_file) if args.kit_file else default_kit(args.kit)
    if kit is None:
        print(
            f"error: no {args.kit} kit found (looked for {', '.join(KITS[args.kit])} in "
            f"{ROOT}); give one with --kit",
            file=sys.stderr,
        )
        return EXIT_FAILED
    try:
        from ikeabot.demo.run import DEFAULT_ROBOTS, DemoOptions, run_demo
    except ImportError as err:
        print(
            f"error: the demo needs the robot extras (pybullet, pin, ...): {err}", file=sys.stderr
        )
        return EXIT_FAILED
    robots = tuple(r.strip() for r in args.robots.split(",")) if args.robots else DEFAULT_ROBOTS
    problem = _robots_problem(robots)
    if problem is not None:
        print(f"ikeabot demo: error: argument --robots: {problem}", file=sys.stderr)
        return EXIT_USAGE
    opts = DemoOptions(
        kit=kit,
        out=Path(args.out),
        seed=args.seed,
        gui=args.gui,
        robots=robots,
        frame_period=0.0 if args.no_gif else 1.0,
        progress=not args.no_progress,
    )
    try:
        result = run_demo(opts, log=lambda s: print(s, file=sys.stderr))
    except DemoError as err:
        print(f"error: {err}", file=sys.stderr)
        return err.code if err.code in (1, 2, 3, 70) else EXIT_FAILED
    except OSError as err:
        print(f"error: {err.filename or args.out}: {err.strerror or err}", file=sys.stderr)
        return EXIT_FAILED
    r = result.report
    worst = max(r["final_pose_error"].values(), key=lambda e: e["position_m"])
    print(
        f"{'assembled' if r['success'] else 'FAILED'}: makespan {r['makespan_s']:.1f} s "
        f"(lower bound {r['lower_bound_s']:.1f} s, ratio {r['ratio']}), worst part "
        f"{worst['position_m'] * 1000:.2f} mm, table {'upright' if r['upright'] else 'not upright'}"
        f"; wall {r['wall_s']['total_s']:.1f} s; wrote {result.out / 'report.json'}"
    )
    if not r["success"] and r.get("aborted"):
        print(f"  = note: {r['aborted']}", file=sys.stderr)
    return EXIT_OK if r["success"] else EXIT_FAILED


if __name__ == "__main__":
    raise SystemExit(main())
