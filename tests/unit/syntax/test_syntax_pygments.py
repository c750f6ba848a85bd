"""The Pygments lexer: Listing 2 and 3 lex without Error tokens, tokens get the right kinds."""

from __future__ import annotations

import tomllib
from importlib import metadata
from pathlib import Path

from pygments.lexers import get_lexer_by_name, get_lexer_for_filename
from pygments.token import Comment, Error, Keyword, Name, Number, Operator
from reference_material import shared_file

from abpl.pygments_lexer import ABPLLexer

ROOT = Path(__file__).resolve().parents[3]
DATA = shared_file("paper")


def tokens(text: str) -> list[tuple]:
    return [(t, v) for t, v in ABPLLexer().get_tokens(text) if v.strip()]


def test_listings_lex_without_errors() -> None:
    for name in ("listing2-lack-blueprint.abpl", "listing3-lack-recipe.abpl"):
        text = (DATA / name).read_text(encoding="utf-8")
        toks = list(ABPLLexer().get_tokens(text))
        assert not [v for t, v in toks if t in Error], name
        assert "".join(v for _, v in toks) == text  # the lexer covers the whole text


def test_conformance_cases_lex_without_errors() -> None:
    for path in sorted((ROOT / "conformance" / "frontend").glob("*.abpl")):
        text = path.read_text(encoding="utf-8")
        if "error[E0003]" in text or "error[E0004]" in text:
            continue  # deliberately invalid characters
        assert not [v for t, v in ABPLLexer().get_tokens(text) if t in Error], path.name


def test_token_kinds() -> None:
    toks = tokens(
        "type Leg : Part { property(bool) up = True; group g(Object)[4]{} } // c\n"
        "/* block\n */ action go() { pre { !a.b && c != None; } }"
    )
    assert (Keyword.Declaration, "type") in toks and (Name.Class, "Leg") in toks
    assert (Keyword, "property") in toks and (Name.Builtin, "bool") in toks
    assert (Name.Builtin, "Object") in toks and (Keyword.Constant, "True") in toks
    assert (Keyword.Constant, "None") in toks and (Number.Integer, "4") in toks
    assert (Name.Function, "go") in toks and (Keyword, "pre") in toks
    assert (Operator, "&&") in toks and (Operator, "!=") in toks and (Operator, "!") in toks
    assert (Comment.Single, "// c") in toks
    assert any(t in Comment.Multiline and "block" in v for t, v in toks)


def test_recipe_keywords() -> None:
    toks = tokens("step flip(robot, leg) where leg[0] = leg[2];")
    assert (Keyword, "step") in toks and (Name.Function, "flip") in toks
    assert (Keyword, "where") in toks


def test_metadata() -> None:
    assert ABPLLexer.name == "ABPL"
    assert ABPLLexer.aliases == ["abpl"] and ABPLLexer.filenames == ["*.abpl"]


def test_entry_point_declared() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    entry = project["project"]["entry-points"]["pygments.lexers"]["abpl"]
    module, _, attr = entry.partition(":")
    assert (module, attr) == ("abpl.pygments_lexer", "ABPLLexer")


def test_registered_with_pygments_when_installed() -> None:
    found = [ep for ep in metadata.entry_points(group="pygments.lexers") if ep.name == "abpl"]
    if not found:
        import pytest

        pytest.skip("the package is not installed (pip install -e .): no entry points")
    assert get_lexer_by_name("abpl").__class__.__name__ == "ABPLLexer"
    assert get_lexer_for_filename("lack.abpl").__class__.__name__ == "ABPLLexer"
