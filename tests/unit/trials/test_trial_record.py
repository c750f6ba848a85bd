"""A trial never raises: a crash is a record with its seed and a command to rerun it."""

from __future__ import annotations

from pathlib import Path

from ikeabot.trials.episode import record, run_trial


def test_a_crashing_trial_is_recorded_with_its_seed(tmp_path: Path) -> None:
    rec = run_trial("lack", 17, "bogus=1", str(tmp_path / "o"), 10.0)  # raises inside
    assert rec["seed"] == 17 and rec["crashed"] and not rec["success"]
    assert rec["why"].startswith("crashed: FaultSpecError") and "Traceback" in rec["traceback"]
    assert "--seed 17" in rec["rerun"]


def test_record_counts_faults_and_recoveries() -> None:
    report = {
        "success": False,
        "verdict": "no recipe for assembler",
        "makespan_s": 99.0,
        "faults": {
            "injected": [{"kind": "drop"}, {"kind": "drop"}, {"kind": "breakdown"}],
            "local_recoveries": [{"kind": "regrasp"}],
            "replans": [{"reason": "assembler_2 broke down"}],
            "divergences": [],
            "broken": ["assembler_2"],
        },
        "final_pose_error": {"leg[0]": {"position_m": 0.002, "rotation_deg": 1.0}},
    }
    rec = record(report, 3, "ikeabot demo ...", 1.0)
    assert rec["faults_by_kind"] == {"drop": 2, "breakdown": 1}
    assert rec["recoveries_by_kind"] == {"regrasp": 1, "replan": 1}
    assert rec["why"] == "the crew cannot finish: no recipe for assembler"
    assert rec["worst_position_mm"] == 2.0 and rec["replans"] == 1


def test_a_failed_run_names_the_parts_it_left_out_of_place() -> None:
    from ikeabot.trials.stats import summarise

    report = {
        "success": False,
        "verdict": "gave up after 6 re-plans",
        "faults": {"injected": [], "local_recoveries": [], "replans": []},
        "tolerance": {"position_m": 0.005, "rotation_deg": 3.0},
        "final_pose_error": {
            "table_top": {"position_m": 0.0, "rotation_deg": 0.0, "spot": None},
            "leg[0]": {"position_m": 0.001, "rotation_deg": 0.5, "spot": "table_top.hole[0]"},
            "leg[1]": {"position_m": 1.25, "rotation_deg": 90.0, "spot": "table_top.hole[1]"},
        },
    }
    rec = record(report, 5, "ikeabot demo ...", 1.0)
    assert rec["not_in_place"] == [
        {"part": "leg[1]", "spot": "table_top.hole[1]", "position_mm": 1250.0, "rotation_deg": 90.0}
    ]
    ok = record({**report, "success": True, "final_pose_error": {}}, 6, "x", 1.0)
    s = summarise([rec, ok])
    assert s["failures"] == [
        {
            "seed": 5,
            "why": "the crew cannot finish: gave up after 6 re-plans",
            "not_in_place": ["leg[1]"],
        }
    ]
    assert s["unexplained"] == 0 and s["assembled_with_parts_not_in_place"] == 0
