"""The open documents and what the compiler says about each: diagnostics, model and index.

A change re-checks the document and what depends on it (the recipes whose blueprint it
is; on save, the programs that import it) and nothing else. The parse tables are the
process's one `default_parser`, loaded once.
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass, field
from pathlib import Path

from abpl.api import check_text
from abpl.diagnostics import Diagnostic, DiagnosticSink, SourceFile
from abpl.lsp.index import Index, build_index, index_recipe
from abpl.sema.model import Model
from abpl.syntax import ast
from abpl.syntax.parser import first_word, parse_program, parse_recipe

# `//! program: lack.abpl` (the conformance cases' front matter) or `// blueprint: lack.abpl`
# in a recipe names the program it is checked against, relative to the recipe
_BLUEPRINT = re.compile(r"^\s*//!?\s*(?:program|blueprint):\s*(\S+)\s*$", re.M)
_MAX_FOLDER_SCAN = 64  # a recipe looks at most this many files for its blueprint


@dataclass(frozen=True)
class Analysis:
    """What one check of one document found."""

    filename: str
    text: str
    kind: str  # "program" or "recipe"
    diagnostics: tuple[Diagnostic, ...]
    sources: dict[str, SourceFile]
    index: Index | None  # None when the document does not parse
    model: Model | None = None  # None when it has errors (or is a recipe)
    depends_on: frozenset[str] = frozenset()  # other files read: imports, the blueprint
    blueprint: str | None = None  # for a recipe: the program it was checked against
    program: ast.Program | ast.Recipe | None = field(default=None, repr=False)


def is_recipe(text: str, filename: str = "") -> bool:
    """A `.recipe` file, one that names its program, or one whose first word is `step`."""
    return (
        filename.endswith(".recipe")
        or first_word(text) == "step"
        or _BLUEPRINT.search(text) is not None
    )


def check_program(
    text: str, filename: str, base_dir: Path | None
) -> tuple[Model | None, DiagnosticSink]:
    """The one place the server calls the checker: imports confined to the program's folder
    and the standard library (E0608 on an import that leaves them; nothing outside is read)."""
    sink = DiagnosticSink()
    result = check_text(text, filename, base_dir, sink, confine_imports=True)
    return result.model, sink


def analyse_program(text: str, filename: str, base_dir: Path | None) -> Analysis:
    model, sink = check_program(text, filename, base_dir)
    # the index re-reads the sources the checker loaded (no second disk read, no second loader)
    items: list[ast.Item] = []
    root: ast.Program | None = None
    scratch = DiagnosticSink()
    for name, source in sink.sources.items():
        tree = parse_program(source, scratch)
        if tree is None:
            continue
        if name == filename:
            root = tree
        items.extend(i for i in tree.items)
    index = build_index(items, sink.sources) if root is not None else None
    return Analysis(
        filename,
        text,
        "program",
        tuple(sink.sorted()),
        dict(sink.sources),
        index,
        model,
        frozenset(n for n in sink.sources if n != filename),
        program=root,
    )


def analyse_recipe(text: str, filename: str, blueprint: Analysis | None) -> Analysis:
    sink = DiagnosticSink()
    source = SourceFile(filename, text)
    tree = parse_recipe(source, sink)
    index = None
    if tree is not None and blueprint is not None and blueprint.index is not None:
        index = index_recipe(tree, blueprint.index, source)
        if blueprint.model is not None:
            from abpl.lift.reading import check_recipe

            check_recipe(blueprint.model, text, filename, sink)
    sources = dict(sink.sources)
    if blueprint is not None:
        sources = {**blueprint.sources, **sources}
    return Analysis(
        filename,
        text,
        "recipe",
        tuple(d for d in sink.sorted() if d.span is None or d.span.file == filename),
        sources,
        index,
        None,
        frozenset({blueprint.filename}) if blueprint is not None else frozenset(),
        blueprint.filename if blueprint is not None else None,
        tree,
    )


@dataclass
class Documents:
    """The server's state: the text of each open document and its latest analysis."""

    texts: dict[str, str] = field(default_factory=dict)
    analyses: dict[str, Analysis] = field(default_factory=dict)
    last_index: dict[str, Index] = field(default_factory=dict)  # from the last text that parsed
    _disk: dict[str, tuple[float, Analysis]] = field(default_factory=dict)  # closed blueprints
    _order: dict[str, int] = field(default_factory=dict)
    _clock: itertools.count = field(default_factory=itertools.count)

    def update(self, filename: str, text: str) -> list[Analysis]:
        """Set a document's text; re-check it and what depends on it. Returns the analyses made."""
        self.texts[filename] = text
        self._order[filename] = next(self._clock)
        done = [self._analyse(filename)]
        if done[0].kind == "program":
            for other, a in list(self.analyses.items()):
                if a.kind == "recipe" and a.blueprint == filename:
                    done.append(self._analyse(other))
        return done

    def saved(self, filename: str) -> list[Analysis]:
        """A file was written: re-check the open programs that import it."""
        self._disk.pop(filename, None)
        return [
            self._analyse(name)
            for name, a in list(self.analyses.items())
            if name != filename and filename in a.depends_on
        ]

    def close(self, filename: str) -> None:
        for table in (self.texts, self.analyses, self.last_index, self._order):
            table.pop(filename, None)

    def get(self, filename: str) -> Analysis | None:
        return self.analyses.get(filename)

    def index_for(self, filename: str) -> Index | None:
        a = self.analyses.get(filename)
        return a.index if a is not None and a.index is not None else self.last_index.get(filename)

    def _analyse(self, filename: str) -> Analysis:
        text = self.texts[filename]
        if is_recipe(text, filename):
            analysis = analyse_recipe(text, filename, self._blueprint_for(filename, text))
        else:
            analysis = analyse_program(text, filename, _folder(filename))
        self.analyses[filename] = analysis
        if analysis.index is not None:
            self.last_index[filename] = analysis.index
        return analysis

    def _blueprint_for(self, filename: str, text: str) -> Analysis | None:
        """The program a recipe is checked against: a `//! program: FILE` (or `// blueprint:
        FILE`) line, else the latest open program in its folder, else the only program file in
        its folder."""
        folder = _folder(filename)
        named = _BLUEPRINT.search(text)
        if named and folder is not None:
            return self._program_at(str(folder / named.group(1)))
        open_programs = [
            name
            for name, a in self.analyses.items()
            if a.kind == "program" and _folder(name) == folder and name != filename
        ]
        if open_programs:
            return self.analyses[max(open_programs, key=lambda n: self._order.get(n, -1))]
        if folder is None or not folder.is_dir():
            return None
        candidates = []
        for path in itertools.islice(sorted(folder.glob("*.abpl")), _MAX_FOLDER_SCAN):
            if str(path) == filename or not path.is_file():
                continue
            try:
                head = path.read_text(encoding="utf-8-sig")
            except (OSError, UnicodeDecodeError):
                continue
            if not is_recipe(head, str(path)):
                candidates.append(str(path))
        return self._program_at(candidates[0]) if len(candidates) == 1 else None

    def _program_at(self, name: str) -> Analysis | None:
        if name in self.analyses and self.analyses[name].kind == "program":
            return self.analyses[name]
        path = Path(name)
        try:
            mtime = path.stat().st_mtime
            cached = self._disk.get(name)
            if cached is not None and cached[0] == mtime:
                return cached[1]
            text = path.read_text(encoding="utf-8-sig")
        except (OSError, UnicodeDecodeError):
            return None
        analysis = analyse_program(text, name, path.parent)
        self._disk[name] = (mtime, analysis)
        return analysis


def _folder(filename: str) -> Path | None:
    path = Path(filename)
    return path.parent if path.is_absolute() else None
