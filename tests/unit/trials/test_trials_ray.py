"""`ikeabot trials` on a local Ray with 2 workers: bad input exits 2 before any simulation,
and a kit every trial fails on fast (exit 3 before simulation) still gives trials.json."""

from __future__ import annotations

import json
import socket
from pathlib import Path

import pytest

from ikeabot.cli import main

ROOT = Path(__file__).resolve().parents[3]
# Refused before simulation (exit 3: its seat screws face the platform as it is built).
BENCH = ROOT / "examples" / "kits" / "bench" / "bench.yaml"


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_ray_address_that_does_not_answer_exits_2(tmp_path: Path, capsys) -> None:
    pytest.importorskip("ray")
    rc = main(
        [
            "trials",
            "lack",
            "--runs",
            "2",
            "--address",
            f"127.0.0.1:{_free_port()}",
            "--out",
            str(tmp_path / "t"),
        ]
    )
    err = capsys.readouterr().err
    assert rc == 2 and "--address" in err and "nothing answers" in err
    assert not (tmp_path / "t").exists()  # nothing ran


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["--faults", "bogus=1"], "unknown fault kind"),
        (["--faults", "drop=2"], "outside [0, 1]"),
        (["--faults", "breakdown=robby@3"], "not in the crew"),
        (["--runs", "0"], "--runs"),
        (["--workers", "0"], "--workers"),
        (["--address", "nonsense"], "HOST:PORT"),
        (["--faults", "drop=shelf[9]@hand_off"], "not in the kit"),
        (["--faults", "breakdown=assembler@glue:leg[0]"], "not one of the recipe's"),
    ],
)
def test_bad_trials_input_exits_2(tmp_path: Path, capsys, args, words) -> None:
    rc = main(["trials", "lack", "--out", str(tmp_path / "t"), *args])
    assert rc == 2 and words in capsys.readouterr().err
    assert not (tmp_path / "t").exists()


@pytest.mark.skipif(not BENCH.is_file(), reason="the bench kit is not here")
def test_trials_on_local_ray_with_two_workers(tmp_path: Path, capsys) -> None:
    pytest.importorskip("ray")
    out = tmp_path / "t"
    rc = main(
        [
            "trials",
            str(BENCH),
            "--runs",
            "3",
            "--seed",
            "5",
            "--workers",
            "2",
            "--out",
            str(out),
            "--no-progress",
        ]
    )
    assert rc == 0
    doc = json.loads((out / "trials.json").read_text())
    assert [t["seed"] for t in doc["trials"]] == [5, 6, 7]
    assert all(not t["success"] and not t["crashed"] for t in doc["trials"])
    assert all("exit" not in t["why"] or t["exit_code"] == 3 for t in doc["trials"])
    assert doc["summary"]["runs"] == 3 and doc["summary"]["assembled"] == 0
    assert doc["summary"]["wilson_95"][0] == 0.0
    assert (out / "makespan.png").stat().st_size > 0
    assert "0/3 assembled" in capsys.readouterr().out
