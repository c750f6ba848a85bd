"""The `ikeabot` command line: a thin layer over the demo and the preplanner.

    ikeabot demo KIT --out DIR [--seed N] [--gui] [--robots NAME,...] [--faults SPEC]
    ikeabot trials KIT --runs N [--faults SPEC] [--seed S] [--workers W] [--address ADDR]
    ikeabot blueprint KIT.yaml -o DIR [--robots ...]

KIT is a kit name under examples/kits (`lack`, `stool`, ...) or the path of a kit YAML;
`--kit KIT` says the same. Problems are rendered here, in one place (`ikeabot.problems`).
Exit status: 0 success, 1 the run failed or bad input, 2 usage, 3 the kit cannot be built
(no assembly, no recipe, or beyond what the robots can do), 4 the robots still working
cannot finish (docs/faults.md), 70 internal error (a bug).
"""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import sys
import traceback
from pathlib import Path

from ikeabot.problems import EXIT_BUG, EXIT_FAILED, EXIT_OK, EXIT_USAGE, BackendError, Problem

ROOT = Path(__file__).resolve().parents[1]
KITS_DIR = ROOT / "examples" / "kits"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="ikeabot",
        description="IkeaBot: furniture assembly from part geometry to robots in simulation.",
    )
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")
    demo = sub.add_parser("demo", help="run the whole chain in simulation and report on it")
    demo.add_argument(
        "kit",
        nargs="?",
        metavar="KIT",
        help=f"a kit name under examples/kits ({', '.join(kit_names()) or 'none found'}) "
        "or the path of a kit YAML",
    )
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
        metavar="KIT",
        help="the same as the KIT argument (a name or a kit YAML)",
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
    demo.add_argument(
        "--faults",
        default="",
        metavar="SPEC",
        help="inject faults, e.g. drop=0.1,jam=0.1,breakdown=assembler@120 (docs/faults.md)",
    )
    from ikeabot.trials.cli import register as register_trials

    register_trials(sub)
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


@contextlib.contextmanager
def _sigterm_as_interrupt():
    """SIGTERM stops the demo as Ctrl-C does, so the run still writes its partial report."""

    def interrupt(signum, frame):
        raise KeyboardInterrupt

    try:
        previous = signal.signal(signal.SIGTERM, interrupt)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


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
        if args.command == "trials":
            from ikeabot.trials.cli import cmd_trials

            return cmd_trials(args)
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


def kit_names() -> list[str]:
    """The kits shipped under examples/kits (a folder with a YAML of its name)."""
    if not KITS_DIR.is_dir():
        return []
    return sorted(d.name for d in KITS_DIR.iterdir() if (d / f"{d.name}.yaml").is_file())


def resolve_kit(text: str) -> Path:
    """A kit name (`stool`) or a path (`my/kit.yaml`) as the kit file's path."""
    path = Path(text)
    if path.suffix in (".yaml", ".yml") or path.is_file() or "/" in text:
        if not path.is_file():
            raise BackendError(Problem(f"no such kit file: {path}", "KIT", exit_code=EXIT_FAILED))
        return path
    named = KITS_DIR / text / f"{text}.yaml"
    if named.is_file():
        return named
    raise BackendError(
        Problem(
            f"no kit called `{text}` (looked for {named})",
            "KIT",
            exit_code=EXIT_USAGE,
            notes=(f"kits here: {', '.join(kit_names()) or 'none'}; or give a kit YAML path",),
        )
    )


def default_kit(name: str) -> Path | None:
    """The shipped kit called `name`, or None."""
    try:
        return resolve_kit(name)
    except BackendError:
        return None


def cmd_demo(args) -> int:
    # `--kit` names the kit when given (the old `demo lack --kit FILE` form keeps working)
    text = args.kit_file or args.kit
    if not text:
        print(Problem("give a KIT (a name or a kit YAML)", "KIT").render(), file=sys.stderr)
        return EXIT_USAGE
    try:
        from ikeabot.demo.run import DEFAULT_ROBOTS, DemoOptions, run_demo
    except ImportError as err:
        print(
            Problem(f"the demo needs the robot extras (pybullet, pin, ...): {err}").render(),
            file=sys.stderr,
        )
        return EXIT_FAILED
    robots = tuple(r.strip() for r in args.robots.split(",")) if args.robots else DEFAULT_ROBOTS
    problem = _robots_problem(robots)
    if problem is not None:
        print(f"ikeabot demo: error: argument --robots: {problem}", file=sys.stderr)
        return EXIT_USAGE
    from ikeabot.faults import FaultSpecError, parse_faults

    try:
        faults = parse_faults(args.faults)
        faults.check_robots(r.split(":")[0].strip() for r in robots)
    except FaultSpecError as err:
        print(Problem(err.message, f"--faults: {err.where}").render(), file=sys.stderr)
        return EXIT_USAGE
    try:
        kit = resolve_kit(text)
        opts = DemoOptions(
            faults=faults,
            kit=kit,
            out=Path(args.out),
            seed=args.seed,
            gui=args.gui,
            robots=robots,
            frame_period=0.0 if args.no_gif else 1.0,
            progress=not args.no_progress,
        )
        with _sigterm_as_interrupt():
            result = run_demo(opts, log=lambda s: print(s, file=sys.stderr))
    except BackendError as err:
        print(err.render(), file=sys.stderr)
        return err.exit_code
    except OSError as err:
        where = err.filename or args.out
        print(Problem(f"{err.strerror or err}", str(where)).render(), file=sys.stderr)
        return EXIT_FAILED
    r = result.report
    if r.get("interrupted"):
        print(f"interrupted: partial report in {result.out / 'report.json'}", file=sys.stderr)
        return 130
    worst = max(r["final_pose_error"].values(), key=lambda e: e["position_m"])
    print(
        f"{'assembled' if r['success'] else 'FAILED'} {kit.stem}: makespan {r['makespan_s']:.1f} s "
        f"(lower bound {r['lower_bound_s']:.1f} s, ratio {r['ratio']}), worst part "
        f"{worst['position_m'] * 1000:.2f} mm, {'upright' if r['upright'] else 'not upright'}"
        f"; wall {r['wall_s']['total_s']:.1f} s; wrote {result.out / 'report.json'}"
    )
    if result.verdict is not None:
        from ikeabot.recovery import EXIT_CREW_CANNOT_FINISH

        print(f"  = verdict: the crew cannot finish: {result.verdict}", file=sys.stderr)
        return EXIT_CREW_CANNOT_FINISH
    if not r["success"] and r.get("aborted"):
        print(f"  = note: {r['aborted']}", file=sys.stderr)
    return EXIT_OK if r["success"] else EXIT_FAILED


if __name__ == "__main__":
    raise SystemExit(main())
