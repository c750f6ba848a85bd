"""Property tests: the preplanner recovers the shape of perturbed kits (perturb.py)."""

from __future__ import annotations

import tempfile
from functools import cache
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ikeabot.kit import load_kit
from ikeabot.preplan import Assembly, PreplanParams, preplan
from ikeabot.problems import ProblemSink
from tests.unit.preplan.perturb import LEVELS, perturb, pose_errors, recovered

ROOT = Path(__file__).resolve().parents[3]
EXAMPLES = ROOT / "examples" / "kits"
LEVEL = {level.name: level for level in LEVELS}


@cache
def truth(kit: str) -> Assembly:
    assembly = preplan(load_kit(EXAMPLES / kit / f"{kit}.yaml")).assembly
    assert assembly is not None
    return assembly


def check(kit: str, level: str, seed: int) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        original = load_kit(EXAMPLES / kit / f"{kit}.yaml")
        case = perturb(original, truth(kit), LEVEL[level], seed, Path(tmp) / kit)
        result = preplan(load_kit(case.path, ProblemSink()), PreplanParams(timeout=30))
        assert result.assembly is not None, result.failure
        errors = pose_errors(case, result)
        assert recovered(case, result), f"seed {seed}: errors {[round(e, 4) for e in errors]}"


SETTINGS = settings(
    max_examples=4, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)


@SETTINGS
@given(
    seed=st.integers(0, 2**31 - 1),
    kit=st.sampled_from(["lack", "three_leg_stool", "cube_shelf", "bench", "bookshelf"]),
)
def test_mildly_perturbed_kits_are_recovered(seed: int, kit: str) -> None:
    """Primitives grown or shrunk by 2 mm, holes off by 0.5 mm, congruent parts split."""
    check(kit, "mild", seed)


@pytest.mark.slow
@SETTINGS
@given(seed=st.integers(0, 2**31 - 1), kit=st.sampled_from(["three_leg_stool"]))
def test_real_like_kits_are_recovered(seed: int, kit: str) -> None:
    """Primitives 12 mm short or 3 mm proud, holes off by 1 mm, split parts, frames turned.

    (The other kits recover in most but not all such cases: bench/bench_preplan.py counts.)"""
    check(kit, "real", seed)


@SETTINGS
@given(seed=st.integers(0, 2**31 - 1))
def test_real_like_cube_shelves_are_recovered_to_5_mm(seed: int) -> None:
    """Every hole 1 mm off: fitted part by part the shelves ended 5-7 mm off; the final
    refit to all joins at once (preplan/refine.py) brings them within 5 mm."""
    check("cube_shelf", "real", seed)


@SETTINGS
@given(seed=st.integers(0, 2**31 - 1))
def test_real_like_two_level_stools_are_recovered(seed: int) -> None:
    """The lower legs fit the upper table's screws too: tried first, they used up the budget
    with no assembly; the upper legs (which bring a hole to build on) now go first."""
    check("stool", "real", seed)


@SETTINGS
@given(seed=st.integers(0, 2**31 - 1), kit=st.sampled_from(["lack", "three_leg_stool"]))
def test_skewed_kits_are_recovered(seed: int, kit: str) -> None:
    """Real-like, and every hole's axis up to 3 degrees off and up to 2 mm along it, legs of
    a box and a cylinder: each leg, held by one screw, is squared to its top."""
    check(kit, "skewed", seed)


def test_the_unperturbed_kit_is_its_own_truth() -> None:
    check("cube_shelf", "exact", 0)


def test_a_wrong_assembly_is_not_recovered(tmp_path: Path) -> None:
    """The measure can fail: the Lack's legs moved to the wrong face are 5 cm off."""
    original = load_kit(EXAMPLES / "lack" / "lack.yaml")
    case = perturb(original, truth("lack"), LEVEL["exact"], 0, tmp_path / "lack")
    result = preplan(load_kit(case.path))
    assembly = result.assembly
    assert assembly is not None
    moved = assembly.parts[1].transform.copy()
    moved[2, 3] -= 0.05
    parts = (
        *assembly.parts[:1],
        type(assembly.parts[1])(
            assembly.parts[1].name, assembly.parts[1].type, assembly.parts[1].index, moved
        ),
        *assembly.parts[2:],
    )
    wrong = type(result)(
        type(assembly)(assembly.kit, parts, assembly.joins, assembly.matings, 0.0, 0.0),
        result.stats,
    )
    assert not recovered(case, wrong)
    assert max(pose_errors(case, wrong)) == pytest.approx(0.05, abs=1e-6)
