"""ABPL's reserved words, in one place: the parser, the lexer for highlighting, the language
server and the blueprint generator all read them here (this module imports nothing)."""

from __future__ import annotations

KEYWORDS = (
    "action",
    "cost",
    "exists",
    "forall",
    "goal",
    "group",
    "import",
    "in",
    "init",
    "number",
    "object",
    "post",
    "pre",
    "property",
    "relation",
    "static",
    "step",
    "type",
    "where",
)
CONSTANTS = ("True", "False", "None")
# Keywords and constants cannot be names.
RESERVED = frozenset(KEYWORDS + CONSTANTS)
