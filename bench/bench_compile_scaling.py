"""Compile time against group size, printed as figures (nothing is asserted).

One interchangeable group of N members (the symmetry encoding applies to it) is checked,
lowered and written as PDDL in this process, for N from 10 to 10,000. Each line prints the
time of check, lowering and PDDL writing, the time per member, and the ratio of each time
to the previous size's: linear growth shows as a time ratio close to the size ratio (x10),
quadratic growth as x100.

    .venv/bin/python bench/bench_compile_scaling.py [--sizes 10,100,1000,10000] [--no-symmetry]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "bench"))

from one_group import one_group  # noqa: E402


def compile_once(n: int, symmetry: bool) -> tuple[float, float, float, int]:
    """Seconds for check, lower, write; and the size of the PDDL problem in bytes."""
    from abpl.api import check_text
    from abpl.lower import LowerOptions, lower_model
    from abpl.lower.pddl import write_pddl

    t0 = time.perf_counter()
    checked = check_text(one_group(n), f"group-{n}.abpl")
    if not checked.ok:
        raise SystemExit(f"the generated program does not check: {checked.diagnostics}")
    t1 = time.perf_counter()
    lowered = lower_model(checked.model, checked.sink, LowerOptions(symmetry=symmetry))
    t2 = time.perf_counter()
    text = write_pddl(lowered)
    t3 = time.perf_counter()
    return t1 - t0, t2 - t1, t3 - t2, len(text.problem)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sizes", default="10,100,1000,10000")
    ap.add_argument("--no-symmetry", action="store_true")
    args = ap.parse_args()
    sizes = [int(s) for s in args.sizes.split(",")]
    compile_once(10, not args.no_symmetry)  # imports and parser tables, not measured
    print(f"symmetry encoding: {'off' if args.no_symmetry else 'on'}")
    print(
        f"{'members':>8} {'check s':>8} {'lower s':>8} {'write s':>8} {'total s':>8} "
        f"{'us/member':>10} {'x size':>7} {'x time':>7}"
    )
    previous: tuple[int, float] | None = None
    for n in sizes:
        check, lower, write, _ = compile_once(n, not args.no_symmetry)
        total = check + lower + write
        ratio = f"{n / previous[0]:>7.1f} {total / previous[1]:>7.1f}" if previous else f"{'':>15}"
        print(
            f"{n:>8} {check:>8.3f} {lower:>8.3f} {write:>8.3f} {total:>8.3f} "
            f"{total / n * 1e6:>10.1f} {ratio}"
        )
        previous = (n, total)


if __name__ == "__main__":
    main()
