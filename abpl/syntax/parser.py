"""Parsing ABPL text into the AST. No lark object escapes this module."""

from __future__ import annotations

import hashlib
import os
import pickle
import sys
from pathlib import Path

import lark
from lark import Lark, Token, Transformer, Tree, v_args
from lark.exceptions import UnexpectedCharacters, UnexpectedEOF, UnexpectedInput, UnexpectedToken

from abpl.diagnostics import DiagnosticSink, SourceFile, Span
from abpl.keywords import RESERVED
from abpl.syntax import ast
from abpl.syntax.grammar_file import grammar_path

MAX_INT = 100_000  # group sizes and indices beyond this are surely mistakes
# Parse trees deeper than this are refused (E0006), so that no later phase, all of which
# walk conditions recursively, runs out of stack. About 60 nested parentheses.
MAX_DEPTH = 128

_TOKEN_NAMES = {
    "SEMICOLON": "`;`",
    "LBRACE": "`{`",
    "RBRACE": "`}`",
    "LPAR": "`(`",
    "RPAR": "`)`",
    "LSQB": "`[`",
    "RSQB": "`]`",
    "COMMA": "`,`",
    "DOT": "`.`",
    "COLON": "`:`",
    "EQUAL": "`=`",
    "EQ": "`==`",
    "NE": "`!=`",
    "BANG": "`!`",
    "HASH": "`#`",
    "NAME": "a name",
    "INT": "an integer",
    "STRING": "a string",
    "TRUE": "`True`",
    "FALSE": "`False`",
    "NONE": "`None`",
    "$END": "end of input",
    "__ANON_0": "`||`",
    "__ANON_1": "`&&`",
}


# The terminals of the grammar's keywords. Where a name cannot follow, the contextual lexer
# would read `typeT` as `type T`: a keyword glued to a name is refused instead.
_KEYWORD_TERMINALS = (
    "ACTION",
    "COST",
    "EXISTS",
    "FALSE",
    "FORALL",
    "GOAL",
    "GROUP",
    "IMPORT",
    "IN",
    "INIT",
    "NONE",
    "NUMBER",
    "OBJECT",
    "POST",
    "PRE",
    "PROPERTY",
    "RELATION",
    "STATIC",
    "STEP",
    "TRUE",
    "TYPE",
    "WHERE",
)
_NAME_CHAR = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_")
# Digits of an integer literal read at all; past MAX_INT it is refused anyway, and Python
# refuses to convert more than 4,300 digits.
_MAX_INT_DIGITS = len(str(MAX_INT))


class Parser:
    """Owns the compiled LALR tables; one per process is enough (see `default_parser`)."""

    def __init__(self, cache_dir: Path | None = None) -> None:
        self._comments: list[Token] = []
        self._reserved: list[Token] = []
        self._glued: list[Token] = []
        self._text = ""
        text = grammar_path().read_text(encoding="utf-8")
        options = dict(
            parser="lalr",
            start=["program", "recipe"],
            propagate_positions=True,
            maybe_placeholders=True,
            # NAME must come last: lark chains a callback after its own keyword check on NAME
            # with a condition that reads the loop variable late, i.e. the last key
            lexer_callbacks={
                "LINE_COMMENT": self._comments.append,
                "BLOCK_COMMENT": self._comments.append,
                **{k: self._check_keyword for k in _KEYWORD_TERMINALS},
                "NAME": self._check_name,
            },
        )
        cache = _cache_file(text, cache_dir)
        try:
            self._lark = Lark(text, cache=str(cache) if cache else False, **options)
        except (OSError, EOFError, pickle.UnpicklingError):  # a damaged cache: build afresh
            self._lark = Lark(text, cache=False, **options)

    def _check_name(self, tok: Token) -> Token:
        # keywords cannot be names: the contextual LALR lexer would accept most of them where
        # a name is expected, so they are rejected after lexing, with a message that says why
        if tok in RESERVED:
            self._reserved.append(tok)
        return tok

    def _check_keyword(self, tok: Token) -> Token:
        end = tok.end_pos if tok.end_pos is not None else tok.start_pos + len(tok)
        if end < len(self._text) and self._text[end] in _NAME_CHAR:
            self._glued.append(tok)
        return tok

    def parse_program(self, source: SourceFile, sink: DiagnosticSink) -> ast.Program | None:
        return self._parse(source, sink, "program")

    def parse_recipe(self, source: SourceFile, sink: DiagnosticSink) -> ast.Recipe | None:
        return self._parse(source, sink, "recipe")

    def _parse(self, source: SourceFile, sink: DiagnosticSink, start: str):
        sink.add_source(source)
        self._comments.clear()
        self._reserved.clear()
        self._glued.clear()
        self._text = source.text
        try:
            tree = self._lark.parse(source.text, start=start)
        except UnexpectedInput as err:
            if not self._report_glued(source, sink):
                _report_syntax_error(err, source, sink, start)
            return None
        finally:
            self._text = ""
        if self._report_glued(source, sink):
            return None
        too_deep = _too_deep(tree)
        if too_deep is not None:
            sink.report(
                "E0006",
                f"nested more than {MAX_DEPTH} levels deep",
                _point(source.name, too_deep.line, too_deep.column, 1),
                help="split the condition or declaration into simpler ones",
            )
            return None
        if self._reserved:
            for tok in self._reserved:
                sink.report(
                    "E0001",
                    f"`{tok}` is a reserved word and cannot be a name",
                    _token_span(source.name, tok),
                    help="choose another name",
                )
            return None
        comments = tuple(
            ast.Comment(str(t).replace("\r\n", "\n"), _token_span(source.name, t))
            for t in self._comments
        )
        builder = _AstBuilder(source.name, sink)
        node = builder.transform(tree)
        if builder.failed:
            return None
        return (
            ast.Program(node.span, node.items, comments)
            if start == "program"
            else ast.Recipe(node.span, node.steps, comments)
        )

    def _report_glued(self, source: SourceFile, sink: DiagnosticSink) -> bool:
        """Report keywords glued to the name after them (`typeT`); True if there were any."""
        for tok in self._glued:
            end = tok.end_pos if tok.end_pos is not None else tok.start_pos + len(tok)
            word = _word_at(source.text, tok.start_pos)
            sink.report(
                "E0001",
                f"`{word}` is not a keyword: `{tok}` must be followed by a space or symbol",
                Span(source.name, tok.line, tok.column, tok.line, tok.column + len(word)),
                help=f"write `{tok} {source.text[end : tok.start_pos + len(word)]}`",
            )
        return bool(self._glued)


def _word_at(text: str, start: int) -> str:
    end = start
    while end < len(text) and text[end] in _NAME_CHAR and end - start < 80:
        end += 1
    return text[start:end]


def _cache_file(grammar_text: str, cache_dir: Path | None) -> Path | None:
    """Where the compiled tables are kept between runs: a per-user folder
    (`$ABPL_CACHE_DIR`, else `$XDG_CACHE_HOME/abpl`, else `~/.cache/abpl`). lark checks the
    grammar's hash stored in the file and rebuilds it when stale. None: no usable folder."""
    if cache_dir is None:
        env = os.environ.get("ABPL_CACHE_DIR")
        if env == "":
            return None  # ABPL_CACHE_DIR= (empty) turns the cache off
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        cache_dir = Path(env) if env else Path(base) / "abpl"
    digest = hashlib.sha256(grammar_text.encode("utf-8")).hexdigest()[:16]
    name = f"grammar-{digest}-lark{lark.__version__}-py{sys.version_info[0]}{sys.version_info[1]}"
    try:
        cache_dir.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None
    return cache_dir / f"{name}.pickle" if os.access(cache_dir, os.W_OK) else None


_default: list[Parser] = []


def default_parser() -> Parser:
    """The process-wide parser, built on first use (~50 ms to build the tables, ~5 ms to
    load them from the cache)."""
    if not _default:
        _default.append(Parser())
    return _default[0]


def parse_program(source: SourceFile, sink: DiagnosticSink) -> ast.Program | None:
    return default_parser().parse_program(source, sink)


def parse_recipe(source: SourceFile, sink: DiagnosticSink) -> ast.Recipe | None:
    return default_parser().parse_recipe(source, sink)


# ---- syntax errors ----


def _report_syntax_error(
    err: UnexpectedInput, source: SourceFile, sink: DiagnosticSink, start: str = "program"
) -> None:
    text = source.text
    if isinstance(err, UnexpectedCharacters):
        line, col = err.line, err.column
        if text.startswith("/*", err.pos_in_stream):
            sink.report(
                "E0004",
                "unterminated block comment",
                _point(source.name, line, col, 2),
                help="close the comment with `*/`",
            )
            return
        char = text[err.pos_in_stream] if err.pos_in_stream < len(text) else ""
        if char == '"':
            sink.report(
                "E0003",
                "unterminated string",
                _point(source.name, line, col, 1),
                help='a string ends with `"` on the same line',
            )
            return
        sink.report(
            "E0003",
            f"invalid character {char!r}",
            _point(source.name, line, col, 1),
            help=_expected_help(err.allowed) if err.allowed else None,
        )
        return
    if isinstance(err, UnexpectedEOF) or (
        isinstance(err, UnexpectedToken) and err.token.type == "$END"
    ):
        tok = getattr(err, "token", None)
        if tok is not None and tok.end_line:  # `$END` borrows the last token's position
            line, col = tok.end_line, tok.end_column
        else:
            line, col = _end_position(text)
        expected = getattr(err, "expected", None) or getattr(err, "accepts", None) or ()
        sink.report(
            "E0002",
            "unexpected end of input",
            _point(source.name, line, col, 1),
            help=_expected_help(expected),
        )
        return
    if isinstance(err, UnexpectedToken):
        tok = err.token
        expected = err.accepts or err.expected
        help_ = _expected_help(expected)
        if start == "program" and str(tok) == "step" and "TYPE" in expected:
            help_ = (
                "a recipe is not a blueprint; check it against one with "
                "`abpl check BLUEPRINT --recipe RECIPE`"
            )
        sink.report(
            "E0001", f"unexpected {_describe_token(tok)}", _token_span(source.name, tok), help=help_
        )
        return
    sink.report("E0001", "syntax error", _point(source.name, err.line, err.column, 1))


def _too_deep(tree: Tree):
    """The position (lark meta) of the first node deeper than MAX_DEPTH, or None."""
    stack = [(tree, 1)]
    while stack:
        node, depth = stack.pop()
        if depth > MAX_DEPTH:
            return node.meta
        stack.extend((c, depth + 1) for c in node.children if isinstance(c, Tree))
    return None


def _describe_token(tok: Token) -> str:
    if tok.type == "NAME":
        return f"name `{tok}`"
    if tok.type == "INT":
        return f"integer `{tok}`"
    return f"`{tok}`"


def _expected_help(expected) -> str | None:
    names = sorted(
        {
            _TOKEN_NAMES.get(t, f"`{t.lower()}`" if t.isalpha() else t)
            for t in expected
            if not t.startswith("__")
        }
        | {_TOKEN_NAMES[t] for t in expected if t in _TOKEN_NAMES}
    )
    if not names:
        return None
    if len(names) > 8:
        return "expected one of " + ", ".join(names[:8]) + ", ..."
    if len(names) == 1:
        return f"expected {names[0]}"
    return "expected " + ", ".join(names[:-1]) + " or " + names[-1]


def _end_position(text: str) -> tuple[int, int]:
    lines = text.split("\n")  # as the lexer counts lines
    # point at the last non-blank character, where the reader's eye is
    for i in range(len(lines) - 1, -1, -1):
        if lines[i].strip():
            return i + 1, len(lines[i].rstrip()) + 1
    return 1, 1


def _point(file: str, line: int, col: int, width: int) -> Span:
    return Span(file, line, col, line, col + width)


def _token_span(file: str, tok: Token) -> Span:
    end_line = tok.end_line or tok.line
    end_col = tok.end_column or (tok.column + len(tok))
    return Span(file, tok.line, tok.column, end_line, end_col)


# ---- parse tree -> AST ----


@v_args(meta=True)
class _AstBuilder(Transformer):
    def __init__(self, file: str, sink: DiagnosticSink) -> None:
        super().__init__()
        self.file = file
        self.sink = sink
        self.failed = False

    def _span(self, meta) -> Span:
        if getattr(meta, "empty", True):
            return Span(self.file, 1, 1, 1, 1)
        return Span(self.file, meta.line, meta.column, meta.end_line, meta.end_column)

    def _tspan(self, tok: Token) -> Span:
        return _token_span(self.file, tok)

    def _int(self, tok: Token) -> int:
        digits = str(tok).lstrip("0") or "0"
        if len(digits) > _MAX_INT_DIGITS:  # do not convert: a huge literal is slow or refused
            shown = str(tok) if len(tok) <= 20 else f"{str(tok)[:12]}... ({len(tok):,} digits)"
            self.sink.report("E0005", f"integer {shown} is larger than {MAX_INT}", self._tspan(tok))
            self.failed = True
            return MAX_INT
        value = int(digits)
        if value > MAX_INT:
            self.sink.report("E0005", f"integer {tok} is larger than {MAX_INT}", self._tspan(tok))
            self.failed = True
            return MAX_INT
        return value

    # paths and values
    def path(self, meta, children):
        root, *selectors = children
        return ast.Path(self._span(meta), str(root), tuple(selectors))

    def call(self, meta, children):
        target, *args = children
        return ast.Call(self._span(meta), target, tuple(a for a in args if a is not None))

    def field(self, meta, children):
        return ast.Field(self._tspan(children[0]), str(children[0]))

    def index(self, meta, children):
        return ast.Index(self._span(meta), self._int(children[0]))

    def concrete_index(self, meta, children):
        return ast.Index(self._span(meta), self._int(children[0]), concrete=True)

    def true(self, meta, children):
        return ast.BoolLit(self._span(meta), True)

    def false(self, meta, children):
        return ast.BoolLit(self._span(meta), False)

    def none(self, meta, children):
        return ast.NoneLit(self._span(meta))

    # conditions
    def compare(self, meta, children):
        left, op, right = children
        return ast.Compare(self._span(meta), left, str(op), right)

    def truth(self, meta, children):
        return ast.Truth(self._span(meta), children[0])

    def not_(self, meta, children):
        return ast.Not(self._span(meta), children[0])

    def and_(self, meta, children):
        return children[0] if len(children) == 1 else ast.And(self._span(meta), tuple(children))

    def or_(self, meta, children):
        return children[0] if len(children) == 1 else ast.Or(self._span(meta), tuple(children))

    # statements
    def assign_stmt(self, meta, children):
        return ast.Assign(self._span(meta), children[0], children[1])

    def cond_stmt(self, meta, children):
        return ast.CondStmt(self._span(meta), children[0])

    def quantified(self, meta, children):
        kind, var, type_tok, *body = children
        return ast.Quantified(
            self._span(meta),
            str(kind),
            str(var),
            self._tspan(var),
            type_name=str(type_tok),
            type_span=self._tspan(type_tok),
            body=tuple(body),
        )

    def quantified_in(self, meta, children):
        kind, var, group, *body = children
        return ast.Quantified(
            self._span(meta), str(kind), str(var), self._tspan(var), group=group, body=tuple(body)
        )

    def fact(self, meta, children):
        return ast.Fact(self._span(meta), children[0])

    def init_decl(self, meta, children):
        return ast.InitDecl(self._span(meta), tuple(children))

    def relation_decl(self, meta, children):
        static, name, *types = children
        return ast.RelationDecl(
            self._span(meta),
            str(name),
            tuple(str(t) for t in types),
            tuple(self._tspan(t) for t in types),
            static is not None,
        )

    def cost(self, meta, children):
        value = children[0]
        if isinstance(value, ast.Call):
            return ("cost", value.span, value)
        return ("cost", self._tspan(value), self._int(value))

    def number_decl(self, meta, children):
        _, name, *types = children
        return ast.NumberDecl(
            self._span(meta),
            str(name),
            tuple(str(t) for t in types),
            tuple(map(self._tspan, types)),
        )

    def number_fact(self, meta, children):
        return ast.NumberFact(self._span(meta), children[0], self._int(children[1]))

    def init(self, meta, children):
        return ast.Init(self._span(meta), children[0], children[1])

    def init_block(self, meta, children):
        return tuple(children)

    # declarations
    def import_decl(self, meta, children):
        tok = children[0]
        is_file = tok.type == "STRING"
        target = str(tok)[1:-1] if is_file else str(tok)
        return ast.ImportDecl(self._span(meta), target, is_file)

    def type_decl(self, meta, children):
        name, parent, *members = children
        return ast.TypeDecl(
            self._span(meta),
            str(name),
            str(parent) if parent else None,
            self._tspan(parent) if parent else None,
            tuple(members),
        )

    def property_decl(self, meta, children):
        static, type_tok, name, default = children
        return ast.PropertyDecl(
            self._span(meta),
            str(name),
            str(type_tok),
            self._tspan(type_tok),
            default,
            static is not None,
        )

    def typed_object(self, meta, children):
        name, type_tok, inits = children[0], children[1], children[2]
        return ast.ObjectDecl(
            self._span(meta), str(name), str(type_tok), self._tspan(type_tok), inits, None
        )

    def inline_object(self, meta, children):
        name, *members = [c for c in children if c is not None]
        return ast.ObjectDecl(self._span(meta), str(name), None, None, (), tuple(members))

    def group_decl(self, meta, children):
        name, type_tok, size_tok, inits = children[0], children[1], children[2], children[3]
        return ast.GroupDecl(
            self._span(meta),
            str(name),
            str(type_tok),
            self._tspan(type_tok),
            self._int(size_tok),
            self._tspan(size_tok),
            inits,
        )

    def param(self, meta, children):
        name, type_tok, count = children
        return ast.Param(
            self._span(meta),
            str(name),
            str(type_tok),
            self._tspan(type_tok),
            self._int(count) if count is not None else None,
            self._tspan(count) if count is not None else None,
        )

    def params(self, meta, children):
        return tuple(children)

    def pre_block(self, meta, children):
        return ("pre", self._span(meta), tuple(children))

    def post_block(self, meta, children):
        return ("post", self._span(meta), tuple(children))

    def action_decl(self, meta, children):
        name, params, cost, *parts = children
        pre: tuple = ()
        post: tuple = ()
        pre_span = post_span = None
        for kind, span, stmts in parts:
            if kind == "pre":
                if pre_span is not None:
                    self.sink.report("E0404", "an action has at most one `pre` block", span)
                pre, pre_span = pre + stmts, pre_span or span
            else:
                if post_span is not None:
                    self.sink.report("E0404", "an action has at most one `post` block", span)
                post, post_span = post + stmts, post_span or span
        return ast.ActionDecl(
            self._span(meta),
            str(name),
            params or (),
            pre,
            post,
            pre_span,
            post_span,
            pre_span is not None,
            post_span is not None,
            cost[2] if cost is not None else None,
            cost[1] if cost is not None else None,
        )

    def goal_decl(self, meta, children):
        name, params, *body = children
        return ast.GoalDecl(self._span(meta), str(name), params or (), tuple(body))

    def program(self, meta, children):
        return ast.Program(self._span(meta), tuple(children))

    # recipes
    def args(self, meta, children):
        return tuple(children)

    def binding(self, meta, children):
        return ast.Binding(self._span(meta), children[0], children[1])

    def where_clause(self, meta, children):
        return tuple(children)

    def step(self, meta, children):
        name, args, bindings = children
        return ast.Step(self._span(meta), str(name), args or (), bindings or ())

    def recipe(self, meta, children):
        return ast.Recipe(self._span(meta), tuple(children))


def first_word(text: str) -> str | None:
    """The first token of `text` after comments, without parsing (recipe or program?)."""
    import re

    stripped = re.sub(r"//[^\n]*|/\*(.|\n)*?\*/", " ", text)
    match = re.search(r"[A-Za-z_][A-Za-z0-9_]*(?:-[A-Za-z0-9_]+)*", stripped)
    return match.group(0) if match else None
