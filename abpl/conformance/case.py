"""The conformance case format (documented in docs/conformance.md).

A case is an `.abpl` program or a `.recipe` file. Its front matter is the run of
`//! key: value` lines at the top:

    //! expect: ok | error            (required)
    //! description: one line saying what the case pins down
    //! optimal-length: 9             (a solve case; the optimal plan has 9 steps)
    //! unsolvable: true              (a solve case; proven unsolvable)
    //! snapshot: true                (compare the emitted PDDL with <case>.pddl/)
    //! program: _lib/lamps.abpl      (a recipe case: the program it is checked against)

Every expected diagnostic is marked on the line it must point at by a comment containing
`error[CODE]` or `warning[CODE]` (several markers may share a line). A diagnostic that has
no line of its own (W0003, no goal) points at line 1: mark it at the end of the first
front-matter line, `//! expect: ok // warning[W0003]`. Files in folders starting with `_`
are helpers (imports, programs of recipe cases), not cases.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

from abpl.diagnostics.codes import CODES

_FRONT = re.compile(r"^//!\s*([a-z-]+)\s*:\s*(.*?)\s*$")
_MARKER = re.compile(r"\b(error|warning)\[([EW]\d{4})\]")
_MARKER_COMMENT = re.compile(r"\s*//\s*(error|warning)\[[EW]\d{4}\].*$")
KNOWN_KEYS = frozenset(
    {"expect", "description", "optimal-length", "unsolvable", "snapshot", "program"}
)
SUFFIXES = (".abpl", ".recipe")
# The feature area of a front-end case is the family of the code its name starts with.
FAMILIES = {
    "E00": "syntax",
    "E01": "names",
    "E02": "duplicates",
    "E03": "types",
    "E04": "statements",
    "E05": "groups",
    "E06": "structure",
    "E07": "recipes",
    "E08": "lowering",
    "W00": "warnings",
}


class CaseError(ValueError):
    """A malformed case file: the message starts with `file:line:`."""


@dataclass(frozen=True)
class Case:
    path: Path
    root: Path  # the suite folder the case was found in; names are relative to it
    meta: dict[str, str] = field(hash=False)
    expected: frozenset[tuple[str, int]] = field(default_factory=frozenset)

    @property
    def name(self) -> str:
        return self.path.relative_to(self.root).as_posix()

    @property
    def stem(self) -> str:
        return self.name.rsplit(".", 1)[0]

    @property
    def expect(self) -> str:
        return self.meta["expect"]

    @property
    def description(self) -> str:
        return self.meta.get("description", "")

    @property
    def kind(self) -> str:
        """`recipe`, `solve` or `check` (the outcome the case states)."""
        if self.path.suffix == ".recipe":
            return "recipe"
        if self.optimal_length is not None or self.unsolvable:
            return "solve"
        return "check"

    @property
    def area(self) -> str:
        """The case's folder (`solve/symmetry`); in a flat folder (`frontend`), the folder
        and the first word of the file name, or for a name starting with a diagnostic code
        (`e0301_...`) that code's family (`frontend/types`)."""
        folder = self.path.parent.relative_to(self.root).as_posix()
        if folder.count("/") >= 1:
            return folder
        word = self.path.stem.split("_", 1)[0]
        if re.fullmatch(r"[ew]\d{4}", word):
            word = FAMILIES.get(word[:3].upper(), word)
        return f"{folder}/{word}" if folder != "." else word

    @property
    def optimal_length(self) -> int | None:
        value = self.meta.get("optimal-length")
        return int(value) if value is not None else None

    @property
    def unsolvable(self) -> bool:
        return self.meta.get("unsolvable", "false").lower() == "true"

    @property
    def snapshot(self) -> bool:
        return self.meta.get("snapshot", "false").lower() == "true"

    @property
    def snapshot_dir(self) -> Path:
        return self.path.with_suffix(".pddl")

    @property
    def program(self) -> Path | None:
        """The program a recipe case is checked against."""
        value = self.meta.get("program")
        return (self.path.parent / value).resolve() if value else None


def load_case(path: Path, root: Path) -> Case:
    """Read one case; raises CaseError for a malformed one."""
    text = path.read_text(encoding="utf-8-sig")
    meta: dict[str, str] = {}
    lines = text.splitlines()
    for n, line in enumerate(lines, start=1):
        match = _FRONT.match(line)
        if not match:
            break
        key, value = match.groups()
        # a marker may close a front-matter line: W0003 points at line 1, which is front matter
        value = _MARKER_COMMENT.sub("", value).strip()
        if key not in KNOWN_KEYS:
            raise CaseError(f"{path}:{n}: unknown front-matter key {key!r}")
        meta[key] = value
    case = Case(path, root, meta, frozenset(_markers(path, lines)))
    _validate(case)
    return case


def _markers(path: Path, lines: list[str]) -> set[tuple[str, int]]:
    out = set()
    for n, line in enumerate(lines, start=1):
        for severity, code in _MARKER.findall(_front_marker_part(line)):
            known = CODES.get(code)
            if known is None or known.severity.value != severity:
                raise CaseError(f"{path}:{n}: marker {severity}[{code}] names no such diagnostic")
            out.add((code, n))
    return out


def _validate(case: Case) -> None:
    where = f"{case.path}:1"
    if case.meta.get("expect") not in ("ok", "error"):
        raise CaseError(f"{where}: front matter needs `//! expect: ok` or `//! expect: error`")
    value = case.meta.get("optimal-length")
    if value is not None and not value.isdigit():
        raise CaseError(f"{where}: `optimal-length` must be a whole number, not {value!r}")
    if case.optimal_length is not None and case.unsolvable:
        raise CaseError(f"{where}: a case is either `optimal-length: N` or `unsolvable: true`")
    if case.kind == "solve" and case.expect != "ok":
        raise CaseError(f"{where}: a solve case must check clean (`expect: ok`)")
    if case.path.suffix == ".recipe":
        if case.program is None:
            raise CaseError(f"{where}: a recipe case needs `//! program: FILE.abpl`")
        if not case.program.is_file():
            raise CaseError(f"{where}: program {case.meta['program']} does not exist")
    elif "program" in case.meta:
        raise CaseError(f"{where}: only a `.recipe` case names a `program`")
    if case.expect == "error" and not any(
        CODES[c].severity.value == "error" for c, _ in case.expected
    ):
        raise CaseError(f"{where}: `expect: error` but no `error[CODE]` marker")
    if case.expect == "ok" and any(CODES[c].severity.value == "error" for c, _ in case.expected):
        raise CaseError(f"{where}: `expect: ok` but an `error[CODE]` marker")


def _front_marker_part(line: str) -> str:
    """The part of a line that may hold markers: on a `//!` line, only a trailing `// ...`."""
    if not line.startswith("//!"):
        return line
    match = _MARKER_COMMENT.search(line[3:])
    return match.group(0) if match else ""


def _is_case(path: Path, root: Path) -> bool:
    rel = path.relative_to(root).parts
    return path.suffix in SUFFIXES and not any(part.startswith("_") for part in rel[:-1])


def discover(root: Path) -> list[Case]:
    """Every case under `root` (a folder, or one case file), sorted by name."""
    root = root.resolve()
    if root.is_file():
        return [load_case(root, root.parent)]
    paths = sorted(p for p in root.rglob("*") if p.is_file() and _is_case(p, root))
    return [load_case(p, root) for p in paths]


def suite_dir() -> Path:
    """The suite shipped with the package (`conformance/` in a checkout)."""
    from abpl.syntax.grammar_file import data_dir

    return data_dir("conformance")


def all_cases(subdir: str | None = None) -> list[Case]:
    """The shipped cases, or those in one of its folders (`frontend`, `solve`, `recipes`);
    names stay relative to the suite folder."""
    root = suite_dir()
    cases = discover(root)
    if subdir is None:
        return cases
    return [c for c in cases if c.name.startswith(subdir.rstrip("/") + "/")]
