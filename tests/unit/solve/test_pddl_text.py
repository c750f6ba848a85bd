"""The PDDL the default solve path writes from the IR is the task `abpl compile` writes
through unified-planning's PDDLWriter: both read by the independent `pddl` parser and
compared part by part, for every solve conformance case in every lowering mode."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from abpl.api import check_file
from abpl.conformance.case import suite_dir
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import write_pddl
from abpl.solve.pddl_text import task_pddl

pddl = pytest.importorskip("pddl")

ROOT = Path(__file__).resolve().parents[3]
CASES = sorted((suite_dir() / "solve").rglob("*.abpl"))
MODES = {
    "symmetry": LowerOptions(),
    "no-symmetry": LowerOptions(symmetry=False),
    "strips": LowerOptions(positive=True),
}


def _conjuncts(formula) -> frozenset[str]:
    if formula is None:
        return frozenset()
    operands = getattr(formula, "operands", None)
    if operands is not None and type(formula).__name__ == "And":
        return frozenset(s for op in operands for s in _conjuncts(op))
    return frozenset({str(formula)})


def _shape(domain_text: str, problem_text: str, tmp: Path) -> dict:
    (tmp / "d.pddl").write_text(domain_text, encoding="utf-8")
    (tmp / "p.pddl").write_text(problem_text, encoding="utf-8")
    domain = pddl.parse_domain(tmp / "d.pddl")
    problem = pddl.parse_problem(tmp / "p.pddl")
    objects = {(c.name, tuple(sorted(c.type_tags))) for c in domain.constants}
    objects |= {(o.name, tuple(sorted(o.type_tags))) for o in problem.objects}
    return {
        "actions": {a.name: _action(a) for a in domain.actions},
        "predicates": {p.name: len(p.terms) for p in domain.predicates},
        "objects": objects,
        "init": {str(f) for f in problem.init},
        "goal": _conjuncts(problem.goal),
    }


def _action(action) -> tuple:
    """Parameters by position (PDDLWriter renames a parameter whose name another kind of
    name uses, e.g. `?next` to `?next_0`), precondition and effect as sets of literals."""
    rename = {str(v): f"?p{i}" for i, v in enumerate(action.parameters)}

    def positional(texts: frozenset[str]) -> frozenset[str]:
        return frozenset(
            re.sub(r"\?[\w-]+", lambda m: rename.get(m.group(0), m.group(0)), t) for t in texts
        )

    return (
        tuple(tuple(sorted(v.type_tags)) for v in action.parameters),
        positional(_conjuncts(action.precondition)),
        positional(_conjuncts(action.effect)),
    )


@pytest.mark.parametrize("mode", list(MODES))
@pytest.mark.parametrize("case", CASES, ids=[c.stem for c in CASES])
def test_same_task_as_the_pddl_writer(case: Path, mode: str, tmp_path: Path) -> None:
    checked = check_file(case)
    lowered = lower_model(checked.model, checked.sink, MODES[mode])
    assert lowered is not None
    theirs, _ = write_pddl(lowered)
    ours = task_pddl(lowered.task)
    (tmp_path / "ours").mkdir()
    (tmp_path / "theirs").mkdir()
    got = _shape(ours.domain, ours.problem, tmp_path / "ours")
    want = _shape(theirs.domain, theirs.problem, tmp_path / "theirs")
    for part in want:
        assert got[part] == want[part], part


def test_output_is_deterministic() -> None:
    checked = check_file(CASES[0])
    first = task_pddl(lower_model(checked.model, checked.sink).task)
    again = task_pddl(lower_model(checked.model, checked.sink).task)
    assert first == again
