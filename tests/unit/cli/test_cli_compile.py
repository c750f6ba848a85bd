"""`abpl compile`: one program, or several instances of one domain file (IPC style)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from abpl.cli import main

DOMAIN = """type Room {}
type Ball { property(Room) at; }
type Robot {
  property(Room) at;
  property(Object) carrying = None;
}
action move(r(Robot), from(Room), to(Room)) {
  pre { r.at == from; }
  post { r.at = to; }
}
action pick(r(Robot), b(Ball), room(Room)) {
  pre { r.at == room; b.at == room; r.carrying == None; }
  post { r.carrying = b; b.at = None; }
}
action drop(r(Robot), b(Ball), room(Room)) {
  pre { r.at == room; r.carrying == b; }
  post { r.carrying = None; b.at = room; }
}
"""
ONE_BALL = """import "balls.abpl";
object a(Room) {}
object b(Room) {}
object robby(Robot) { at = a; }
object ball1(Ball) { at = a; }
goal done() { ball1.at == b; }
"""
TWO_BALLS = """import "balls.abpl";
object a(Room) {}
object b(Room) {}
object c(Room) {}
object robby(Robot) { at = a; }
object ball1(Ball) { at = a; }
object ball2(Ball) { at = c; }
goal done() { ball1.at == b; ball2.at == a; }
"""


def _files(tmp_path: Path) -> tuple[Path, Path]:
    (tmp_path / "balls.abpl").write_text(DOMAIN, encoding="utf-8")
    one, two = tmp_path / "one.abpl", tmp_path / "two.abpl"
    one.write_text(ONE_BALL, encoding="utf-8")
    two.write_text(TWO_BALLS, encoding="utf-8")
    return one, two


def test_one_program_named_after_its_file(tmp_path: Path, capsys) -> None:
    one, _ = _files(tmp_path)
    assert main(["compile", str(one), "-o", str(tmp_path / "out")]) == 0
    domain = (tmp_path / "out" / "domain.pddl").read_text(encoding="utf-8")
    problem = (tmp_path / "out" / "problem.pddl").read_text(encoding="utf-8")
    # one program: its domain is specialised to it (constants), so both take its name
    assert domain.startswith("(define (domain one)")
    assert problem.startswith("(define (problem one)\n (:domain one)")


def test_instances_share_one_domain_file(tmp_path: Path, capsys) -> None:
    one, two = _files(tmp_path)
    out = tmp_path / "out"
    assert main(["compile", str(one), str(two), "-o", str(out)]) == 0
    written = sorted(p.name for p in out.iterdir())
    assert written == [
        "domain.pddl",
        "names-one.json",
        "names-two.json",
        "problem-one.pddl",
        "problem-two.pddl",
    ]
    domain = (out / "domain.pddl").read_text(encoding="utf-8")
    # the instance's objects are in the problems, not the domain (no `:constants` here)
    assert ":constants" not in domain and "ball1" not in domain and "robby" not in domain
    assert "(:action pick" in domain
    two_text = (out / "problem-two.pddl").read_text(encoding="utf-8")
    assert re.search(r"ball1 ball2 - ball", two_text) and "(:domain balls)" in two_text


def test_read_and_solved_by_fast_downward(tmp_path: Path) -> None:
    from abpl.pipeline import solve_file

    one, two = _files(tmp_path)
    out = tmp_path / "out"
    assert main(["compile", str(one), str(two), "-o", str(out)]) == 0
    pddl = pytest.importorskip("pddl")
    domain = pddl.parse_domain(out / "domain.pddl")
    for name in ("one", "two"):
        problem = pddl.parse_problem(out / f"problem-{name}.pddl")
        assert problem.domain_name == domain.name == "balls"
    assert len(solve_file(two, optimal=True).steps) == 7  # the same program, solved by FD


def test_instances_without_a_shared_domain_file(tmp_path: Path, capsys) -> None:
    one, _ = _files(tmp_path)
    other = tmp_path / "other.abpl"
    other.write_text("object a {}\ngoal done() { }\n", encoding="utf-8")
    assert main(["compile", str(one), str(other), "-o", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert "error[E0801]: the instances do not share one domain file" in err
    assert f"--> {other}:1:1" in err
    assert not (tmp_path / "out" / "domain.pddl").exists()


def test_instances_importing_different_domains(tmp_path: Path, capsys) -> None:
    one, _ = _files(tmp_path)
    (tmp_path / "copy.abpl").write_text(DOMAIN, encoding="utf-8")
    other = tmp_path / "other.abpl"
    other.write_text(TWO_BALLS.replace("balls.abpl", "copy.abpl"), encoding="utf-8")
    assert main(["compile", str(one), str(other), "-o", str(tmp_path / "out")]) == 1
    err = capsys.readouterr().err
    assert "does not import `balls.abpl`" in err and f"--> {other}:1:1" in err


def test_instances_need_different_names(tmp_path: Path, capsys) -> None:
    one, _ = _files(tmp_path)
    (tmp_path / "sub").mkdir()
    again = tmp_path / "sub" / "one.abpl"
    again.write_text(ONE_BALL.replace("balls.abpl", "../balls.abpl"), encoding="utf-8")
    assert main(["compile", str(one), str(again), "-o", str(tmp_path / "out")]) == 2
    assert "different names" in capsys.readouterr().err
