"""`abpl explain CODE`: the long explanation of a diagnostic code, as in docs/diagnostics.md."""

from __future__ import annotations

import sys

from abpl.cli.common import EXIT_ERRORS, EXIT_OK, EXIT_USAGE


def register(sub) -> None:
    explain = sub.add_parser("explain", help="explain a diagnostic code, e.g. E0102")
    explain.add_argument("code", metavar="CODE", help="a diagnostic code such as E0102 or W0002")
    explain.set_defaults(handler=cmd_explain)


def cmd_explain(args) -> int:
    from abpl.diagnostics.codes import CODES
    from abpl.diagnostics.explain import CODE_PATTERN, explanation

    code = args.code.strip().upper()
    if not CODE_PATTERN.fullmatch(code):
        print(
            f"error: `{args.code}` is not a diagnostic code (they look like E0102 or W0002)",
            file=sys.stderr,
        )
        return EXIT_USAGE
    text = explanation(code)
    if code not in CODES or text is None:
        print(f"error: no diagnostic has the code {code}", file=sys.stderr)
        print("  = note: docs/diagnostics.md lists every code", file=sys.stderr)
        return EXIT_ERRORS
    info = CODES[code]
    print(f"{info.severity.value}[{code}]: {info.title}\n")
    print(text)
    return EXIT_OK
