"""`ikeabot demo` arguments refused in the demo's own words, before any simulation (issue 14)."""

from __future__ import annotations

from pathlib import Path

import pytest

from ikeabot.cli import EXIT_USAGE, main


def test_negative_seed_is_a_usage_error(tmp_path: Path, capsys) -> None:
    assert main(["demo", "lack", "--out", str(tmp_path / "o"), "--seed", "-1"]) == EXIT_USAGE
    err = capsys.readouterr().err
    assert "argument --seed: must be 0 or more, got -1" in err
    assert not (tmp_path / "o").exists()


def test_unknown_robot_is_a_usage_error_without_the_preplanner_usage(
    tmp_path: Path, capsys
) -> None:
    pytest.importorskip("pybullet")
    code = main(["demo", "lack", "--out", str(tmp_path / "o"), "--robots", "nosuch"])
    err = capsys.readouterr().err
    assert code == EXIT_USAGE
    assert "ikeabot demo: error: argument --robots: robot 'nosuch'" in err
    assert "usage: ikeabot blueprint" not in err
