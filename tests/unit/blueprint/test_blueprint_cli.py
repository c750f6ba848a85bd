"""`ikeabot blueprint KIT.yaml -o DIR` through `cli_main`: files written, exit statuses."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
from kit_copies import LACK_DIR, copied_kit

from ikeabot.blueprint import cli_main, poses_json
from ikeabot.kit import load_kit
from ikeabot.preplan import preplan

LACK = LACK_DIR / "lack.yaml"


def lack_with(tmp_path: Path, old: str, new: str) -> Path:
    return copied_kit(tmp_path, (old, new))


def test_writes_poses_blueprint_and_picture(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import imageio.v3 as iio

    out = tmp_path / "out" / "lack"
    assert cli_main([str(LACK), "-o", str(out)]) == 0
    assert "5 parts, 4 joins, score 4" in capsys.readouterr().out
    poses = json.loads((out / "poses.json").read_text())
    assert sorted(poses["parts"]) == ["leg[0]", "leg[1]", "leg[2]", "leg[3]", "table_top"]
    assert poses["parts"]["leg[2]"]["type"] == "leg"
    assert poses["parts"]["table_top"]["transform"] == np.eye(4).tolist()
    leg = np.array(poses["parts"]["leg[0]"]["transform"])
    assert leg.shape == (4, 4) and leg[2, 0] == 1.0  # the leg's axis stands on the top
    assert poses["score"] == 4.0 and poses["frame"] == "table_top"
    assert poses["joins"][0] == {
        "a": {"part": "table_top", "hole": 0, "end": "entry", "spot": "table_top.hole[0]"},
        "b": {"part": "leg[0]", "hole": 0, "end": "entry", "spot": "leg[0].end"},
        "error": 0.0,
        "fastener": "double_screw",
    }
    assert [join["a"]["spot"] for join in poses["joins"]] == [
        f"table_top.hole[{k}]" for k in range(4)
    ]
    blueprint = (out / "blueprint.abpl").read_text()
    assert blueprint.startswith("// Blueprint of lack.yaml")
    assert "object deliverer(DeliveryRobot){}\nobject assembler(AssemblyRobot){}\n" in blueprint
    image = iio.imread(out / "blueprint.png")
    assert image.shape == (600, 800, 3)
    assert (image < 200).any() and (image == 255).any()  # parts drawn on a white background


def test_robots_option(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "out"
    argv = [str(LACK), "-o", str(out), "--robots", "deliverer,assembler,helper:AssemblyRobot"]
    assert cli_main(argv) == 0
    assert "object helper(AssemblyRobot){}" in (out / "blueprint.abpl").read_text()
    capsys.readouterr()
    assert cli_main([str(LACK), "-o", str(out), "--robots", "assembler,wheely"]) == 2
    assert "wheely:DeliveryRobot" in capsys.readouterr().err
    assert cli_main([str(LACK), "-o", str(out), "--robots", "assembler,a:AssemblyRobot"]) == 2
    assert "need a DeliveryRobot" in capsys.readouterr().err
    assert (
        cli_main([str(LACK), "-o", str(tmp_path / "x"), "--robots", "leg:DeliveryRobot,assembler"])
        == 2
    )
    assert capsys.readouterr().err == (
        "error: --robots: robot name 'leg' is also a part of the kit; choose another name\n"
    )
    assert not (tmp_path / "x").exists()


def test_outputs_are_byte_for_byte_deterministic(tmp_path: Path) -> None:
    for name in ("a", "b"):
        assert cli_main([str(LACK), "-o", str(tmp_path / name)]) == 0
    for file in ("poses.json", "blueprint.abpl"):
        assert (tmp_path / "a" / file).read_bytes() == (tmp_path / "b" / file).read_bytes()


def test_poses_json_keys_are_sorted_and_rounded() -> None:
    assembly = preplan(load_kit(LACK)).assembly
    assert assembly is not None
    text = poses_json(assembly)
    document = json.loads(text)
    assert json.dumps(document, sort_keys=True, indent=2) + "\n" == text
    for entry in document["parts"].values():
        for row in entry["transform"]:
            assert all(round(v, 6) == v for v in row)


def test_bad_input_exits_1_naming_file_and_field(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    kit = lack_with(tmp_path, "center: [0.28, 0.28, 0.025],", "")
    assert cli_main([str(kit), "-o", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert err == f"error: {kit}: table_top.center: missing field\n"
    assert not (tmp_path / "out").exists()


def test_bad_geometry_exits_1(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kit = lack_with(tmp_path, "file: leg.xml", "file: ../../elsewhere/leg.xml")
    assert cli_main([str(kit), "-o", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"error: {kit}: leg.file: ") and "outside the kit folder" in err
    assert "Traceback" not in err


def test_no_plausible_assembly_exits_3(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    kit = lack_with(tmp_path, "direction: [1, 0, 0]", "direction: [-1, 0, 0]")
    assert cli_main([str(kit), "-o", str(tmp_path / "out")]) == 3
    err = capsys.readouterr().err
    # the reversed hole is named first (a warning), then the error
    assert err.startswith(f"warning: {kit}: leg.holes[0].direction: [-1, 0, 0] points out")
    assert f"\nerror: {kit}: no plausible assembly exists" in err
    assert not (tmp_path / "out").exists()


def test_usage_errors_exit_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli_main([str(LACK)]) == 2
    assert "-o" in capsys.readouterr().err
    assert cli_main(["--help"]) == 0


def test_a_bug_is_reported_as_one(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    def broken(*_args: object, **_kwargs: object) -> None:
        raise RuntimeError("boom")

    monkeypatch.setattr("ikeabot.blueprint.cli.preplan", broken)
    assert cli_main([str(LACK), "-o", str(tmp_path / "out")]) == 70
    err = capsys.readouterr().err
    assert err == "internal error (bug): RuntimeError: boom\n"


def test_unwritable_output_is_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    assert cli_main([str(LACK), "-o", str(blocker)]) == 1
    assert capsys.readouterr().err.startswith(f"error: {blocker}: -o: cannot write the blueprint")
