"""The ABPL language server (`abpl lsp`): diagnostics, hover, navigation, completion,
outline, formatting, rename and semantic tokens, from the compiler's own phases.

Needs the `lsp` extra (pygls). `abpl.lsp.index`, `.documents`, `.hover`, `.completion`,
`.navigation`, `.outline` do not import pygls; `.server` and `.convert` do.
"""
