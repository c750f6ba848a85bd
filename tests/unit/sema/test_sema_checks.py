"""Semantic checks beyond the conformance cases: values, imports, cascades, lints."""

from __future__ import annotations

from pathlib import Path

from abpl.api import check_file, check_text


def codes(text: str, **kw) -> list[tuple[str, int]]:
    result = check_text(text, "t.abpl", **kw)
    return [(d.code, d.span.line) for d in result.diagnostics]


def model(text: str, **kw):
    result = check_text(text, "t.abpl", **kw)
    assert result.ok, [(d.code, d.message) for d in result.diagnostics]
    return result.model


# ---- initial values ----


def test_defaults_and_overrides() -> None:
    m = model(
        "type Room {}\nobject hall(Room){}\n"
        "type Spot { property(Object) at; property(bool) used; property(bool) ok = True; }\n"
        "type Box { object lid(Spot){ used = True; } group slot(Spot)[2]{ at = hall; } }\n"
        "object box(Box){ lid.used = False; slot[1].at = box.lid; }\n"
        "group boxes(Box)[2]{ slot[0].ok = False; }\n"
        "goal g() { box.lid.used; }\n"
    )
    values = {
        p: m.lookup(p).values
        for p in ("box.lid", "box.slot[0]", "box.slot[1]", "boxes[1].slot[0]", "boxes[0].lid")
    }
    assert values["box.lid"] == {"at": None, "used": False, "ok": True}  # outer block wins
    assert values["box.slot[0]"]["at"] is m.lookup("hall")
    assert values["box.slot[1]"]["at"] is m.lookup("box.lid")
    assert values["boxes[1].slot[0]"] == {"at": m.lookup("hall"), "used": False, "ok": False}
    assert values["boxes[0].lid"]["used"] is True


def test_inherited_members_are_instantiated() -> None:
    m = model(
        "type Part { object hole(Spot){} property(bool) done; }\ntype Spot {}\n"
        "type Leg : Part { group pin(Spot)[2]{} }\nobject leg(Leg){ done = True; }\n"
        "goal g() { leg.done; }\n"
    )
    assert sorted(m.lookup("leg").children) == ["hole"] and len(m.lookup("leg").groups["pin"]) == 2
    assert m.lookup("leg").values == {"done": True}
    assert m.lookup("leg.pin[1]").type.name == "Spot"


def test_subtype_values_and_arguments() -> None:
    m = model(
        "type Place {}\ntype Room : Place {}\ntype Bot { property(Place) at = hall; }\n"
        "object hall(Room){}\nobject bot(Bot){}\n"
        "action go(b(Bot), r(Room)) { pre { b.at != r; } post { b.at = r; } }\n"
        "goal g() { bot.at == hall; }\n"
    )
    assert m.lookup("bot").values["at"] is m.lookup("hall")


def test_object_typed_property_takes_anything() -> None:
    model(
        "type A { property(Object) x; }\ntype B {}\nobject b(B){}\nobject a(A){ x = b; }\n"
        "object c(A){ x = a; }\ngoal g() { a.x == b; c.x != None; }\n"
    )


# ---- imports ----


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_imports_relative_to_the_importing_file(tmp_path: Path) -> None:
    write(tmp_path / "lib" / "rooms.abpl", "type Room {}\nobject hall(Room){}\n")
    write(
        tmp_path / "lib" / "robot.abpl",
        'import "rooms.abpl";\ntype Robot { property(Room) at = hall; }\n',
    )
    main = write(
        tmp_path / "main.abpl",
        'import "lib/robot.abpl";\nimport "lib/rooms.abpl";\n'
        "object r(Robot){}\ngoal g() { r.at == hall; }\n",
    )
    result = check_file(main)
    assert result.ok, [d.message for d in result.diagnostics]
    assert result.model.lookup("r").values["at"] is result.model.lookup("hall")


def test_import_cycles_and_self_imports(tmp_path: Path) -> None:
    write(tmp_path / "b.abpl", 'import "a.abpl";\nimport "b.abpl";\ntype B {}\n')
    a = write(
        tmp_path / "a.abpl",
        'import "b.abpl";\ntype A { property(B) b; }\nobject a(A){}\ngoal g() { a.b == None; }\n',
    )
    assert check_file(a).ok


def test_errors_in_an_imported_file_point_into_it(tmp_path: Path) -> None:
    lib = write(tmp_path / "lib.abpl", "type Room {\n  property(bool) lit = None;\n}\n")
    main = write(tmp_path / "main.abpl", 'import "lib.abpl";\nobject r(Room){}\n')
    result = check_file(main)
    (diag,) = result.diagnostics
    assert diag.code == "E0303" and (diag.span.file, diag.span.line) == (str(lib), 2)
    assert str(lib) in result.sink.sources


def test_syntax_error_in_an_imported_file(tmp_path: Path) -> None:
    lib = write(tmp_path / "lib.abpl", "type Room {\n")
    main = write(tmp_path / "main.abpl", 'import "lib.abpl";\ntype A {}\n')
    result = check_file(main)
    assert [(d.code, d.span.file) for d in result.diagnostics][0] == ("E0002", str(lib))
    assert not result.ok


def test_unknown_imports(tmp_path: Path) -> None:
    assert codes('import "missing.abpl";\nimport nothing_here;\n', base_dir=tmp_path) == [
        ("E0603", 1),
        ("E0603", 2),
    ]
    assert codes('import "x";', base_dir=tmp_path)[0] == ("E0603", 1)


def test_names_from_imports_collide(tmp_path: Path) -> None:
    write(tmp_path / "lib.abpl", "type Room {}\n")
    assert ("E0201", 2) in codes('import "lib.abpl";\ntype Room {}\n', base_dir=tmp_path)


# ---- all errors, no cascades ----


def test_all_errors_are_reported_sorted() -> None:
    got = codes(
        "type A { property(B) x; }\ntype A {}\nobject a(C){}\n"
        "action f(p(D)) { pre { p.x; } }\ngoal g() { q.x; }\n"
    )
    assert got == [("E0101", 1), ("E0201", 2), ("E0101", 3), ("E0104", 4), ("E0102", 5)]


def test_no_cascade_from_a_broken_member() -> None:
    assert codes(
        "type A { property(Nope) x; object y(Nada){} }\nobject a(A){ x = None; }\n"
        "action f(p(A)) { pre { p.x == None; p.y.z; } post { p.x = None; } }\n"
    ) == [("E0101", 1), ("E0101", 1)]


def test_no_cascade_from_a_broken_object_or_parameter() -> None:
    assert codes(
        "object o(Nope){}\ngroup g(Nope)[0]{}\n"
        "action f(p(Nada), q(Object)) { pre { p.x; o.y; g[0].z; q == o; } }\n"
    ) == [("E0101", 1), ("E0502", 2), ("E0104", 3)]


def test_good_parameters_still_checked_next_to_a_bad_one() -> None:
    assert codes("type A {}\naction f(p(Nope), q(A)) { pre { q.missing; } }\n") == [
        ("E0104", 2),
        ("E0103", 2),
    ]


def test_recursive_type_with_initial_values_does_not_crash() -> None:
    assert codes(
        "type A { object s(A){} property(bool) b; }\nobject x(A){ s.b = True; }\n"
        "goal g() { x.s.b; }\n"
    ) == [("E0601", 1)]


def test_types_no_object_has_are_checked() -> None:
    assert codes("type T { property(bool) b = nobody; }\n") == [("E0102", 1)]


def test_type_name_is_not_a_value() -> None:
    assert codes(
        "type A { property(Object) x; }\nobject a(A){ x = A; }\ngoal g() { a.x == Object; bool; }\n"
    ) == [("E0309", 2), ("E0309", 3), ("E0309", 3)]


def test_parameter_hides_an_object_of_the_same_name() -> None:
    m = model(
        "type A { property(bool) b; }\nobject a(A){}\ngroup g(A)[2]{}\n"
        "action f(a(A), g(A)) { pre { !a.b; !g.b; } post { a.b = True; } }\n"
        "goal x() { a.b; }\n"
    )
    assert m.actions["f"].pre[1].operand.left.term.name == "g"  # the parameter, not the group


# ---- lints ----


def test_unused_action_is_found_backwards_from_the_goals() -> None:
    text = (
        "type L { property(bool) a; property(bool) b; property(bool) c; property(bool) d; }\n"
        "object l(L){}\n"
        "action make_a(x(L)) { pre { x.b; } post { x.a = True; } }\n"
        "action make_b(x(L)) { post { x.b = True; } }\n"
        "action make_c(x(L)) { pre { x.d; } post { x.c = True; } }\n"
        "action make_d(x(L)) { pre { x.c; } post { x.d = True; } }\n"
        "goal g() { l.a; }\n"
    )
    assert codes(text) == [("W0002", 5), ("W0002", 6)]  # c and d only feed each other


def test_no_unused_action_warning_without_goals() -> None:
    assert codes("type L { property(bool) a; }\naction f(x(L)) { post { x.a = True; } }\n") == [
        ("W0003", 1)
    ]


def test_never_applies_counts_subtypes() -> None:
    base = (
        "type L {{ property(bool) a; }}\ntype M : L {{}}\ngroup l(L)[2]{{}}\n"
        "group m(M)[{n}]{{}}\naction f(x(L)[4]) {{ post {{ x[0].a = True; }} }}\n"
        "goal g() {{ l[0].a; }}\n"
    )
    assert codes(base.format(n=2)) == []
    assert codes(base.format(n=1)) == [("W0001", 5)]


def test_warnings_do_not_stop_the_model() -> None:
    result = check_text("type A {}\n")
    assert result.ok and result.model is not None
    assert [d.code for d in result.diagnostics] == ["W0003"]
