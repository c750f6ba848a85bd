"""The `abpl` command line: exit status, stdin, JSON, `fmt --check/--write`, unreadable files."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from reference_material import shared_file

from abpl import __version__
from abpl.cli import main

ROOT = Path(__file__).resolve().parents[3]
LISTING2 = shared_file("paper", "listing2-lack-blueprint.abpl")
LISTING3 = shared_file("paper", "listing3-lack-recipe.abpl")
BROKEN = "type Robot {\n  property(Room) at;\n}\n"


def run(*args: str, stdin: str | None = None, tmp: Path | None = None):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    if tmp is not None:
        env["ABPL_CACHE_DIR"] = str(tmp / "cache")
    return subprocess.run(
        [sys.executable, "-m", "abpl", *args],
        input=stdin,
        capture_output=True,
        text=True,
        cwd=ROOT,
        env=env,
        timeout=60,
    )


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


# ---- check ----


def test_check_listing2_is_clean(capsys) -> None:
    assert main(["check", str(LISTING2)]) == 0
    out, err = capsys.readouterr()
    assert out == "" and err == ""


def test_check_errors_exit_1_with_rustc_style(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "broken.abpl", BROKEN)
    assert main(["check", str(path)]) == 1
    err = capsys.readouterr().err
    assert "error[E0101]: undefined type `Room`" in err
    assert f" --> {path}:2:12" in err
    assert "2 |   property(Room) at;\n  |            ^^^^" in err
    assert err.rstrip().endswith("1 error")


def test_check_warnings_exit_0(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "nogoal.abpl", "type A {}\n")
    assert main(["check", str(path)]) == 0
    assert "warning[W0003]" in capsys.readouterr().err


def test_check_several_files_reports_all(tmp_path: Path, capsys) -> None:
    bad1 = write(tmp_path, "a.abpl", BROKEN)
    bad2 = write(tmp_path, "b.abpl", "type T { property(bool) x = None; }\n")
    assert main(["check", str(LISTING2), str(bad1), str(bad2)]) == 1
    err = capsys.readouterr().err
    assert "E0101" in err and "E0303" in err and "2 errors" in err


def test_check_json(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "broken.abpl", BROKEN)
    assert main(["check", str(path), "--format", "json"]) == 1
    out, err = capsys.readouterr()
    (diag,) = json.loads(out)
    assert diag["code"] == "E0101" and diag["severity"] == "error"
    assert diag["span"] == {
        "file": str(path),
        "line": 2,
        "column": 12,
        "end_line": 2,
        "end_column": 16,
    }
    assert err == ""


def test_check_json_clean_is_empty_list(capsys) -> None:
    assert main(["check", "--format", "json", str(LISTING2)]) == 0
    assert json.loads(capsys.readouterr().out) == []


def test_check_missing_file_is_a_clean_error(tmp_path: Path, capsys) -> None:
    assert main(["check", str(tmp_path / "nope.abpl")]) == 1
    err = capsys.readouterr().err
    assert "no such file" in err and "Traceback" not in err


def test_check_directory_and_binary_files(tmp_path: Path, capsys) -> None:
    assert main(["check", str(tmp_path)]) == 1
    assert "is a directory" in capsys.readouterr().err
    binary = tmp_path / "bin.abpl"
    binary.write_bytes(b"type A {}\xff\xfe\n")
    assert main(["check", str(binary)]) == 1
    assert "not UTF-8" in capsys.readouterr().err


def test_check_relative_import(tmp_path: Path, capsys) -> None:
    (tmp_path / "lib").mkdir()
    write(tmp_path / "lib", "rooms.abpl", "type Room {}\nobject hall(Room){}\n")
    main_file = write(
        tmp_path,
        "main.abpl",
        'import "lib/rooms.abpl";\n'
        "type Robot { property(Room) at = hall; }\nobject r(Robot){}\n"
        "goal g() { r.at == hall; }\n",
    )
    assert main(["check", str(main_file)]) == 0, capsys.readouterr().err


def test_check_stdin_subprocess(tmp_path: Path) -> None:
    proc = run("check", "-", stdin=LISTING2.read_text(encoding="utf-8"), tmp=tmp_path)
    assert proc.returncode == 0, proc.stderr
    proc = run("check", "-", stdin=BROKEN, tmp=tmp_path)
    assert proc.returncode == 1
    assert "--> <stdin>:2:12" in proc.stderr and "Traceback" not in proc.stderr


def test_version_subprocess(tmp_path: Path) -> None:
    proc = run("--version", tmp=tmp_path)
    assert proc.returncode == 0 and proc.stdout.strip() == f"abpl {__version__}"


def test_usage_errors_exit_2(tmp_path: Path) -> None:
    assert run(tmp=tmp_path).returncode == 2
    assert run("check", tmp=tmp_path).returncode == 2
    assert run("check", "--format", "xml", str(LISTING2), tmp=tmp_path).returncode == 2


def test_internal_error_is_reported_as_a_bug(monkeypatch, tmp_path: Path, capsys) -> None:
    import abpl.api

    def boom(*args, **kwargs):
        raise RuntimeError("simulated")

    monkeypatch.setattr(abpl.api, "check_text", boom)
    monkeypatch.delenv("ABPL_BACKTRACE", raising=False)
    assert main(["check", str(LISTING2)]) == 70
    err = capsys.readouterr().err
    assert err.startswith("error[E9999]: internal compiler error: RuntimeError: simulated")
    assert "Traceback" not in err


# ---- fmt ----


def test_fmt_prints_canonical_layout(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "m.abpl", "type   A{property(bool)b;}// c\n")
    assert main(["fmt", str(path)]) == 0
    assert capsys.readouterr().out == "type A {\n  property(bool) b;\n} // c\n"


def test_fmt_check(tmp_path: Path, capsys) -> None:
    assert main(["fmt", "--check", str(LISTING2)]) == 0
    messy = write(tmp_path, "m.abpl", "type   A{}\n")
    assert main(["fmt", "--check", str(messy)]) == 1
    assert "not in canonical layout" in capsys.readouterr().err
    assert messy.read_text(encoding="utf-8") == "type   A{}\n"  # --check never writes


def test_fmt_write_then_check(tmp_path: Path, capsys) -> None:
    messy = write(tmp_path, "m.abpl", "type   A{}\ngoal g(){ (a||b)&&c; }\n")
    assert main(["fmt", "--write", str(messy)]) == 0
    assert capsys.readouterr().out == ""
    assert messy.read_text(encoding="utf-8") == "type A {}\ngoal g() {\n  (a || b) && c;\n}\n"
    assert main(["fmt", "--check", str(messy)]) == 0


def test_fmt_recipe(tmp_path: Path, capsys) -> None:
    assert main(["fmt", "--check", str(LISTING3)]) == 0
    path = write(tmp_path, "r.abpl", "step  a( x ,y[1]) where y[0]=z[2];\n")
    assert main(["fmt", str(path)]) == 0
    assert capsys.readouterr().out == "step a(x, y[1]) where y[0] = z[2];\n"


def test_fmt_syntax_error_exit_1(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "bad.abpl", "type A {\n")
    assert main(["fmt", str(path)]) == 1
    assert "error[E0002]" in capsys.readouterr().err


def test_fmt_missing_file(tmp_path: Path, capsys) -> None:
    assert main(["fmt", str(tmp_path / "nope.abpl")]) == 1
    assert "no such file" in capsys.readouterr().err


def test_fmt_stdin_subprocess(tmp_path: Path) -> None:
    proc = run("fmt", "-", stdin="type A{}", tmp=tmp_path)
    assert proc.returncode == 0 and proc.stdout == "type A {}\n"


@pytest.mark.parametrize("args", [["check"], ["fmt"]])
def test_no_traceback_on_garbage(tmp_path: Path, args) -> None:
    path = tmp_path / "garbage.abpl"
    path.write_text("\x00\x01 type { } ] ) ;;; /* \n", encoding="utf-8")
    proc = run(*args, str(path), tmp=tmp_path)
    assert proc.returncode == 1 and "Traceback" not in proc.stderr
    assert f"{path}:1:1" in proc.stderr


def test_byte_order_mark_is_ignored(tmp_path: Path, capsys) -> None:
    path = tmp_path / "bom.abpl"
    path.write_bytes(b"\xef\xbb\xbf" + LISTING2.read_bytes())
    assert main(["check", str(path)]) == 0
    assert main(["fmt", "--check", str(path)]) == 0
    proc = run("check", "-", stdin="\ufefftype A {}\ngoal g() { True; }\n", tmp=tmp_path)
    assert proc.returncode == 0, proc.stderr


def test_checking_a_recipe_as_a_blueprint_says_how(capsys) -> None:
    assert main(["check", str(LISTING3)]) == 1
    err = capsys.readouterr().err
    assert "error[E0001]: unexpected `step`" in err and "--recipe" in err


def test_solve_json_of_a_program_with_errors_says_so(tmp_path: Path, capsys) -> None:
    path = write(tmp_path, "broken.abpl", BROKEN)
    assert main(["solve", str(path), "--json"]) == 1
    out = json.loads(capsys.readouterr().out)
    assert out == {
        "status": "errors",
        "steps": [],
        "planner": "",
        "time_s": 0.0,
        "expanded_states": None,
    }
