"""Diagnostics as data, and the sink every phase reports them to."""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.diagnostics.codes import CODES, Severity
from abpl.diagnostics.span import SourceFile, Span


@dataclass(frozen=True)
class Label:
    """A secondary location, e.g. the earlier definition of a duplicate."""

    span: Span
    message: str


@dataclass(frozen=True)
class Diagnostic:
    code: str
    message: str
    span: Span | None
    help: str | None = None
    notes: tuple[str, ...] = ()
    labels: tuple[Label, ...] = ()

    @property
    def severity(self) -> Severity:
        return CODES[self.code].severity

    @property
    def is_error(self) -> bool:
        return self.severity is Severity.ERROR

    def sort_key(self) -> tuple:
        s = self.span
        return (s.file, s.line, s.column, self.code) if s else ("", 0, 0, self.code)


@dataclass
class DiagnosticSink:
    """Collects the diagnostics of a run; phases report here instead of raising."""

    diagnostics: list[Diagnostic] = field(default_factory=list)
    sources: dict[str, SourceFile] = field(default_factory=dict)

    def add_source(self, source: SourceFile) -> None:
        self.sources[source.name] = source

    def report(
        self,
        code: str,
        message: str,
        span: Span | None,
        *,
        help: str | None = None,
        notes: tuple[str, ...] = (),
        labels: tuple[Label, ...] = (),
    ) -> Diagnostic:
        if code not in CODES:
            raise KeyError(f"unregistered diagnostic code {code}")
        diag = Diagnostic(code, message, span, help, tuple(notes), tuple(labels))
        if diag not in self.diagnostics:
            self.diagnostics.append(diag)
        return diag

    @property
    def has_errors(self) -> bool:
        return any(d.is_error for d in self.diagnostics)

    def errors(self) -> list[Diagnostic]:
        return [d for d in self.sorted() if d.is_error]

    def sorted(self) -> list[Diagnostic]:
        return sorted(self.diagnostics, key=Diagnostic.sort_key)
