"""The wheel ships grammar/ and stdlib/ and works without the source tree."""

from __future__ import annotations

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest
from reference_material import shared_file

ROOT = Path(__file__).resolve().parents[3]
LISTING2 = shared_file("paper", "listing2-lack-blueprint.abpl")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    pytest.importorskip("hatchling")
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "wheel",
            "--no-deps",
            "--no-build-isolation",
            "-q",
            "-w",
            str(out),
            str(ROOT),
        ],
        check=True,
        capture_output=True,
    )
    (path,) = out.glob("*.whl")
    return path


def test_wheel_contains_data(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    assert "abpl/_data/grammar/abpl.lark" in names
    assert "abpl/_data/stdlib/assembly.abpl" in names
    assert "abpl/_data/docs/diagnostics.md" in names  # what `abpl explain` prints
    assert any(n.startswith("ikeabot/") for n in names)
    entry_points = next(n for n in names if n.endswith("entry_points.txt"))
    text = zipfile.ZipFile(wheel).read(entry_points).decode()
    assert "abpl = abpl.cli:main" in text and "ikeabot = ikeabot.cli:main" in text


def test_unpacked_wheel_checks_listing2(wheel: Path, tmp_path: Path) -> None:
    zipfile.ZipFile(wheel).extractall(tmp_path)
    program = tmp_path / "uses_stdlib.abpl"
    program.write_text("import assembly;\nobject a(AssemblyRobot){}\n", encoding="utf-8")
    code = (
        "import abpl, sys\n"
        f"assert abpl.__file__.startswith({str(tmp_path)!r}), abpl.__file__\n"
        "from abpl.syntax.grammar_file import grammar_path, stdlib_dir\n"
        "assert '_data' in str(grammar_path()) and '_data' in str(stdlib_dir())\n"
        "from abpl.api import check_file\n"
        f"assert check_file({str(LISTING2)!r}).ok\n"
        f"assert check_file({str(program)!r}).ok\n"
        "from abpl.diagnostics.explain import diagnostics_page, explanation\n"
        "assert '_data' in str(diagnostics_page()) and 'Fix' in explanation('E0102')\n"
    )
    env = {**os.environ, "PYTHONPATH": str(tmp_path)}
    subprocess.run([sys.executable, "-c", code], check=True, cwd=tmp_path, env=env)
