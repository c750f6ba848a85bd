"""Which cases cover which language feature (`abpl conformance --coverage`).

Features come from the language's own definitions, not from a hand-kept list: every
production of grammar/abpl.lark (recorded while the LALR parser reduces each case), every
code of abpl/diagnostics/codes.py (the cases' markers), group and symmetry features of the
checked models of the solve cases, recipe features, and every module, type and action of
the standard library. Nothing here plans, so the table is quick to compute.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass
from pathlib import Path

from abpl.conformance.case import Case

# Codes a conformance case cannot provoke, with the reason the table shows.
EXEMPT = {
    "E9999": "an internal error: no valid or invalid input provokes it on purpose",
    "E0801": "an implementation limit of our lowering (disjuncts per action), not semantics",
    "E0007": "a resource limit (a program over 1 MiB): tests/unit/sema/test_sema_limits.py",
    "E0606": "a resource limit (an import chain 65 files deep): tests/unit/sema/test_sema_limits.py",
    "E0608": "an option, not a program (confine_imports): tests/unit/sema/test_sema_limits.py",
}
SHOWN = 3  # case names listed per feature


@dataclass(frozen=True)
class Row:
    group: str  # grammar / diagnostics / groups and symmetry / recipes / stdlib
    feature: str
    cases: tuple[str, ...]
    exempt: str = ""

    @property
    def covered(self) -> bool:
        return bool(self.cases) or bool(self.exempt)


@dataclass(frozen=True)
class Coverage:
    rows: tuple[Row, ...]

    @property
    def uncovered(self) -> list[Row]:
        return [r for r in self.rows if not r.covered]

    @property
    def complete(self) -> bool:
        return not self.uncovered


def compute(cases: Iterable[Case]) -> Coverage:
    cases = sorted(cases, key=lambda c: c.name)
    facts = [_Facts.of(c) for c in cases]
    rows: list[Row] = []
    rows += _grammar_rows(cases)
    rows += _code_rows(cases)
    rows += _feature_rows("groups and symmetry", _GROUP_FEATURES, facts)
    rows += _feature_rows("recipes", _RECIPE_FEATURES, facts)
    rows += _stdlib_rows(facts)
    return Coverage(tuple(rows))


# ---- grammar productions ----


class _ProductionRecorder:
    """A second LALR parser over grammar/abpl.lark whose reduction callbacks record the
    rule they reduce; lark objects stay inside this class."""

    def __init__(self) -> None:
        from lark import Lark

        from abpl.syntax.grammar_file import grammar_path

        self._lark = Lark(
            grammar_path().read_text(encoding="utf-8"),
            parser="lalr",
            start=["program", "recipe"],
            maybe_placeholders=True,
        )
        self._seen: set = set()
        callbacks = self._lark.parser.parser.parser.callbacks
        for rule, callback in list(callbacks.items()):
            callbacks[rule] = self._recording(rule, callback)
        self.rules = [r for r in self._lark.rules if not r.origin.name.startswith("_")]
        self._helpers = {
            r.origin.name: r for r in self._lark.rules if r.origin.name.startswith("_")
        }
        self._literals = {
            t.name: t.pattern.value for t in self._lark.terminals if t.pattern.type == "str"
        }

    def _recording(self, rule, callback) -> Callable:
        def record(children):
            self._seen.add(rule)
            return callback(children)

        return record

    def used(self, text: str, start: str) -> set:
        from lark.exceptions import LarkError

        self._seen = set()
        try:
            self._lark.parse(text, start=start)
        except LarkError:
            return set()
        return set(self._seen)

    def describe(self, rule) -> str:
        head = rule.origin.name + (f" -> {rule.alias}" if rule.alias else "")
        body = " ".join(self._symbol(s.name) for s in rule.expansion)
        return f"{head}: {body}" if body else f"{head}: (empty)"

    def _symbol(self, name: str) -> str:
        if name in self._literals:
            return f'"{self._literals[name]}"'
        if name.startswith("__"):  # a repetition helper: `x*` non-empty, shown as `(x)+`
            base = min(
                (r for r in self._lark.rules if r.origin.name == name),
                key=lambda r: len(r.expansion),
            )
            inner = " ".join(self._symbol(s.name) for s in base.expansion)
            return f"{inner}+" if len(base.expansion) == 1 else f"({inner})+"
        return name


def _parses_cleanly(case: Case) -> bool:
    """Cases with a syntax error (E00xx) cover no production: our parser rejects them."""
    return not any(code.startswith("E00") for code, _ in case.expected)


def _grammar_rows(cases: list[Case]) -> list[Row]:
    recorder = _ProductionRecorder()
    by_rule: dict = {r: [] for r in recorder.rules}
    for case in cases:
        if not _parses_cleanly(case):
            continue
        start = "recipe" if case.kind == "recipe" else "program"
        text = case.path.read_text(encoding="utf-8-sig")
        for rule in recorder.used(text, start):
            if rule in by_rule:
                by_rule[rule].append(case.name)
    rows: dict[str, list[str]] = {}
    for rule, names in by_rule.items():  # optional parts give rules that read the same
        rows.setdefault(recorder.describe(rule), []).extend(names)
    return [Row("grammar", f, tuple(sorted(set(ns)))) for f, ns in rows.items()]


# ---- diagnostic codes ----


def _code_rows(cases: list[Case]) -> list[Row]:
    from abpl.diagnostics.codes import CODES

    rows = []
    for code, info in CODES.items():
        names = tuple(c.name for c in cases if any(k == code for k, _ in c.expected))
        rows.append(
            Row("diagnostics", f"{code} {info.title}", names, "" if names else EXEMPT.get(code, ""))
        )
    return rows


# ---- facts about a case's checked program ----


@dataclass(frozen=True)
class _Facts:
    case: Case
    model: object  # the checked model of the case's program, or None
    imports: frozenset[str]  # stdlib modules the case's program imports
    steps: tuple  # (action, bindings) of a recipe case's steps

    @staticmethod
    def of(case: Case) -> _Facts:
        from abpl.api import check_file

        program = case.program if case.kind == "recipe" else case.path
        checked = check_file(program) if case.expect == "ok" or case.kind == "recipe" else None
        model = checked.model if checked is not None else None
        steps: tuple = ()
        if case.kind == "recipe" and model is not None:
            from abpl.diagnostics import DiagnosticSink
            from abpl.lift.reading import read_recipe

            text = case.path.read_text(encoding="utf-8-sig")
            steps = tuple(read_recipe(text, str(case.path), DiagnosticSink()) or ())
        return _Facts(case, model, frozenset(_stdlib_imports(program)), steps)


def _stdlib_imports(program: Path) -> set[str]:
    from abpl.api import parse
    from abpl.syntax import ast

    tree, _ = parse(program.read_text(encoding="utf-8-sig"), str(program))
    if tree is None:
        return set()
    return {i.target for i in tree.items if isinstance(i, ast.ImportDecl) and not i.is_file}


def _groups_in_objects(model) -> bool:
    return any(inst.groups for inst in model.all_instances())


def _group_params(infos) -> bool:
    return any(p.count is not None for info in infos for p in info.params)


def _classes(model):
    from abpl.lower.symmetry import interchangeable_classes

    return interchangeable_classes(model)


def _partly_interchangeable(model) -> bool:
    """A group of several members where some member belongs to no class (it is
    referenced from outside, or its values single it out)."""
    in_class = {id(m) for cls in _classes(model) for m in cls.members}
    groups = list(model.groups.values()) + [
        ms for inst in model.all_instances() for ms in inst.groups.values()
    ]
    return any(len(ms) > 1 and any(id(m) not in in_class for m in ms) for ms in groups)


def _two_classes_in_one_group(model) -> bool:
    names = [cls.group for cls in _classes(model)]
    return len(names) != len(set(names))


def _solve(f: _Facts) -> bool:
    return f.case.kind == "solve" and f.model is not None


_GROUP_FEATURES: dict[str, Callable[[_Facts], bool]] = {
    "a top-level group": lambda f: _solve(f) and bool(f.model.groups),
    "a group member of a type": lambda f: _solve(f) and _groups_in_objects(f.model),
    "a group parameter of an action (team action)": lambda f: (
        _solve(f) and _group_params(f.model.actions.values())
    ),
    "a group parameter of a goal": lambda f: _solve(f) and _group_params(f.model.goals.values()),
    "symmetry: interchangeable members of a top-level group": lambda f: (
        _solve(f) and any("." not in c.group for c in _classes(f.model))
    ),
    "symmetry: interchangeable members of an object's group": lambda f: (
        _solve(f) and any("." in c.group for c in _classes(f.model))
    ),
    "symmetry: members kept apart (referenced, or singled out by values)": lambda f: (
        _solve(f) and _partly_interchangeable(f.model)
    ),
    "symmetry: one group split into several classes": lambda f: (
        _solve(f) and _two_classes_in_one_group(f.model)
    ),
    "symmetry: optimal length kept (solved with symmetry breaking)": lambda f: (
        _solve(f) and f.case.optimal_length is not None and bool(_classes(f.model))
    ),
    "symmetry: unsolvability kept (proven with symmetry breaking)": lambda f: (
        _solve(f) and f.case.unsolvable and bool(_classes(f.model))
    ),
}


def _binds(f: _Facts, member_of_param: bool) -> bool:
    """A `where` binding of a group parameter's member (`p[0] = ...`), or of a symbolic
    member the body names (`peg[0] = ...`, `table_top.hole[0] = ...`)."""
    for step in f.steps:
        action = f.model.actions.get(step.action) if f.model else None
        if action is None:
            continue
        team = {p.name for p in action.params if p.count is not None}
        for symbol, _ in step.bindings:
            root = symbol.split("[", 1)[0].split(".", 1)[0]
            if (root in team) == member_of_param:
                return True
    return False


_RECIPE_FEATURES: dict[str, Callable[[_Facts], bool]] = {
    "an accepted recipe replays to the goals": lambda f: (
        f.case.kind == "recipe" and f.case.expect == "ok"
    ),
    "a rejected recipe is reported on the failing step": lambda f: (
        f.case.kind == "recipe" and f.case.expect == "error"
    ),
    "`where` binds a member of a group parameter": lambda f: _binds(f, True),
    "`where` binds a symbolic member named in the body": lambda f: _binds(f, False),
    "a planner's optimal recipe replays (solve cases)": lambda f: (
        f.case.kind == "solve" and f.case.optimal_length is not None
    ),
}


def _feature_rows(group: str, features: dict, facts: list[_Facts]) -> list[Row]:
    return [
        Row(group, name, tuple(f.case.name for f in facts if test(f)))
        for name, test in features.items()
    ]


# ---- the standard library ----


def _stdlib_rows(facts: list[_Facts]) -> list[Row]:
    from abpl.api import parse
    from abpl.syntax import ast
    from abpl.syntax.grammar_file import stdlib_dir

    rows = []
    for module in sorted(stdlib_dir().glob("*.abpl")):
        name = module.stem
        users = [f for f in facts if name in f.imports]
        rows.append(Row("stdlib", f"import {name}", tuple(f.case.name for f in users)))
        tree, _ = parse(module.read_text(encoding="utf-8"), str(module))
        for item in tree.items if tree is not None else ():
            if isinstance(item, ast.TypeDecl):
                covering = [f for f in users if f.model is not None and _instantiated(f, item.name)]
                rows.append(
                    Row("stdlib", f"{name}: type {item.name}", tuple(f.case.name for f in covering))
                )
            elif isinstance(item, ast.ActionDecl):
                covering = [f for f in users if any(s.action == item.name for s in f.steps)]
                rows.append(
                    Row(
                        "stdlib",
                        f"{name}: action {item.name} (in a recipe)",
                        tuple(f.case.name for f in covering),
                    )
                )
    return rows


def _instantiated(f: _Facts, type_name: str) -> bool:
    """Some object of the program has the type or a subtype of it."""
    wanted = f.model.types.get(type_name)
    return wanted is not None and any(
        inst.type.is_subtype_of(wanted) for inst in f.model.all_instances()
    )


# ---- rendering ----

GROUPS = ("grammar", "diagnostics", "groups and symmetry", "recipes", "stdlib")
HEADINGS = {
    "grammar": "Grammar productions (grammar/abpl.lark)",
    "diagnostics": "Diagnostic codes (abpl/diagnostics/codes.py)",
    "groups and symmetry": "Groups and symmetry (solve cases)",
    "recipes": "Recipes",
    "stdlib": "The standard library (stdlib/)",
}


def markdown(table: Coverage) -> str:
    """The coverage table as docs/conformance.md shows it."""
    covered = sum(1 for r in table.rows if r.cases)
    exempt = sum(1 for r in table.rows if r.exempt)
    lines = [
        f"{len(table.rows)} features: {covered} covered by cases, {exempt} exempt, "
        f"{len(table.uncovered)} uncovered.",
        "",
    ]
    for group in GROUPS:
        rows = [r for r in table.rows if r.group == group]
        lines += [f"#### {HEADINGS[group]}", "", "| feature | cases |", "|---|---|"]
        for r in rows:
            lines.append(f"| {_cell(r.feature, code=True)} | {_cases_cell(r)} |")
        lines.append("")
    return "\n".join(lines)


def _cases_cell(row: Row) -> str:
    if not row.cases:
        return f"exempt: {row.exempt}" if row.exempt else "**UNCOVERED**"
    shown = ", ".join(row.cases[:SHOWN])
    more = len(row.cases) - SHOWN
    return f"{len(row.cases)}: {shown}" + (f", +{more} more" if more > 0 else "")


def _cell(text: str, code: bool = False) -> str:
    text = text.replace("|", "\\|")
    return f"`{text}`" if code else text
