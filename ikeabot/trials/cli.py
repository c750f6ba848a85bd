"""The `trials` subcommand's arguments (the work is in ikeabot/trials/run.py)."""

from __future__ import annotations


def register(sub) -> None:
    p = sub.add_parser("trials", help="run N seeded fault-injected episodes on Ray, summarise")
    p.add_argument("kit", metavar="KIT", help="a kit name under examples/kits or a kit YAML")
    p.add_argument("--runs", type=int, default=10, metavar="N", help="episodes (default 10)")
    p.add_argument(
        "--faults", default=None, metavar="SPEC", help="fault spec (default: docs/faults.md)"
    )
    p.add_argument(
        "--seed", type=int, default=0, metavar="S", help="first seed (runs use S..S+N-1)"
    )
    p.add_argument(
        "--workers", type=int, default=2, metavar="W", help="parallel trials (default 2)"
    )
    p.add_argument("--address", default=None, metavar="ADDR", help="an existing Ray cluster")
    p.add_argument("--out", default="trials", metavar="DIR", help="directory to write into")
    p.add_argument("--max-time", type=float, default=900.0, metavar="S", help="simulated s per run")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def cmd_trials(args) -> int:
    from ikeabot.trials.run import cmd_trials as run

    return run(args)
