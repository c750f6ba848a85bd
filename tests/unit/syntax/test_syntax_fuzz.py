"""Fuzzing the front end: random truncations and token mutations of real programs.

Whatever the input, checking ends in diagnostics, never in an exception: each diagnostic has
a location inside its file, an erroneous result has at least one error, and nothing is an
internal error (E9999). Mutants that still parse must also format stably. Deterministic:
every mutant comes from a seeded generator.
"""

from __future__ import annotations

import json
import os
import random
import subprocess
import sys
from pathlib import Path

import pytest
from fuzzing import TOKEN, mutate
from reference_material import SHARED

from abpl.api import check_text, parse
from abpl.fmt import format_program

ROOT = Path(__file__).resolve().parents[3]
DATA = SHARED / "paper"  # Listing 2 seeds the fuzz when ../shared is here
FRONTEND = ROOT / "conformance" / "frontend"

EXTRA_VOCABULARY = [
    "relation",
    "static",
    "init",
    "cost",
    "forall",
    "exists",
    "in",
    "#",
    "import",
    "type",
    "object",
    "group",
    "property",
    "action",
    "goal",
    "pre",
    "post",
    "step",
    "where",
    "bool",
    "Object",
    "True",
    "False",
    "None",
    "!",
    "&&",
    "||",
    "==",
    "!=",
    "=",
    ":",
    ";",
    ",",
    ".",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    "0",
    "1",
    "3",
    "4",
    "99",
    "100001",
    "0000000000000000000007",
    '"_lib/rooms.abpl"',
    '"nowhere.abpl"',
    '""',
    '"',
    "/*",
    "*/",
    "//",
    "\n",
    "\t",
    "\r",
    "\r\n",
    " ",
    "\x0b",
    "\x0c",
    "\x00",
    "\u2028",
    "\ufeff",
    "é",
    "λ",
    "type A : A {}",
    "object x(bool){}",
    "group g(Leg)[0]{}",
]
IN_PROCESS_MUTANTS = 2400
CLI_MUTANTS = 30


def _seeds() -> list[tuple[str, str, Path]]:
    listing2 = DATA / "listing2-lack-blueprint.abpl"
    seeds = [("listing2", listing2.read_text(encoding="utf-8"), DATA)] if listing2.is_file() else []
    for path in sorted(FRONTEND.glob("ok_*.abpl")):
        seeds.append((path.stem, path.read_text(encoding="utf-8"), FRONTEND))
    return seeds


SEEDS = _seeds()
VOCABULARY = sorted(
    {t for _, text, _ in SEEDS for t in TOKEN.findall(text) if not t.isspace() and len(t) < 40}
    | set(EXTRA_VOCABULARY)
)


def mutants(count: int, seed: int) -> list[tuple[str, str, Path]]:
    rng = random.Random(seed)
    out = []
    for n in range(count):
        name, text, base = SEEDS[n % len(SEEDS)]
        out.append((f"{name}#{n}", mutate(text, rng, VOCABULARY, TOKEN), base))
    return out


def _check_locations(diags, sources, label: str) -> None:
    for d in diags:
        assert d.code != "E9999", label
        assert d.span is not None, (label, d.code, d.message)
        source = sources.get(d.span.file)
        assert source is not None, (label, d.span.file)
        lines = source.text.split("\n")
        assert 1 <= d.span.line <= len(lines), (label, d.code, d.span)
        assert 1 <= d.span.column <= len(lines[d.span.line - 1]) + 1, (label, d.code, d.span)


def test_fuzz_in_process() -> None:
    parsed = 0
    for label, text, base in mutants(IN_PROCESS_MUTANTS, seed=20130506):
        try:
            result = check_text(text, "fuzz.abpl", base)
        except Exception as err:  # noqa: BLE001 - report which mutant, then fail
            pytest.fail(f"{label}: {type(err).__name__}: {err}\n--- input ---\n{text}")
        _check_locations(result.diagnostics, result.sink.sources, label)
        if not result.ok:
            assert any(d.is_error for d in result.diagnostics), label
        program, _ = parse(text, "fuzz.abpl")
        if program is not None:
            parsed += 1
            once = format_program(program, text)
            again, sink = parse(once, "fuzz.abpl")
            assert again is not None, (label, [d.message for d in sink.diagnostics], once)
            assert again.items == program.items, label
            assert format_program(again, once) == once, label
    assert parsed > 100  # the mutants do reach the checker, not only the parser


def test_fuzz_mutants_are_deterministic() -> None:
    assert mutants(50, seed=7) == mutants(50, seed=7)
    assert len({text for _, text, _ in mutants(200, seed=7)}) > 150


def test_fuzz_through_the_cli(tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": str(ROOT), "ABPL_CACHE_DIR": str(tmp_path / "cache")}
    for n, (label, text, _) in enumerate(mutants(CLI_MUTANTS, seed=1234)):
        path = tmp_path / f"mutant{n}.abpl"
        path.write_bytes(text.encode("utf-8", "surrogatepass"))
        as_json = n % 2 == 1
        cmd = [sys.executable, "-m", "abpl", "check", str(path)] + (
            ["--format", "json"] if as_json else []
        )
        proc = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, env=env, timeout=60)
        assert proc.returncode in (0, 1), (label, proc.returncode, proc.stderr)
        assert "Traceback" not in proc.stderr and "E9999" not in proc.stderr, (label, proc.stderr)
        if as_json:
            diags = json.loads(proc.stdout)
            assert all(d["span"]["line"] >= 1 and d["span"]["column"] >= 1 for d in diags)
            assert (proc.returncode == 1) == any(d["severity"] == "error" for d in diags)
