"""The trials summary: Wilson interval, counts, failures explained."""

from __future__ import annotations

import pytest

from ikeabot.trials.stats import summarise, wilson


def test_wilson_interval_known_values() -> None:
    lo, hi = wilson(98, 100)
    assert lo == pytest.approx(0.9299, abs=1e-3) and hi == pytest.approx(0.9945, abs=1e-3)
    assert wilson(0, 0) == (0.0, 1.0)
    lo, hi = wilson(10, 10)
    assert hi == pytest.approx(1.0) and lo == pytest.approx(0.7225, abs=1e-3)


def test_summary_counts_crashes_and_explains_failures() -> None:
    trials = [
        {"seed": 0, "success": True, "makespan_s": 230.0, "recoveries_by_kind": {"reseat": 1}},
        {"seed": 1, "success": True, "makespan_s": 250.0, "recoveries_by_kind": {"replan": 2}},
        {"seed": 2, "success": False, "why": "the crew cannot finish: x", "replans": 1},
        {"seed": 3, "success": False, "crashed": True, "why": "crashed: RuntimeError: y"},
    ]
    s = summarise(trials)
    assert (s["runs"], s["assembled"], s["failed"], s["crashed"]) == (4, 2, 1, 1)
    assert s["makespan_s"]["median"] == 240.0
    assert s["recoveries_by_kind"] == {"replan": 2, "reseat": 1}
    assert [f["seed"] for f in s["failures"]] == [2, 3]
    assert s["replans"] == 1
