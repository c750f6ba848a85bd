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


# Modules of the optional extras (robot, planners, test) that a base install lacks (numpy,
# scipy and pygments come with unified-planning and rich): `abpl conformance` needs none.
EXTRAS = (
    "pytest",
    "hypothesis",
    "pyperplan",
    "up_pyperplan",
    "pddl",
    "ruff",
    "trimesh",
    "coal",
    "pinocchio",
    "pybullet",
    "yaml",
    "defusedxml",
    "imageio",
    "matplotlib",
)
_BLOCK_EXTRAS = (
    "import importlib.abc, sys\n"
    "class Block(importlib.abc.MetaPathFinder):\n"
    "    def find_spec(self, name, path=None, target=None):\n"
    f"        if name.split('.')[0] in {EXTRAS!r}:\n"
    "            raise ImportError(f'{name} belongs to an optional extra')\n"
    "sys.meta_path.insert(0, Block())\n"
)


def test_wheel_ships_the_conformance_suite(wheel: Path) -> None:
    names = zipfile.ZipFile(wheel).namelist()
    prefix = "abpl/_data/conformance/"
    shipped = [n.removeprefix(prefix) for n in names if n.startswith(prefix)]
    cases = [n for n in shipped if n.endswith((".abpl", ".recipe")) and "_lib/" not in n]
    source = [
        p
        for p in (ROOT / "conformance").rglob("*")
        if p.suffix in (".abpl", ".recipe")
        and not any(s.startswith("_") for s in p.relative_to(ROOT / "conformance").parts)
    ]
    assert len(cases) == len(source) >= 170
    assert "abpl/_data/conformance/solve/groups/group_param_team.pddl/domain.pddl" in names
    assert "abpl/_data/conformance/recipes/_lib/one_leg.abpl" in names


def _run_unpacked(wheel: Path, tmp_path: Path, *args: str) -> subprocess.CompletedProcess:
    """`abpl conformance ARGS` from the unpacked wheel, run in an unrelated folder, with the
    optional extras made unimportable."""
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    code = (
        _BLOCK_EXTRAS
        + "import abpl\n"
        + f"assert abpl.__file__.startswith({str(site)!r}), abpl.__file__\n"
        + "from abpl.cli import main\n"
        + f"sys.exit(main(['conformance', *{list(args)!r}]))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(site), "COLUMNS": "200"}
    return subprocess.run(
        [sys.executable, "-c", code],
        cwd=elsewhere,
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
    )


def test_unpacked_wheel_runs_conformance_without_extras(wheel: Path, tmp_path: Path) -> None:
    run = _run_unpacked(
        wheel,
        tmp_path,
        "-k",
        "frontend/types",
        "-k",
        "recipes/accepted",
        "-k",
        "sym_interchangeable",
    )
    assert run.returncode == 0, run.stdout + run.stderr
    assert "18 cases: 18 passed, 0 failed, 0 skipped" in run.stdout


def test_unpacked_wheel_says_which_readers_it_skipped(wheel: Path, tmp_path: Path) -> None:
    run = _run_unpacked(wheel, tmp_path, "--readers", "-k", "solve/structure/zero_param_action")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "skipped 1x reader pddl: pddl is not installed" in run.stdout
    assert "skipped 1x reader pyperplan: pyperplan is not installed" in run.stdout
    assert "1 case: 1 passed" in run.stdout


@pytest.mark.slow
def test_unpacked_wheel_passes_the_whole_suite_without_extras(wheel: Path, tmp_path: Path) -> None:
    run = _run_unpacked(wheel, tmp_path)
    assert run.returncode == 0, run.stdout[-3000:] + run.stderr[-3000:]
    assert " 0 failed, 0 skipped" in run.stdout
