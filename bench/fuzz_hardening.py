"""The big fuzz run of issue 14: mutated programs through check, fmt, lowering and PDDL
writing, random recipes against the programs that check, and mutated kits through the kit
loader and the preplanner. Prints counts; exits 1 if any mutant was an internal error (the
CLI's exit 70), showing the first few. Deterministic for a given --seed.

    .venv/bin/python bench/fuzz_hardening.py [--programs 20000] [--kits 2000] [--seed 14]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path[:0] = [str(ROOT), str(ROOT / "tests")]

from fuzzing import fuzz_kits, fuzz_programs  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--programs", type=int, default=20_000)
    ap.add_argument("--kits", type=int, default=2_000)
    ap.add_argument("--seed", type=int, default=14)
    args = ap.parse_args()
    t0 = time.perf_counter()
    programs, recipes = fuzz_programs(args.programs, args.seed)
    t1 = time.perf_counter()
    kits = fuzz_kits(args.kits, args.seed)
    t2 = time.perf_counter()
    print(f"{programs.summary('programs')} ({t1 - t0:.0f} s)")
    print(recipes.summary("recipes"))
    print(f"{kits.summary('kits')} ({t2 - t1:.0f} s)")
    crashes = programs.crashes + recipes.crashes + kits.crashes
    for label, error, text in crashes[:5]:
        print(f"\n--- {label}: {error}\n{text}")
    return 1 if crashes else 0


if __name__ == "__main__":
    raise SystemExit(main())
