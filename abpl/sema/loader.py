"""Loading a program with its imports: `import name;` from the standard library,
`import "file.abpl";` relative to the importing file. Each file is loaded once.

Only files whose names end in `.abpl` are read, so that a diagnostic never shows a line of
some other file (`import "/proc/self/environ";`). With `confine_imports` (the default for
services such as the language server) a file import must also resolve, symbolic links
followed, inside the root program's folder or the standard library. Limits: see
docs/limits.md.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from abpl.diagnostics import DiagnosticSink, SourceFile, Span
from abpl.syntax import ast
from abpl.syntax.grammar_file import stdlib_dir
from abpl.syntax.parser import parse_program

MAX_SOURCE_CHARS = 1_048_576  # the program and all it imports, in characters (E0007)
MAX_IMPORT_DEPTH = 64  # files importing files importing ... (E0606)
ABPL_SUFFIX = ".abpl"


@dataclass
class _Load:
    """What one `load_program` call has seen so far."""

    sink: DiagnosticSink
    allowed: tuple[Path, ...] | None  # folders imports must stay in; None: anywhere
    seen: set[Path] = field(default_factory=set)
    chars: int = 0
    out: list[ast.Item] = field(default_factory=list)


def load_program(
    source: SourceFile,
    sink: DiagnosticSink,
    base_dir: Path | None = None,
    *,
    confine_imports: bool = False,
) -> list[ast.Item] | None:
    """Parse `source` and everything it imports; items of imports come first.

    Returns None when the root file itself does not parse (or is too large).
    `confine_imports` keeps file imports inside `base_dir` and the standard library.
    """
    base = base_dir or Path.cwd()
    if len(source.text) > MAX_SOURCE_CHARS:
        sink.add_source(SourceFile(source.name, ""))
        sink.report(
            "E0007",
            f"the program is {len(source.text):,} characters long; "
            f"the limit is {MAX_SOURCE_CHARS:,}",
            _file_start(source.name),
            help="split it into files that import one another (the limit counts them all)",
        )
        return None
    program = parse_program(source, sink)
    if program is None:
        return None
    allowed = None
    if confine_imports:
        lib = _stdlib()
        allowed = (base.resolve(),) + ((lib.resolve(),) if lib else ())
    load = _Load(sink, allowed, chars=len(source.text))
    root = Path(source.name)
    if root.is_file():  # a file importing the file that imports it is not read twice
        load.seen.add(root.resolve())
    _expand(program, base, load, depth=1)
    return load.out


def _expand(program: ast.Program, base_dir: Path, load: _Load, depth: int) -> None:
    sink = load.sink
    for item in program.items:
        if not isinstance(item, ast.ImportDecl):
            load.out.append(item)
            continue
        path = _resolve(item, base_dir)
        if path is None or not path.is_file():
            _not_found(item, base_dir, sink)
            continue
        if item.is_file and not item.target.endswith(ABPL_SUFFIX):
            sink.report(
                "E0607",
                f"`{item.target}` is not an ABPL file: its name does not end in "
                f"`{ABPL_SUFFIX}`, so it is not read",
                item.span,
                help="import only ABPL source files",
            )
            continue
        resolved = path.resolve()
        if load.allowed is not None and not any(
            resolved.is_relative_to(folder) for folder in load.allowed
        ):
            sink.report(
                "E0608",
                f"`{item.target}` is outside the folders imports may read",
                item.span,
                help="imports are confined to the program's folder and the standard "
                "library (`confine_imports`)",
            )
            continue
        if resolved in load.seen:
            continue
        load.seen.add(resolved)
        if depth >= MAX_IMPORT_DEPTH:
            sink.report(
                "E0606",
                f"imports are nested more than {MAX_IMPORT_DEPTH} files deep",
                item.span,
                help="import the files from one place instead of each from the one before",
            )
            continue
        try:
            size = resolved.stat().st_size
            if load.chars + size > MAX_SOURCE_CHARS:  # a byte is at most one character
                text = _read_bounded(resolved, MAX_SOURCE_CHARS - load.chars)
            else:
                text = resolved.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError) as err:
            why = f"not UTF-8 text ({err.reason})" if isinstance(err, UnicodeDecodeError) else err
            sink.report("E0603", f"cannot read import `{item.target}`: {why}", item.span)
            continue
        if text is None or load.chars + len(text) > MAX_SOURCE_CHARS:
            sink.report(
                "E0007",
                f"with `{item.target}` the program is more than {MAX_SOURCE_CHARS:,} "
                "characters long",
                item.span,
                help="the limit counts the program and every file it imports",
            )
            continue
        load.chars += len(text)
        imported = parse_program(SourceFile(str(path), text), sink)
        if imported is not None:
            _expand(imported, resolved.parent, load, depth + 1)


def _read_bounded(path: Path, limit: int) -> str | None:
    """The text of `path` if it has at most `limit` characters, else None; reads at most
    4 * limit + 1 bytes (a character is at most 4)."""
    with path.open("rb") as f:
        data = f.read(4 * limit + 1)
    if len(data) > 4 * limit:
        return None
    text = data.decode("utf-8-sig")
    return text if len(text) <= limit else None


def _not_found(item: ast.ImportDecl, base_dir: Path, sink: DiagnosticSink) -> None:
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


def _resolve(item: ast.ImportDecl, base_dir: Path) -> Path | None:
    if item.is_file:
        return base_dir / item.target
    lib = _stdlib()
    if lib is None or not item.target.isidentifier():
        return None
    return lib / f"{item.target}.abpl"


def _file_start(name: str) -> Span:
    return Span(name, 1, 1, 1, 1)


def _stdlib() -> Path | None:
    try:
        return stdlib_dir()
    except FileNotFoundError:  # e.g. a checkout before any module was added
        return None
