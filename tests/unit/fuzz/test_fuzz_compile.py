"""Fuzzing past the front end (issue 14): lowering, PDDL writing, recipes, the kit loader and
the preplanner. No mutant may be an internal error. The big run (20,000 programs, 2,000 kits)
is bench/fuzz_hardening.py; here a few hundred, deterministic.
"""

from __future__ import annotations

import random

import pytest
from fuzzing import PROGRAM_WORDS, TOKEN, fuzz_kits, fuzz_programs, mutate

PROGRAMS = 240
KITS = 120


def _show(crashes) -> str:
    return "\n\n".join(
        f"{label}: {error}\n--- input ---\n{text}" for label, error, text in crashes[:3]
    )


def test_programs_and_recipes_never_crash_the_compiler() -> None:
    programs, recipes = fuzz_programs(PROGRAMS, seed=20260514)
    assert not programs.crashes, _show(programs.crashes)
    assert not recipes.crashes, _show(recipes.crashes)
    # the mutants do reach the lowering and the PDDL writer, and recipes the interpreter
    assert programs.deeper > PROGRAMS // 5
    assert recipes.runs > PROGRAMS // 3


def test_kits_never_crash_the_loader_or_the_preplanner() -> None:
    kits = fuzz_kits(KITS, seed=20260514)
    assert not kits.crashes, _show(kits.crashes)
    assert kits.accepted >= 1 and kits.deeper >= 1


def test_mutation_is_deterministic() -> None:
    text = "type T { property(bool) b; }\nobject t(T){}\n"
    first = [mutate(text, random.Random(3), PROGRAM_WORDS, TOKEN) for _ in range(20)]
    again = [mutate(text, random.Random(3), PROGRAM_WORDS, TOKEN) for _ in range(20)]
    assert first == again


@pytest.mark.slow
def test_a_larger_run() -> None:
    programs, recipes = fuzz_programs(2000, seed=7)
    kits = fuzz_kits(400, seed=7)
    assert not (programs.crashes or recipes.crashes or kits.crashes), _show(
        programs.crashes + recipes.crashes + kits.crashes
    )
