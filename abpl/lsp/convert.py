"""Between the compiler's positions (1-based, in characters) and the protocol's (0-based, in
the client's code units), and from diagnostics to protocol diagnostics."""

from __future__ import annotations

from lsprotocol import types
from pygls import uris
from pygls.workspace import PositionCodec

from abpl.diagnostics import Diagnostic, SourceFile, Span
from abpl.diagnostics.codes import Severity


def to_filename(uri: str) -> str:
    """The name the compiler sees: a file path for `file:` URIs, the URI otherwise."""
    if uri.startswith("file:"):
        path = uris.to_fs_path(uri)
        if path:
            return path
    return uri


def to_uri(filename: str) -> str:
    if "://" in filename or filename.startswith("untitled:"):
        return filename
    return uris.from_fs_path(filename) or filename


class Positions:
    """Converts positions in the files of one analysis, whose texts it knows."""

    def __init__(self, sources: dict[str, SourceFile], codec: PositionCodec) -> None:
        self.sources = sources
        self.codec = codec
        self._lines: dict[str, list[str]] = {}

    def lines(self, file: str) -> list[str]:
        if file not in self._lines:
            src = self.sources.get(file)
            self._lines[file] = src.text.split("\n") if src else []
        return self._lines[file]

    def _units(self, file: str, line: int, column: int) -> types.Position:
        """1-based (line, character column) -> protocol position."""
        lines = self.lines(file)
        text = lines[line - 1] if 0 < line <= len(lines) else ""
        return types.Position(
            line=max(0, line - 1),
            character=self.codec.client_num_units(text[: max(0, column - 1)]),
        )

    def range(self, span: Span) -> types.Range:
        return types.Range(
            start=self._units(span.file, span.line, span.column),
            end=self._units(span.file, span.end_line, span.end_column),
        )

    def location(self, span: Span) -> types.Location:
        return types.Location(uri=to_uri(span.file), range=self.range(span))

    def from_protocol(self, file: str, pos: types.Position) -> tuple[int, int]:
        """Protocol position -> 1-based (line, column) in characters."""
        lines = self.lines(file)
        if not 0 <= pos.line < len(lines):
            return pos.line + 1, pos.character + 1
        text = lines[pos.line]
        units = 0
        for i, ch in enumerate(text):
            if units >= pos.character:
                return pos.line + 1, i + 1
            units += self.codec.client_num_units(ch)
        return pos.line + 1, len(text) + 1


def to_protocol(diag: Diagnostic, positions: Positions, file: str) -> types.Diagnostic:
    span = diag.span or Span(file, 1, 1, 1, 1)
    extra = [f"note: {n}" for n in diag.notes] + ([f"help: {diag.help}"] if diag.help else [])
    return types.Diagnostic(
        range=positions.range(span),
        message="\n".join([diag.message, *extra]),
        severity=types.DiagnosticSeverity.Error
        if diag.severity is Severity.ERROR
        else types.DiagnosticSeverity.Warning,
        code=diag.code,
        source="abpl",
        related_information=[
            types.DiagnosticRelatedInformation(
                location=positions.location(lbl.span), message=lbl.message
            )
            for lbl in diag.labels
        ]
        or None,
    )
