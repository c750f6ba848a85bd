"""`ikeabot`: usage errors, bad input and internal errors end with a message and a status."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest

from ikeabot.cli import main

ROOT = Path(__file__).resolve().parents[3]
KIT = ROOT / "examples" / "kits" / "lack" / "lack.yaml"


def test_usage_errors_exit_2(capsys) -> None:
    assert main(["demo"]) == 2
    assert "required" in capsys.readouterr().err
    assert main(["demo", "no_such_kit", "--out", "x"]) == 2
    err = capsys.readouterr().err
    assert "no kit called `no_such_kit`" in err and "lack" in err


def test_a_missing_kit_is_reported(tmp_path: Path, capsys) -> None:
    assert (
        main(
            [
                "demo",
                "lack",
                "--out",
                str(tmp_path),
                "--kit",
                str(tmp_path / "no.yaml"),
                "--no-progress",
            ]
        )
        == 1
    )
    err = capsys.readouterr().err
    assert "no such kit file" in err and "Traceback" not in err


def test_an_internal_error_is_reported_as_a_bug(tmp_path: Path, capsys, monkeypatch) -> None:
    import ikeabot.demo.run as run

    def broken(*a, **k):
        raise RuntimeError("boom")

    monkeypatch.setattr(run, "run_demo", broken)
    assert main(["demo", str(KIT), "--out", str(tmp_path)]) == 70
    err = capsys.readouterr().err
    assert "internal error: RuntimeError: boom" in err and "bug" in err
    assert "Traceback" not in err


def test_blueprint_is_delegated_to_the_preplanner(tmp_path: Path, capsys) -> None:
    if not KIT.is_file():
        pytest.skip("the shared Lack kit is not here")
    assert main(["blueprint", str(KIT), "-o", str(tmp_path)]) == 0
    assert (tmp_path / "poses.json").is_file() and (tmp_path / "blueprint.abpl").is_file()


def test_blueprint_without_the_preplanner_says_so(tmp_path: Path, capsys, monkeypatch) -> None:
    monkeypatch.setitem(sys.modules, "ikeabot.blueprint", None)
    assert main(["blueprint", "kit.yaml", "-o", str(tmp_path)]) == 70
    assert "preplanner (ikeabot.blueprint) cannot be loaded" in capsys.readouterr().err


def test_kits_are_named_or_given_by_path(tmp_path: Path) -> None:
    from ikeabot.cli import kit_names, resolve_kit

    assert {"lack", "stool", "three_leg_stool", "bench", "bookshelf", "cube_shelf"} <= set(
        kit_names()
    )
    assert resolve_kit("stool").name == "stool.yaml"
    assert resolve_kit(str(KIT)) == KIT


def test_a_kit_the_robots_cannot_build_ends_before_simulation_with_exit_3(
    tmp_path: Path, capsys
) -> None:
    """The Lack with legs 90 mm across, wider than the gripper opens: the run stops after
    planning, naming the part and the limit, with exit 3 and no simulation."""
    kit = tmp_path / "wide"
    kit.mkdir()
    (kit / "table_top.xml").write_text(
        (KIT.parent / "table_top.xml").read_text(encoding="utf-8"), encoding="utf-8"
    )
    leg = (KIT.parent / "leg.xml").read_text(encoding="utf-8")
    (kit / "leg.xml").write_text(leg.replace("0.025 0.025", "0.045 0.045"), encoding="utf-8")
    (kit / "wide.yaml").write_text(KIT.read_text(encoding="utf-8"), encoding="utf-8")
    status = main(
        ["demo", str(kit / "wide.yaml"), "--out", str(tmp_path), "--no-progress", "--no-gif"]
    )
    err = capsys.readouterr().err
    assert status == 3, err
    assert "part `leg[" in err and "90 mm across at its thinnest" in err
    assert "Traceback" not in err
    assert (tmp_path / "blueprint" / "blueprint.abpl").is_file()
    assert not (tmp_path / "report.json").exists()
