"""A Pygments lexer for ABPL, registered under the `pygments.lexers` entry point as `abpl`.

It follows `grammar/abpl.lark`: the same keywords, literals and comments. It is
deliberately lenient (no Error tokens for `step`/`where` in a program), as highlighters are.
"""

from __future__ import annotations

from pygments.lexer import RegexLexer, bygroups, words
from pygments.token import Comment, Keyword, Name, Number, Operator, Punctuation, String, Text

from abpl.keywords import KEYWORDS

__all__ = ["ABPLLexer"]

DECLARATIONS = ("type", "object", "group", "action", "goal", "relation", "init")


class ABPLLexer(RegexLexer):
    """ABPL blueprints (Listing 2 of the IkeaBot paper) and recipes (Listing 3)."""

    name = "ABPL"
    aliases = ["abpl"]
    filenames = ["*.abpl"]
    mimetypes = ["text/x-abpl"]

    tokens = {
        "root": [
            (r"\s+", Text.Whitespace),
            (r"//[^\r\n]*", Comment.Single),
            (r"/\*", Comment.Multiline, "comment"),
            (r'"[^"\n]*"', String),
            # the name a declaration introduces
            (
                r"(type)(\s+)([A-Za-z_]\w*(?:-\w+)*)",
                bygroups(Keyword.Declaration, Text.Whitespace, Name.Class),
            ),
            (
                r"(action|goal|relation)(\s+)([A-Za-z_]\w*(?:-\w+)*)",
                bygroups(Keyword.Declaration, Text.Whitespace, Name.Function),
            ),
            (
                r"(step)(\s+)([A-Za-z_]\w*(?:-\w+)*)",
                bygroups(Keyword, Text.Whitespace, Name.Function),
            ),
            (words(DECLARATIONS, suffix=r"\b"), Keyword.Declaration),
            (words(("import",), suffix=r"\b"), Keyword.Namespace),
            (words(KEYWORDS, suffix=r"\b"), Keyword),
            (words(("True", "False", "None"), suffix=r"\b"), Keyword.Constant),
            (words(("bool", "Object"), suffix=r"\b"), Name.Builtin),
            (r"[A-Za-z_]\w*(?:-\w+)*", Name),
            (r"[0-9]+", Number.Integer),
            (r"==|!=|&&|\|\||[!=]", Operator),
            (r"[{}()\[\];,.:#]", Punctuation),
        ],
        "comment": [
            (r"[^*]+", Comment.Multiline),
            (r"\*/", Comment.Multiline, "#pop"),
            (r"\*", Comment.Multiline),
        ],
    }
