"""Resource limits and import rules of the front end (issue 14; docs/limits.md).

Each test provokes one limit or bad input and asserts the code and the line it points at.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tracemalloc
from pathlib import Path

import pytest

from abpl.api import check_file, check_text
from abpl.lower import lower_model
from abpl.lower.pddl import write_pddl
from abpl.sema.instances import MAX_INSTANCES
from abpl.sema.loader import MAX_IMPORT_DEPTH, MAX_SOURCE_CHARS

ROOT = Path(__file__).resolve().parents[3]


def codes(text: str, **kw) -> list[tuple[str, int]]:
    result = check_text(text, "t.abpl", **kw)
    return [(d.code, d.span.line) for d in result.diagnostics if d.is_error]


# ---- objects (E0503) ----


def test_nested_groups_are_counted_before_they_are_built() -> None:
    """The issue's reproducer took 3.9 GB; the count is made from the types alone."""
    text = "type S {}\ntype T { group s(S)[100000]{} }\ngroup g(T)[100000]{}\n"
    tracemalloc.start()
    try:
        found = codes(text)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert found == [("E0503", 3)]
    assert peak < 50_000_000


def test_an_unused_type_too_big_is_reported_at_its_member() -> None:
    text = "type S {}\ntype T { group s(S)[1000]{} }\ntype U {\n  group t(T)[1000]{}\n}\n"
    assert codes(text) == [("E0503", 4)]


def test_the_total_is_reported_once_at_the_declaration_that_goes_over() -> None:
    text = (
        "type S {}\ntype T { group s(S)[999]{} }\n"
        "group a(T)[200]{}\ngroup b(T)[100]{}\nobject c(S){}\ngroup d(S)[5]{}\n"
    )
    assert codes(text) == [("E0503", 4)]


def test_the_limit_is_exact(monkeypatch) -> None:
    import abpl.sema.instances as instances

    monkeypatch.setattr(instances, "MAX_INSTANCES", 100)
    text = "type S {{}}\ntype T {{ object s(S){{}} }}\ngroup g(T)[{}]{{}}\nobject x(S){{}}\n"
    assert codes(text.format(49)) == []  # 49 x 2 + 1 = 99
    assert codes(text.format(49) + "object y(S){}\n") == []  # 100
    assert codes(text.format(49) + "object y(S){}\nobject z(S){}\n") == [("E0503", 6)]
    assert codes(text.format(50)) == [("E0503", 4)]  # 101 with x


def test_the_documented_limit() -> None:
    assert MAX_INSTANCES == 250_000
    assert "250,000" in (ROOT / "docs" / "limits.md").read_text(encoding="utf-8")


def test_no_cascade_from_a_refused_group() -> None:
    text = (
        "type S { property(bool) b; }\ntype T { group s(S)[100000]{} }\n"
        "group g(T)[100000]{}\naction a(t(T)) { pre { g[0].s[0].b; } post { } }\n"
    )
    assert codes(text) == [("E0503", 3)]


# ---- integers, keywords (E0005, E0001) ----


@pytest.mark.parametrize("digits", [7, 4301, 100_000])
def test_huge_integers_are_refused_without_converting(digits: int) -> None:
    text = "type T {}\ngroup g(T)[" + "9" * digits + "]{}\n"
    result = check_text(text, "t.abpl")
    assert [(d.code, d.span.line) for d in result.diagnostics] == [("E0005", 2)]
    assert len(result.diagnostics[0].message) < 120


def test_leading_zeros_are_still_small() -> None:
    assert check_text("type T {}\ngroup g(T)[" + "0" * 5000 + "7]{}\n").ok


@pytest.mark.parametrize(
    "text, line",
    [
        ("typeT{}\n", 1),
        ("type T {}\nobjectt(T){}\n", 2),
        ("type T { property(bool) b; }\nobject t(T){}\nactiona() { post { t.b = True; } }\n", 3),
        ("type T { groupg(T)[2]{} }\n", 1),
    ],
)
def test_keywords_glued_to_names_are_refused(text: str, line: int) -> None:
    result = check_text(text, "t.abpl")
    assert [(d.code, d.span.line) for d in result.diagnostics] == [("E0001", line)]
    assert "must be followed by a space" in result.diagnostics[0].message


def test_names_that_start_like_constants_are_names() -> None:
    """`Truex` used to lex as `True x` where a value is expected."""
    m = check_text(
        "type T { property(Object) o = Nonesuch; property(bool) b = True; }\nobject Nonesuch(T){}\n"
    )
    assert m.ok, m.diagnostics
    assert codes("type T { property(bool) b = Truex; }\n") == [("E0102", 1)]


# ---- a type and an inline object of one name (item 4) ----


def test_object_named_like_a_type_compiles() -> None:
    checked = check_text("type T {} object T {} object t1(T){}")
    assert checked.ok
    lowered = lower_model(checked.model, checked.sink)
    text = write_pddl(lowered)
    assert "t1 - t" in text.problem


# ---- imports (E0606, E0607, E0608, E0007) ----


def test_non_abpl_files_are_never_read(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text("PASSWORD=hunter2\n")
    main = tmp_path / "main.abpl"
    main.write_text('import "secret.txt";\nimport "/proc/self/environ";\n')
    result = check_file(main)
    assert [(d.code, d.span.line) for d in result.diagnostics] == [("E0607", 1), ("E0607", 2)]
    assert set(result.sink.sources) == {str(main)}  # nothing else was read
    from abpl.diagnostics.render import render_all_text

    assert "hunter2" not in render_all_text(result.diagnostics, result.sink.sources, False)


def test_confined_imports_stay_in_the_folder(tmp_path: Path) -> None:
    (tmp_path / "outside").mkdir()
    (tmp_path / "outside" / "o.abpl").write_text("type Out {}\n")
    project = tmp_path / "project"
    (project / "sub").mkdir(parents=True)
    (project / "sub" / "in.abpl").write_text("type In {}\n")
    (project / "link.abpl").symlink_to(tmp_path / "outside" / "o.abpl")
    main = project / "main.abpl"
    main.write_text(
        'import "sub/in.abpl";\nimport "../outside/o.abpl";\nimport "link.abpl";\n'
        "import assembly;\n"
    )
    free = check_file(main)
    assert not [d for d in free.diagnostics if d.is_error]
    confined = check_file(main, confine_imports=True)
    assert [(d.code, d.span.line) for d in confined.diagnostics if d.is_error] == [
        ("E0608", 2),
        ("E0608", 3),
    ]


def test_long_import_chains_stop_without_recursion_error(tmp_path: Path) -> None:
    n = 1000
    for i in range(n):
        head = f'import "f{i + 1}.abpl";\n' if i + 1 < n else ""
        (tmp_path / f"f{i}.abpl").write_text(f"{head}type T{i} {{}}\n")
    result = check_file(tmp_path / "f0.abpl")
    errors = [d for d in result.diagnostics if d.is_error]
    assert [(d.code, d.span.line) for d in errors] == [("E0606", 1)]
    assert errors[0].span.file.endswith(f"f{MAX_IMPORT_DEPTH - 1}.abpl")


def test_too_much_source_is_refused(tmp_path: Path) -> None:
    assert codes("type T {}\n" + "// x\n" * (MAX_SOURCE_CHARS // 5 + 1)) == [("E0007", 1)]
    (tmp_path / "big.abpl").write_text("// " + "x" * MAX_SOURCE_CHARS + "\n")
    main = tmp_path / "main.abpl"
    main.write_text('type A {}\nimport "big.abpl";\n')
    assert [(d.code, d.span.line) for d in check_file(main).diagnostics if d.is_error] == [
        ("E0007", 2)
    ]


# ---- the CLI: fmt, stdin (items 9) ----


def _abpl(*args: str, stdin: bytes | None = None, cwd: Path = ROOT):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run(
        [sys.executable, "-m", "abpl", *args],
        input=stdin,
        capture_output=True,
        cwd=cwd,
        env=env,
        timeout=60,
    )


def test_fmt_refuses_duplicate_blocks_instead_of_merging(tmp_path: Path) -> None:
    path = tmp_path / "dup.abpl"
    path.write_text(
        "type T { property(bool) b; }\nobject t(T){}\n"
        "action a() { pre { t.b; }\n pre { !t.b; } post { t.b = False; } }\n"
    )
    proc = _abpl("fmt", str(path))
    assert proc.returncode == 1
    assert proc.stdout == b""
    assert b"error[E0404]" in proc.stderr and b"dup.abpl:4:2" in proc.stderr


def test_stdin_and_files_treat_bad_utf8_alike(tmp_path: Path) -> None:
    data = b"type T {}\xff\n"
    path = tmp_path / "bad.abpl"
    path.write_bytes(data)
    from_file = _abpl("check", str(path))
    from_stdin = _abpl("check", "-", stdin=data)
    assert from_file.returncode == from_stdin.returncode == 1
    assert b"not UTF-8 text (invalid start byte at byte 9)" in from_file.stderr
    assert b"<stdin>: not UTF-8 text (invalid start byte at byte 9)" in from_stdin.stderr
    bom = _abpl("check", "-", stdin=b"\xef\xbb\xbftype T {}\n")
    assert bom.returncode == 0


@pytest.mark.parametrize(
    "text, status, code",
    [
        ("type S {}\ntype T { group s(S)[100000]{} }\ngroup g(T)[100000]{}\n", 1, "E0503"),
        ("type T {} object T {} object t1(T){}\n", 0, None),
        ("typeT{}\n", 1, "E0001"),
        ("type T {}\ngroup g(T)[" + "9" * 5000 + "]{}\n", 1, "E0005"),
        ('import "/proc/self/environ";\n', 1, "E0607"),
    ],
    ids=["nested-groups", "object-named-like-type", "glued-keyword", "huge-int", "environ"],
)
def test_issue_reproducers_through_compile(tmp_path: Path, text: str, status: int, code) -> None:
    path = tmp_path / "p.abpl"
    path.write_text(text)
    proc = _abpl("compile", "-o", str(tmp_path / "out"), str(path))
    assert proc.returncode == status, proc.stderr.decode()
    assert b"E9999" not in proc.stderr and b"Traceback" not in proc.stderr
    if code is not None:
        assert f"error[{code}]".encode() in proc.stderr
    assert b"PATH=" not in proc.stderr  # nothing of the environment is shown
    if status == 0:
        assert (tmp_path / "out" / "problem.pddl").is_file()
