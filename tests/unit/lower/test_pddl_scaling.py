"""The PDDL writer and the symmetry encoding stay linear in the group size (issue 14, item 3)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

import pytest

from abpl.api import check_text
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import write_pddl

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "bench"))
from one_group import one_group  # noqa: E402


def _lowered(n: int):
    checked = check_text(one_group(n))
    assert checked.ok, checked.diagnostics
    # the symmetry encoding is what grows with n: the balls are not counted here
    return lower_model(checked.model, checked.sink, LowerOptions(counting=False))


def _facts(init: str) -> list[str]:
    return [f for f in re.findall(r"\([^()]*\)", init) if f != "(total-cost)"]


def test_the_writer_never_grounds_every_fluent(monkeypatch):
    """UP's `initial_values` grounds each fluent over all object tuples (n**2 for the
    successor relation); the writer must use the explicit facts only."""
    from unified_planning.model.mixins.initial_state import InitialStateMixin

    def refuse(self):
        raise AssertionError("initial_values grounds every fluent")

    monkeypatch.setattr(InitialStateMixin, "initial_values", property(refuse))
    lowered = _lowered(2000)
    assert any("symmetry broken" in n for n in lowered.notes)
    text = write_pddl(lowered)
    init = text.problem.split("(:init", 1)[1].split("(:goal", 1)[0]
    facts = re.findall(r"\(([a-z_0-9]+)[ )]", init)
    succ = [f for f in facts if f.startswith("succ_")]
    assert len(succ) == 1999  # one successor fact per consecutive pair, not n**2
    assert len(set(_facts(init))) == len(lowered.task.init)


@pytest.mark.parametrize("n", [3, 40])
def test_closed_world_output_matches_the_task(n):
    lowered = _lowered(n)
    text = write_pddl(lowered)
    init = text.problem.split("(:init", 1)[1].split("(:goal", 1)[0]
    assert len(_facts(init)) == len(lowered.task.init)


def test_duplicate_object_names_still_reach_up():
    """The linear object insertion falls back to UP's own checks on a clash."""
    from unified_planning.exceptions import UPProblemDefinitionError
    from unified_planning.model import Object, Problem
    from unified_planning.shortcuts import UserType

    from abpl.lower.to_up import _add_objects

    t = UserType("thing")
    problem = Problem("p")
    with pytest.raises(UPProblemDefinitionError):
        _add_objects(problem, [Object("a", t), Object("a", t)])
