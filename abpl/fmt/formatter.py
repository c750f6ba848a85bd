"""`abpl fmt`: the canonical layout of an ABPL program or recipe, comments kept.

Layout: two-space indent; one declaration, member or statement a line; empty bodies as
`{}` (as in the paper's listings); at most one blank line kept between declarations.
"""

from __future__ import annotations

from abpl.diagnostics import Span
from abpl.syntax import ast

INDENT = "  "
_PREC = {ast.Or: 1, ast.And: 2, ast.Not: 3}


def format_program(program: ast.Program, source_text: str) -> str:
    return _Formatter(program.comments, source_text).program(program)


def format_recipe(recipe: ast.Recipe, source_text: str) -> str:
    return _Formatter(recipe.comments, source_text).recipe(recipe)


class _Formatter:
    def __init__(self, comments: tuple[ast.Comment, ...], source_text: str) -> None:
        self.comments = sorted(comments, key=lambda c: (c.span.line, c.span.column))
        self.next_comment = 0
        self.lines: list[str] = []
        self.blank_before = _blank_lines(source_text)
        self.last_line: int | None = None

    # ---- comments ----
    # A comment that starts on the source line of the last emitted line stays at the end of
    # that line; any other comment goes on a line of its own before the next node.
    def _flush_before(self, line: int, column: int, depth: int) -> None:
        while self.next_comment < len(self.comments):
            c = self.comments[self.next_comment]
            if (c.span.line, c.span.column) >= (line, column):
                break
            if c.span.line == self.last_line and "\n" not in c.text and self.lines:
                self.lines[-1] += " " + c.text.rstrip()
            else:
                if self.lines and c.span.line in self.blank_before and self.lines[-1] != "":
                    self.lines.append("")
                self._emit_comment(c, depth)
                self.last_line = c.span.end_line
            self.next_comment += 1

    def _emit_comment(self, c: ast.Comment, depth: int) -> None:
        text_lines = c.text.rstrip().split("\n")
        self.lines.append(INDENT * depth + text_lines[0].rstrip())
        self.lines.extend(t.rstrip() for t in text_lines[1:])

    def _line(self, text: str, depth: int, span: Span, src_line: int | None = None) -> None:
        """Emit one output line for the node at `span`; `src_line` is the source line a
        trailing comment must be on to stay on this line (default: where the node ends)."""
        self._flush_before(span.line, span.column, depth)
        self.lines.append(INDENT * depth + text)
        self.last_line = src_line or span.end_line

    def _close(self, depth: int, span: Span) -> None:
        """Emit the `}` ending a block whose node spans `span`."""
        self._flush_before(span.end_line, span.end_column - 1, depth + 1)
        self.lines.append(INDENT * depth + "}")
        self.last_line = span.end_line

    def _flush_trailing(self, before: Span) -> None:
        """Attach the comments that end the last emitted source line (and come before
        `before`) to its output line."""
        while self.next_comment < len(self.comments) and self.lines:
            c = self.comments[self.next_comment]
            if (
                c.span.line != self.last_line
                or "\n" in c.text
                or (c.span.line, c.span.column) >= (before.line, before.column)
            ):
                break
            self.lines[-1] += " " + c.text.rstrip()
            self.next_comment += 1

    def _blank(self, span: Span) -> None:
        self._flush_trailing(span)
        if self.lines and self.lines[-1] != "" and self._blank_precedes(span):
            self.lines.append("")

    def _blank_precedes(self, span: Span) -> bool:
        first = span.line
        pending = [
            c
            for c in self.comments[self.next_comment :]
            if c.span.line < span.line and c.span.line != self.last_line
        ]  # not trailing
        if pending:
            first = pending[0].span.line
        return first in self.blank_before

    def _finish(self) -> str:
        self._flush_before(10**9, 0, 0)
        while self.lines and self.lines[-1] == "":
            self.lines.pop()
        return "\n".join(self.lines) + "\n" if self.lines else ""

    # ---- programs ----
    def program(self, program: ast.Program) -> str:
        for item in program.items:
            self._blank(item.span)
            self._item(item, 0)
        return self._finish()

    def _item(self, item: ast.Item, depth: int) -> None:
        if isinstance(item, ast.ImportDecl):
            target = f'"{item.target}"' if item.is_file else item.target
            self._line(f"import {target};", depth, item.span)
        elif isinstance(item, ast.TypeDecl):
            parent = f" : {item.parent}" if item.parent else ""
            self._block(f"type {item.name}{parent}", item.members, depth, item.span, self._member)
        elif isinstance(item, (ast.ObjectDecl, ast.GroupDecl, ast.PropertyDecl)):
            self._member(item, depth)
        elif isinstance(item, ast.ActionDecl):
            self._action(item, depth)
        elif isinstance(item, ast.GoalDecl):
            head = f"goal {item.name}({_params(item.params)})"
            self._block(head, item.body, depth, item.span, self._statement, space=True)
        elif isinstance(item, ast.RelationDecl):
            self._member(item, depth)
        elif isinstance(item, ast.NumberDecl):
            args = ", ".join(item.arg_types)
            self._line(f"static number {item.name}({args});", depth, item.span)
        elif isinstance(item, ast.InitDecl):
            self._block("init", item.items, depth, item.span, self._init, space=True)

    def _member(self, m, depth: int) -> None:
        if isinstance(m, ast.PropertyDecl):
            default = f" = {m.default}" if m.default is not None else ""
            static = "static " if m.static else ""
            self._line(f"{static}property({m.type_name}) {m.name}{default};", depth, m.span)
        elif isinstance(m, ast.RelationDecl):
            static = "static " if m.static else ""
            args = ", ".join(m.arg_types)
            self._line(f"{static}relation {m.name}({args});", depth, m.span)
        elif isinstance(m, ast.GroupDecl):
            head = f"group {m.name}({m.type_name})[{m.size}]"
            self._block(head, m.inits, depth, m.span, self._init, space=False)
        elif m.members is not None:
            self._block(f"object {m.name}", m.members, depth, m.span, self._member)
        else:
            self._block(
                f"object {m.name}({m.type_name})", m.inits, depth, m.span, self._init, space=False
            )

    def _init(self, init: ast.Init | ast.Fact | ast.NumberFact, depth: int) -> None:
        if isinstance(init, ast.Fact):
            self._line(f"{init.call};", depth, init.span)
        elif isinstance(init, ast.NumberFact):
            self._line(f"{init.call} = {init.value};", depth, init.span)
        else:
            self._line(f"{init.target} = {init.value};", depth, init.span)

    def _block(self, head: str, body, depth: int, span: Span, emit, space: bool = True) -> None:
        sep = " " if space else ""
        start, end = (span.line, span.column), (span.end_line, span.end_column)
        inner_comments = any(
            start < (c.span.line, c.span.column) < end for c in self.comments[self.next_comment :]
        )
        if not body and not inner_comments:
            self._line(f"{head}{sep}{{}}", depth, span)
            return
        self._line(f"{head} {{", depth, span, src_line=span.line)
        for child in body:
            emit(child, depth + 1)
        self._close(depth, span)

    def _action(self, a: ast.ActionDecl, depth: int) -> None:
        head = f"action {a.name}({_params(a.params)})"
        if a.cost is not None:
            head += f" cost {a.cost}"
        if not (a.has_pre or a.has_post):
            self._block(head, (), depth, a.span, None)
            return
        self._line(f"{head} {{", depth, a.span, src_line=a.span.line)
        for kind, present, stmts, span in (
            ("pre", a.has_pre, a.pre, a.pre_span),
            ("post", a.has_post, a.post, a.post_span),
        ):
            if present:
                self._block(kind, stmts, depth + 1, span, self._statement)
        self._close(depth, a.span)

    def _statement(self, s: ast.Statement, depth: int) -> None:
        if isinstance(s, ast.Quantified):
            over = f"{s.var} in {s.group}" if s.group is not None else f"{s.var}({s.type_name})"
            self._block(f"{s.kind} {over}", s.body, depth, s.span, self._statement)
            return
        if isinstance(s, ast.Assign):
            self._line(f"{s.target} = {s.value};", depth, s.span)
        else:
            self._line(f"{cond_text(s.cond)};", depth, s.span)

    # ---- recipes ----
    def recipe(self, recipe: ast.Recipe) -> str:
        for step in recipe.steps:
            self._blank(step.span)
            self._line(step_text(step), 0, step.span)
        return self._finish()


def step_text(step: ast.Step) -> str:
    args = ", ".join(str(a) for a in step.args)
    where = ""
    if step.bindings:
        where = " where " + ", ".join(f"{b.symbol} = {b.member}" for b in step.bindings)
    return f"step {step.action}({args}){where};"


def _params(params: tuple[ast.Param, ...]) -> str:
    return ", ".join(
        f"{p.name}({p.type_name})" + (f"[{p.count}]" if p.count is not None else "") for p in params
    )


def cond_text(c: ast.Cond, parent_prec: int = 0) -> str:
    if isinstance(c, ast.Compare):
        return f"{c.left} {c.op} {c.right}"
    if isinstance(c, ast.Truth):
        return str(c.value)
    if isinstance(c, ast.Not):
        inner = c.operand
        text = cond_text(inner, _PREC[ast.Not])
        if isinstance(inner, ast.Compare):
            text = f"({text})"
        return f"!{text}"
    prec = _PREC[type(c)]
    op = " || " if isinstance(c, ast.Or) else " && "
    text = op.join(cond_text(o, prec) for o in c.operands)
    # `(a || b) || c` keeps its parentheses so that formatting never changes the tree
    return f"({text})" if prec <= parent_prec else text


def _blank_lines(text: str) -> set[int]:
    """Line numbers (1-based) that follow at least one blank line."""
    out: set[int] = set()
    prev_blank = False
    for n, line in enumerate(text.splitlines(), start=1):
        if not line.strip():
            prev_blank = True
            continue
        if prev_blank:
            out.add(n)
        prev_blank = False
    return out
