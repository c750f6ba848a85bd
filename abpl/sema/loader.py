"""Loading a program with its imports: `import name;` from the standard library,
`import "file.abpl";` relative to the importing file. Each file is loaded once."""

from __future__ import annotations

from pathlib import Path

from abpl.diagnostics import DiagnosticSink, SourceFile
from abpl.syntax import ast
from abpl.syntax.grammar_file import stdlib_dir
from abpl.syntax.parser import parse_program


def load_program(
    source: SourceFile, sink: DiagnosticSink, base_dir: Path | None = None
) -> list[ast.Item] | None:
    """Parse `source` and everything it imports; items of imports come first.

    Returns None when the root file itself does not parse.
    """
    program = parse_program(source, sink)
    if program is None:
        return None
    seen: set[Path] = set()
    root = Path(source.name)
    if root.is_file():  # a file importing the file that imports it is not read twice
        seen.add(root.resolve())
    items: list[ast.Item] = []
    _expand(program, base_dir or Path.cwd(), sink, seen, items)
    return items


def _expand(
    program: ast.Program, base_dir: Path, sink: DiagnosticSink, seen: set[Path], out: list[ast.Item]
) -> None:
    for item in program.items:
        if not isinstance(item, ast.ImportDecl):
            out.append(item)
            continue
        path = _resolve(item, base_dir)
        if path is None or not path.is_file():
            where = "the standard library" if not item.is_file else str(base_dir)
            lib = _stdlib()
            available = ", ".join(sorted(p.stem for p in lib.glob("*.abpl"))) if lib else ""
            sink.report(
                "E0603",
                f"cannot find import `{item.target}` in {where}",
                item.span,
                help=(
                    f"standard library modules: {available}"
                    if available
                    else "the standard library is empty"
                )
                if not item.is_file
                else "a file import is relative to the importing file",
            )
            continue
        resolved = path.resolve()
        if resolved in seen:
            continue
        seen.add(resolved)
        try:
            text = resolved.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as err:
            sink.report("E0603", f"cannot read import `{item.target}`: {err}", item.span)
            continue
        imported = parse_program(SourceFile(str(path), text), sink)
        if imported is not None:
            _expand(imported, resolved.parent, sink, seen, out)


def _resolve(item: ast.ImportDecl, base_dir: Path) -> Path | None:
    if item.is_file:
        return base_dir / item.target
    lib = _stdlib()
    if lib is None or not item.target.isidentifier():
        return None
    return lib / f"{item.target}.abpl"


def _stdlib() -> Path | None:
    try:
        return stdlib_dir()
    except FileNotFoundError:  # e.g. a checkout before any module was added
        return None
