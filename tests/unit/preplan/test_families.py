"""Generated furniture families (families.py): drawn right, recovered, and when perturbed."""

from __future__ import annotations

import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from ikeabot.kit import load_kit
from ikeabot.preplan import PreplanParams, preplan
from ikeabot.problems import ProblemSink
from tests.unit.preplan.families import FAMILIES, write
from tests.unit.preplan.perturb import LEVELS, perturb, pose_errors, recovered

LEVEL = {level.name: level for level in LEVELS}


@pytest.mark.parametrize("family", sorted(FAMILIES))
def test_the_drawn_family_assembles_as_designed(family: str, tmp_path: Path) -> None:
    """The apron table's legs, each held by one screw, are turned so their rail holes face
    the other legs (free holes facing into the build); the wide shelf's divider is not
    doubled against a side, which would leave boards butted end to end (odd joins)."""
    path, truth = write(FAMILIES[family](), tmp_path / family)
    case = perturb(load_kit(path), truth, LEVEL["exact"], 0, tmp_path / "copy")
    result = preplan(load_kit(case.path))
    assert result.assembly is not None, result.failure
    assert max(pose_errors(case, result)) <= 1e-3, pose_errors(case, result)


def test_a_misdrawn_family_is_refused() -> None:
    """The design check fails for a hole that meets no other hole."""
    design = FAMILIES["chair"]()
    broken = type(design)(design.name, design.types, design.parts[:-1], design.fasteners)
    with pytest.raises(AssertionError, match="meets"):
        write(broken, Path(tempfile.mkdtemp()))


@pytest.mark.slow
@settings(
    max_examples=6, deadline=None, derandomize=True, suppress_health_check=[HealthCheck.too_slow]
)
@given(
    seed=st.integers(0, 2**31 - 1),
    case=st.sampled_from([("chair", "real"), ("tall_shelf", "mild"), ("apron_table", "real")]),
)
def test_perturbed_families_are_recovered(seed: int, case: tuple[str, str]) -> None:
    """The chair and the apron table real-like, the tall shelf mildly perturbed. (The real-like tall shelf is
    recovered in 4 of 6 cases: bench/bench_preplan.py --families tall_shelf counts.)"""
    family, level = case
    with tempfile.TemporaryDirectory() as tmp:
        path, truth = write(FAMILIES[family](), Path(tmp) / family)
        case_kit = perturb(load_kit(path), truth, LEVEL[level], seed, Path(tmp) / "copy")
        result = preplan(load_kit(case_kit.path, ProblemSink()), PreplanParams(timeout=60))
        assert recovered(case_kit, result), [round(e, 4) for e in pose_errors(case_kit, result)]


@pytest.mark.slow
def test_a_bookcase_whose_plinths_overlap_the_lowest_shelf_is_recovered() -> None:
    """Mildly perturbed (primitives grown up to 2 mm), the bookcase's plinths overlap the
    lowest shelf, which rests on them unjoined, by more than 2 mm: the allowance between
    unjoined parts, relative to the thinner part (at most 4 mm), lets the plinth stand
    upright instead of turning flat about its dowels."""
    with tempfile.TemporaryDirectory() as tmp:
        path, truth = write(FAMILIES["bookcase"](), Path(tmp) / "bookcase")
        case_kit = perturb(load_kit(path), truth, LEVEL["mild"], 0, Path(tmp) / "copy")
        result = preplan(load_kit(case_kit.path, ProblemSink()), PreplanParams(timeout=60))
        assert recovered(case_kit, result), [round(e, 4) for e in pose_errors(case_kit, result)]
