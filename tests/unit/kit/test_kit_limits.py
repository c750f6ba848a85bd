"""Hostile and careless kits (issue 14): each ends in a KitError naming the file and field,
quickly and without building what the input asks for."""

from __future__ import annotations

import struct
import tracemalloc
from pathlib import Path

import pytest
from kit_copies import copied_kit

from ikeabot.kit import KitError, load_kit
from ikeabot.kit.loader import MAX_PARTS, MAX_YAML_DEPTH


def lack_copy(tmp_path: Path, old: str | None = None, new: str = "") -> Path:
    return copied_kit(tmp_path, *([] if old is None else [(old, new)]), count=1)


def error_of(kit: Path) -> KitError:
    with pytest.raises(KitError) as caught:
        load_kit(kit)
    assert caught.value.file.startswith(str(kit.parent))
    return caught.value


def test_a_billion_legs_is_refused_before_anything_is_built(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path, "{table_top: 1, leg: 4}", "{table_top: 1, leg: 1000000000}")
    tracemalloc.start()
    try:
        err = error_of(kit)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert err.field == "parts.leg"
    assert f"the limit is {MAX_PARTS:,}" in err.message
    assert peak < 20_000_000


def test_many_fasteners_are_refused(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path, "{double_screw: 4}", "{double_screw: 10000000000}")
    assert error_of(kit).field == "attach_parts.double_screw"


def test_an_alias_bomb_is_refused_and_not_echoed(tmp_path: Path) -> None:
    bomb = ["a: &a [x, x, x, x, x, x, x, x, x, x]"]
    for level in "bcdefghi":
        prev = chr(ord(level) - 1)
        bomb.append(f"{level}: &{level} [*{prev}, *{prev}, *{prev}, *{prev}, *{prev}, *{prev}]")
    kit = lack_copy(tmp_path, "file: leg.xml", "file: *i")
    text = kit.read_text()
    kit.write_text("\n".join(bomb) + "\n" + text)
    err = error_of(kit)
    assert "aliases" in err.message
    assert err.field.startswith("line")
    assert len(err.render()) < 300


def test_deep_nesting_is_refused_without_recursion_error(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path)
    kit.write_text("parts: " + "[" * 20000 + "]" * 20000 + "\n")
    err = error_of(kit)
    assert f"nested more than {MAX_YAML_DEPTH} levels" in err.message
    assert err.field == "line 1"


@pytest.mark.parametrize("digits", [31, 5000])
def test_huge_numbers_are_refused(tmp_path: Path, digits: int) -> None:
    kit = lack_copy(tmp_path, "{table_top: 1, leg: 4}", "{table_top: 1, leg: " + "9" * digits + "}")
    err = error_of(kit)
    assert "at most 30" in err.message and err.field == "line 3"
    assert len(err.render()) < 300


def test_exponent_without_a_dot_is_a_number(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path, "hole_diameters: [0.006]", "hole_diameters: [6e-3]")
    assert load_kit(kit).hole_diameters == (0.006,)
    kit = lack_copy(tmp_path / "b", "{double_screw: 0.006}", "{double_screw: 6E-3}")
    assert load_kit(kit).fasteners[0].diameter == 0.006


def test_missing_parts_is_named(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path, "parts: {table_top: 1, leg: 4}\n", "")
    err = error_of(kit)
    assert err.field == "parts" and "missing field" in err.message
    kit = lack_copy(tmp_path / "b", "parts: {table_top: 1, leg: 4}\n", "part: {table_top: 1}\n")
    err = error_of(kit)
    assert err.field == "part" and "did you mean 'parts'" in err.message


def test_a_long_file_name_is_clipped_in_the_message(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path, "file: leg.xml", "file: /" + "x" * 5000)
    err = error_of(kit)
    assert err.field == "leg.file" and len(err.render()) < 300


def test_oversized_kit_file_is_not_read(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path)
    kit.write_text(kit.read_text() + "#" * 2_000_000 + "\n")
    err = error_of(kit)
    assert err.field == "<file>" and "limit" in err.message


def test_non_utf8_kit(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path)
    kit.write_bytes(kit.read_bytes() + b"\xff\n")
    assert "not UTF-8" in error_of(kit).message


def _with_mesh(tmp_path: Path, name: str, data: bytes) -> Path:
    kit = lack_copy(tmp_path, "file: leg.xml", f"file: {name}")
    (kit.parent / name).write_bytes(data)
    return kit


def test_malformed_binary_stl(tmp_path: Path) -> None:
    kit = _with_mesh(tmp_path, "bad.stl", b"\0" * 80 + struct.pack("<I", 1000) + b"\1" * 50)
    err = error_of(kit)
    assert err.field == "<mesh>" and "malformed binary STL" in err.message
    assert "charset" not in err.message


def test_ascii_stl_that_is_not_text(tmp_path: Path) -> None:
    kit = _with_mesh(tmp_path, "bad.stl", b"solid x\n\xff\xfe facet\n")
    assert "malformed ASCII STL" in error_of(kit).message


@pytest.mark.parametrize(
    "text, line, message",
    [
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n", 4, "at least 3 vertices"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n", 4, "out of range"),
        ("v 0 0 0\nv 1 0\n", 2, "3 numbers"),
        ("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 x\n", 4, "not a vertex index"),
    ],
)
def test_truncated_obj(tmp_path: Path, text: str, line: int, message: str) -> None:
    err = error_of(_with_mesh(tmp_path, "bad.obj", text.encode()))
    assert err.field == f"line {line}" and message in err.message


def test_good_meshes_still_load(tmp_path: Path) -> None:
    obj = "v 0 0 0\nv 0.4 0 0\nv 0 0.05 0\nv 0 0 0.05\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n"
    kit = lack_copy(tmp_path, "center: [0.200, 0.025, 0.025]", "center: [0.1, 0.01, 0.01]")
    (kit.parent / "leg.obj").write_text(obj)
    kit.write_text(kit.read_text().replace("file: leg.xml", "file: leg.obj"))
    parts = load_kit(kit).parts
    assert parts[1].shapes[0].kind == "mesh"


def test_a_kit_drawn_in_millimetres_is_refused_with_the_reason(tmp_path: Path) -> None:
    kit = lack_copy(tmp_path)
    top = kit.parent / "table_top.xml"
    text = top.read_text()
    assert "<Extents>" in text
    start = text.index("<Extents>") + len("<Extents>")
    end = text.index("</Extents>")
    extents = " ".join(str(float(v) * 1000) for v in text[start:end].split())
    top.write_text(text[:start] + extents + text[end:])
    error = error_of(kit)
    assert error.field == "table_top.file"
    assert "millimetres" in error.message and "m across" in error.message
