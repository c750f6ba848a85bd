"""The TextMate grammar (editors/vscode/syntaxes) gives every character of every ABPL file in the
repository the same class as the Pygments lexer does: the two highlighters share one token set.

The grammar is run by a small TextMate engine (line by line; at each point the rule whose match
starts first wins, ties going to the earlier rule; begin/end rules carry over lines)."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from abpl.conformance.case import suite_dir

pygments = pytest.importorskip("pygments")
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String  # noqa: E402

from abpl.pygments_lexer import ABPLLexer  # noqa: E402

ROOT = Path(__file__).resolve().parents[3]
GRAMMAR = ROOT / "editors" / "vscode" / "syntaxes" / "abpl.tmLanguage.json"
PACKAGE = ROOT / "editors" / "vscode" / "package.json"

# TextMate scope -> Pygments token: the shared token set
SCOPES = {
    "comment.line.double-slash.abpl": Comment.Single,
    "comment.block.abpl": Comment.Multiline,
    "string.quoted.double.abpl": String,
    "storage.type.declaration.abpl": Keyword.Declaration,
    "entity.name.type.abpl": Name.Class,
    "entity.name.function.abpl": Name.Function,
    "keyword.control.import.abpl": Keyword.Namespace,
    "keyword.other.abpl": Keyword,
    "constant.language.abpl": Keyword.Constant,
    "support.type.builtin.abpl": Name.Builtin,
    "variable.other.abpl": Name,
    "constant.numeric.integer.abpl": Number.Integer,
    "keyword.operator.abpl": Operator,
    "punctuation.separator.abpl": Punctuation,
}


def files() -> list[Path]:
    found = sorted((ROOT / "conformance").rglob("*.abpl"))
    found += sorted(suite_dir().rglob("*.abpl"))
    found += sorted((ROOT / "stdlib").glob("*.abpl")) + sorted((ROOT / "examples").rglob("*.abpl"))
    return found


def textmate_classes(grammar: dict, text: str) -> list[str | None]:
    """The scope of each character of `text` (None where no rule matched)."""
    out: list[str | None] = [None] * len(text)
    rules = [
        (r, re.compile(r.get("match") or r["begin"]), re.compile(r["end"]) if "end" in r else None)
        for r in grammar["patterns"]
    ]
    inside = None  # the begin/end rule that is open
    offset = 0
    for line in text.split("\n"):
        pos = 0
        while pos <= len(line):
            if inside is not None:
                rule, _, end = inside
                m = end.search(line, pos)
                stop = m.end() if m else len(line)
                for i in range(pos, stop):
                    out[offset + i] = rule["name"]
                if m is None:
                    break
                inside, pos = None, stop
                continue
            best = None
            for rule, rx, end in rules:
                m = rx.search(line, pos)
                if m and (best is None or m.start() < best[1].start()):
                    best = (rule, m, end)
            if best is None:
                break
            rule, m, end = best
            if end is not None:
                for i in range(m.start(), m.end()):
                    out[offset + i] = rule["name"]
                inside, pos = (rule, None, end), m.end()
                continue
            if "captures" in rule:
                for group, cap in rule["captures"].items():
                    for i in range(m.start(int(group)), m.end(int(group))):
                        out[offset + i] = cap["name"]
            else:
                for i in range(m.start(), m.end()):
                    out[offset + i] = rule["name"]
            pos = max(m.end(), pos + 1)
        offset += len(line) + 1
    return out


def pygments_classes(text: str) -> list:
    out = []
    for token, value in _tokens(text):
        out.extend([token] * len(value))
    return out


def _tokens(text: str):
    for _, token, value in ABPLLexer().get_tokens_unprocessed(text):
        yield token, value


@pytest.mark.parametrize("path", files(), ids=lambda p: p.name)
def test_grammar_agrees_with_the_pygments_lexer(path: Path) -> None:
    grammar = json.loads(GRAMMAR.read_text(encoding="utf-8"))
    text = path.read_text(encoding="utf-8").replace("\r\n", "\n")
    ours = textmate_classes(grammar, text)
    theirs = pygments_classes(text)
    assert len(theirs) == len(text)
    for i, (scope, token) in enumerate(zip(ours, theirs)):
        if text[i].isspace() or token in pygments.token.Error:
            continue
        line = text.count("\n", 0, i) + 1
        assert SCOPES.get(scope) == token, (
            f"{path.name}:{line}: {text[i]!r} is {scope} here, {token} in Pygments"
        )


def test_every_scope_is_in_the_token_set() -> None:
    grammar = json.loads(GRAMMAR.read_text(encoding="utf-8"))
    names = set()
    for rule in grammar["patterns"]:
        names.add(rule.get("name"))
        names.update(c["name"] for c in rule.get("captures", {}).values())
    names.discard(None)
    assert names == set(SCOPES)


def test_vscode_manifest_starts_abpl_lsp() -> None:
    manifest = json.loads(PACKAGE.read_text(encoding="utf-8"))
    (lang,) = manifest["contributes"]["languages"]
    assert lang["id"] == "abpl" and ".abpl" in lang["extensions"]
    (grammar,) = manifest["contributes"]["grammars"]
    assert (PACKAGE.parent / grammar["path"]).resolve() == GRAMMAR.resolve()
    assert (PACKAGE.parent / lang["configuration"]).is_file()
    command = manifest["contributes"]["configuration"]["properties"]["abpl.server.command"]
    assert command["default"] == ["abpl", "lsp"]
    main = (PACKAGE.parent / manifest["main"]).read_text(encoding="utf-8")
    assert "vscode-languageclient/node" in main and "server.command" in main
    assert "vscode-languageclient" in manifest["dependencies"]
