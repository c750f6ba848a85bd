"""Diagnostics: codes, spans, the sink phases report to, and renderers."""

from abpl.diagnostics.codes import CODES, Severity
from abpl.diagnostics.diagnostic import Diagnostic, DiagnosticSink, Label
from abpl.diagnostics.span import SourceFile, Span

__all__ = ["CODES", "Diagnostic", "DiagnosticSink", "Label", "Severity", "SourceFile", "Span"]
