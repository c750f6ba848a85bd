"""Symmetry and counting bookkeeping is named after the members' type, not after a group
inside an object: classes of one type share one set of order predicates (a chain each), and
the domain text names no instance."""

from __future__ import annotations

from abpl.api import check_file
from abpl.conformance.case import suite_dir
from abpl.lower import LowerOptions, lower_model
from abpl.lower.pddl import write_pddl

CASES = suite_dir() / "solve"


def _lowered(path, options: LowerOptions = LowerOptions()):
    checked = check_file(path)
    assert checked.ok, [str(d) for d in checked.diagnostics]
    return lower_model(checked.model, checked.sink, options)


def test_two_classes_of_one_type_share_the_order_predicates() -> None:
    lowered = _lowered(CASES / "symmetry" / "sym_two_classes_same_type.abpl")
    order = sorted(p for p in lowered.task.predicates if p.startswith(("ready_", "succ_", "last_")))
    assert order == ["last_slot", "ready_slot", "succ_slot"]
    ready = sorted(a.args[0] for a in lowered.task.init if a.pred == "ready_slot")
    last = sorted(a.args[0] for a in lowered.task.init if a.pred == "last_slot")
    succ = {a.args for a in lowered.task.init if a.pred == "succ_slot"}
    assert ready == ["low_shelf_slot_0", "top_shelf_slot_0"]  # one chain a class
    assert last == ["low_shelf_slot_2", "top_shelf_slot_2"]
    assert len(succ) == 4 and ("top_shelf_slot_2", "low_shelf_slot_0") not in succ
    # each binding grounds one variant, as with one class: ready + successor, ready + last
    fills = sorted(s.name for s in lowered.task.schemas if s.source == "fill")
    assert fills == ["fill__l", "fill__r"]
    predicates = write_pddl(lowered).domain.split("(:predicates")[1].split("(:action")[0]
    assert "top_shelf" not in predicates and "low_shelf" not in predicates


def test_nested_groups_and_counting_are_named_after_types() -> None:
    lowered = _lowered(CASES / "domains" / "gripper_2.abpl")
    names = set(lowered.task.predicates)
    assert {"ready_gripper", "count_ball", "fits_ball"} <= names
    assert not any("robby" in n for n in names)  # the object the gripper group is inside


def test_symmetry_off_leaves_no_order_predicates() -> None:
    lowered = _lowered(
        CASES / "symmetry" / "sym_two_classes_same_type.abpl", LowerOptions(symmetry=False)
    )
    assert not any(p.startswith(("ready_", "succ_", "last_")) for p in lowered.task.predicates)
