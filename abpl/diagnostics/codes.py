"""The registry of diagnostic codes: one stable code per kind of problem.

`docs/diagnostics.md` documents each code; a test keeps the two in step.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum


class Severity(str, Enum):
    ERROR = "error"
    WARNING = "warning"


@dataclass(frozen=True)
class Code:
    code: str
    severity: Severity
    title: str


def _codes(*entries: tuple[str, str]) -> dict[str, Code]:
    table = {}
    for code, title in entries:
        severity = Severity.WARNING if code.startswith("W") else Severity.ERROR
        table[code] = Code(code, severity, title)
    return table


CODES: dict[str, Code] = _codes(
    # syntax
    ("E0001", "syntax error: unexpected token"),
    ("E0002", "syntax error: unexpected end of input"),
    ("E0003", "syntax error: invalid character"),
    ("E0004", "unterminated block comment"),
    ("E0005", "integer literal out of range"),
    ("E0006", "nesting too deep"),
    ("E0007", "input too large"),
    # names
    ("E0101", "undefined type"),
    ("E0102", "undefined name"),
    ("E0103", "undefined member"),
    ("E0104", "undefined parameter type"),
    ("E0105", "undefined action"),
    ("E0106", "undefined relation"),
    # duplicates
    ("E0201", "duplicate type"),
    ("E0202", "duplicate object"),
    ("E0203", "duplicate member"),
    ("E0204", "duplicate action"),
    ("E0205", "duplicate parameter"),
    ("E0206", "duplicate goal"),
    ("E0207", "member redefines an inherited member"),
    ("E0208", "duplicate relation"),
    # types
    ("E0301", "type mismatch: bool and reference"),
    ("E0302", "reference of the wrong type"),
    ("E0303", "None is not a bool"),
    ("E0304", "a group is not a value"),
    ("E0305", "a property is not a value"),
    ("E0306", "cannot index something that is not a group"),
    ("E0307", "a group must be indexed"),
    ("E0308", "cannot select a member of a property value"),
    ("E0309", "a type name is not a value"),
    ("E0310", "relation used wrongly"),
    ("E0311", "concrete index on a group of a parameter"),
    # statements
    ("E0401", "assignment to a sub-object or group"),
    ("E0402", "assignment in a condition"),
    ("E0403", "condition in an effect block"),
    ("E0404", "duplicate pre or post block"),
    ("E0405", "conflicting effects"),
    ("E0406", "effect value must be a constant or an object"),
    ("E0407", "initial value given twice"),
    ("E0408", "effect on a static property or relation"),
    ("E0409", "quantifier where it cannot be"),
    # groups
    ("E0501", "group index out of range"),
    ("E0502", "group size must be at least 1"),
    ("E0503", "too many objects"),
    # structure
    ("E0601", "recursive containment"),
    ("E0602", "inheritance cycle"),
    ("E0603", "unknown import"),
    ("E0604", "invalid parent type"),
    ("E0605", "bool is not an object type"),
    ("E0606", "import chain too deep"),
    ("E0607", "import of a file that is not ABPL"),
    ("E0608", "import outside the allowed folders"),
    # recipes
    ("E0701", "wrong number of step arguments"),
    ("E0702", "step argument of the wrong kind"),
    ("E0703", "invalid binding"),
    ("E0704", "step does not apply"),
    ("E0705", "recipe does not reach the goals"),
    # lowering
    ("E0801", "cannot lower"),
    # warnings
    ("W0001", "action can never apply"),
    ("W0002", "unused action"),
    ("W0003", "no goal"),
    # internal
    ("E9999", "internal compiler error"),
)
