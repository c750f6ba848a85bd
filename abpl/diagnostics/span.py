"""Source positions: 1-based line and column, end column exclusive."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Span:
    file: str
    line: int
    column: int
    end_line: int
    end_column: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


@dataclass(frozen=True)
class SourceFile:
    """The text of one input, kept so diagnostics can quote the offending line."""

    name: str
    text: str

    def line_text(self, line: int) -> str:
        # split on "\n" only, as the lexer counts lines (str.splitlines also splits on \f, \v...)
        lines = self.text.split("\n")
        return lines[line - 1].rstrip("\r") if 0 < line <= len(lines) else ""
