"""The one PDDL writer (`abpl.solve.pddl_text`): what `abpl compile` writes is what
`abpl solve` hands to Fast Downward, and it reads as a planning expert would write it.
Every conformance case's output is read by Fast Downward, UP, `pddl` and pyperplan in
tests/conformance/test_pddl_readers.py; here: names, the forms of edge cases, and that
UP, `pddl` and Fast Downward (an optimal configuration) accept them."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from abpl.api import check_file, check_text
from abpl.conformance.case import suite_dir
from abpl.conformance.readers import read_with_up
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import save_pddl, write_pddl
from abpl.solve.pddl_text import task_pddl

pddl = pytest.importorskip("pddl")

BLOCKS = suite_dir() / "solve" / "domains" / "blocks_sussman.abpl"

HAND = """
type Hand { property(Object) holding = None; }
type Block {}
object hand(Hand) {}
group block(Block)[2] {}
action take(b(Block)) {
  pre { hand.holding == None; }
  post { hand.holding = b; }
}
"""


def _lowered(text: str, name: str = "t.abpl"):
    checked = check_text(text, name)
    assert checked.model is not None, checked.sink.sorted()
    return lower_model(checked.model, checked.sink, LowerOptions(symmetry=False, counting=False))


def _read_all(text, folder: Path) -> None:
    """`pddl`, UP and Fast Downward's translator read the files without complaint."""
    save_pddl(text, folder)
    pddl.parse_domain(folder / "domain.pddl")
    pddl.parse_problem(folder / "problem.pddl")
    read_with_up(folder)


def test_names_as_written(tmp_path: Path) -> None:
    lowered = _lowered(HAND, "hands.abpl")
    text = write_pddl(lowered, "hands", "hands-1")
    assert "(define (domain hands)" in text.domain
    assert "(define (problem hands-1)" in text.problem and "(:domain hands)" in text.problem
    # the object `hand` and the type `Hand` keep their name: PDDL keeps types apart
    assert re.search(r"\(:constants\s+hand - hand\s+\)", text.domain), text.domain
    assert "object_" not in text.domain + text.problem
    assert re.search(r"block hand - object", text.domain)
    # predicate parameters are named after their types, action parameters as in ABPL
    assert "(holding ?hand - hand ?obj)" in text.domain
    assert ":parameters (?b - block" in text.domain
    assert "block_0 block_1 - block" in text.problem
    assert text.names["block_0"] == "block[0]" and text.names["hand"] == "hand"
    _read_all(text, tmp_path)


def test_empty_goal_is_one_static_fact_fd_optimal_accepts(tmp_path: Path) -> None:
    lowered = _lowered(HAND)
    assert lowered.task.goal == []
    text = write_pddl(lowered)
    assert "(:goal (and ))" not in text.problem
    _read_all(text, tmp_path)
    from abpl.pipeline import solve_text

    sol = solve_text(HAND, "t.abpl", optimal=True)  # Fast Downward's astar(lmcut())
    assert sol.status == "solved-optimally" and sol.steps == [], sol.detail


def test_action_less_domain_gets_an_action_that_never_applies(tmp_path: Path) -> None:
    lowered = _lowered(
        "type Box { property(bool) open = False; }\nobject box(Box) {}\n"
        "goal g() { box.open == True; }\n"
    )
    assert lowered.task.schemas == []
    text = write_pddl(lowered)
    assert text.domain.count("(:action ") == 1 and "abpl_never" in text.domain
    assert "abpl_never" not in text.problem.split("(:init", 1)[1]
    _read_all(text, tmp_path)


def test_solve_and_compile_write_the_same_text() -> None:
    checked = check_file(BLOCKS)
    lowered = lower_model(checked.model, checked.sink)
    ours = task_pddl(lowered.task, "d", "p")
    written = write_pddl(lowered, "d", "p")
    assert (ours.domain, ours.problem) == (written.domain, written.problem)


def test_output_is_deterministic() -> None:
    checked = check_file(BLOCKS)
    first = task_pddl(lower_model(checked.model, checked.sink).task)
    again = task_pddl(lower_model(checked.model, checked.sink).task)
    assert first == again
