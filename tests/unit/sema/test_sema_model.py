"""The typed model of Listing 2, as `abpl.api` hands it to the later phases."""

from __future__ import annotations

import pytest
from reference_material import shared_file

from abpl.api import check_file, check_text
from abpl.sema.model import (
    BOOL,
    BoolConst,
    Const,
    Member,
    NoneConst,
    ObjValue,
    PropValue,
    Sub,
    TAssign,
    TCompare,
    Var,
    term_str,
)

LISTING2 = shared_file("paper", "listing2-lack-blueprint.abpl")


@pytest.fixture(scope="module")
def model():
    result = check_file(LISTING2)
    assert result.ok and result.diagnostics == []
    return result.model


def test_types_and_inline_type(model) -> None:
    assert set(model.types) == {"Object", "Robot", "AttachmentSpot", "TableTop", "Leg", "Robot.arm"}
    arm = model.types["Robot.arm"]
    assert arm.anonymous and arm.parent is model.object_type
    assert model.types["Leg"].is_subtype_of(model.object_type)
    holding = arm.member("holding")
    assert holding.value_type is model.object_type and not holding.is_bool
    assert model.types["TableTop"].member("upside_down").value_type == BOOL


def test_instance_paths(model) -> None:
    assert [i.path for i in model.all_instances()] == [
        "table_top",
        "table_top.hole[0]",
        "table_top.hole[1]",
        "table_top.hole[2]",
        "table_top.hole[3]",
        "leg[0]",
        "leg[0].hole",
        "leg[1]",
        "leg[1].hole",
        "leg[2]",
        "leg[2].hole",
        "leg[3]",
        "leg[3].hole",
        "robot[0]",
        "robot[0].arm",
        "robot[1]",
        "robot[1].arm",
    ]
    assert set(model.objects) == {"table_top"} and set(model.groups) == {"leg", "robot"}
    assert model.top_order == ["table_top", "leg", "robot"]
    leg2 = model.lookup("leg[2]")
    assert (leg2.group, leg2.index, leg2.parent) == ("leg", 2, None)
    hole = model.lookup("table_top.hole[3]")
    assert hole.parent is model.objects["table_top"] and (hole.group, hole.index) == ("hole", 3)
    assert model.lookup("leg[1].hole").parent is model.groups["leg"][1]
    assert model.lookup("leg[4]") is None


def test_group_infos(model) -> None:
    leg = model.group_infos["leg"]
    assert (leg.name, leg.owner, leg.type.name, leg.size) == ("leg", None, "Leg", 4)
    assert model.group_infos["robot"].size == 2


def test_initial_values(model) -> None:
    assert model.lookup("table_top").values == {"upside_down": True}
    assert model.lookup("robot[1].arm").values == {"holding": None}
    for i in range(4):
        assert model.lookup(f"table_top.hole[{i}]").values == {"attached_to": None}
        assert model.lookup(f"leg[{i}].hole").values == {"attached_to": None}
    assert model.lookup("leg[0]").values == {}


def test_instances_of_respects_subtyping(model) -> None:
    assert len(model.instances_of(model.types["AttachmentSpot"])) == 8
    assert len(model.instances_of(model.object_type)) == 17


def test_action_params(model) -> None:
    sig = {
        name: [(p.name, p.type.name, p.count) for p in a.params]
        for name, a in model.actions.items()
    }
    assert sig == {
        "pick_up_leg": [("robot", "Robot", None), ("leg", "Leg", None)],
        "attach_leg_to_top": [
            ("robot", "Robot", None),
            ("leg", "Leg", None),
            ("table_top", "TableTop", None),
        ],
        "flip_table": [("robot", "Robot", 2), ("leg", "Leg", 4), ("table_top", "TableTop", None)],
    }
    flip = model.actions["flip_table"]
    assert [v.name for v in flip.param("leg").vars()] == ["leg[0]", "leg[1]", "leg[2]", "leg[3]"]
    assert flip.param("nope") is None


def test_parameters_hide_top_level_groups(model) -> None:
    pick = model.actions["pick_up_leg"]
    first = pick.pre[0]
    assert isinstance(first, TCompare) and first.op == "=="
    assert first.left.term == Sub(Var("robot", None), "arm", None)
    assert isinstance(first.right, NoneConst)


def test_symbolic_member_terms(model) -> None:
    attach = model.actions["attach_leg_to_top"]
    hole0 = Member(Var("table_top", None), "hole", 0, None)
    assert attach.pre[1].left.term == hole0
    assert [term_str(e.target.term) for e in attach.post] == [
        "robot.arm",
        "table_top.hole[0]",
        "leg.hole",
    ]
    assert isinstance(attach.post[1].value, ObjValue)
    assert attach.post[1].value.term == Sub(Var("leg", None), "hole", None)
    assert attach.post[2].value.term == hole0  # the same member as in the precondition
    flip = model.actions["flip_table"]
    first = flip.pre[0]
    assert term_str(first.left.term) == "leg[2].hole"
    assert first.left.term.base == Var("leg[2]", None)  # a member of the group parameter
    assert first.right.term == Member(Var("table_top", None), "hole", 1, None)
    assert flip.pre[4].right == BoolConst(True)


def test_effects_typed(model) -> None:
    pick = model.actions["pick_up_leg"]
    (effect,) = pick.post
    assert isinstance(effect, TAssign) and isinstance(effect.target, PropValue)
    assert effect.target.prop.name == "holding" and effect.value.term == Var("leg", None)
    assert (effect.span.line, effect.span.column) == (28, 5)


def test_goal(model) -> None:
    goal = model.goals["assembly"]
    assert [(p.name, p.type.name, p.count) for p in goal.params] == [
        ("table_top", "TableTop", None)
    ]
    (cond,) = goal.conds
    assert cond.left.prop.name == "upside_down" and cond.right == BoolConst(False)


def test_constants_and_members_of_top_level_groups() -> None:
    result = check_text(
        "type L { property(bool) up; object foot {} }\ngroup leg(L)[3]{}\n"
        "object one(L){}\n"
        "action a() { pre { !leg[1].up; one.foot == one.foot; } "
        "post { leg[1].up = True; } }\n"
        "goal g() { leg[2].up; }\n"
    )
    assert result.ok, [d.message for d in result.diagnostics]
    action = result.model.actions["a"]
    member = action.pre[0].operand.left.term
    assert member == Member(None, "leg", 1, None) and member.size == 3
    assert term_str(member) == "leg[1]"
    const = action.pre[1].left.term
    assert isinstance(const, Const) and const.instance is result.model.lookup("one.foot")


def test_bare_bool_means_equals_true() -> None:
    result = check_text("type L { property(bool) up; }\nobject l(L){}\ngoal g() { l.up; !l.up; }\n")
    first, second = result.model.goals["g"].conds
    assert first.op == "==" and first.right == BoolConst(True)
    assert second.operand.right == BoolConst(True)


def test_check_result_without_model_on_errors() -> None:
    result = check_text("type A { property(B) x; }")
    assert result.model is None and not result.ok
    assert [d.code for d in result.diagnostics] == ["E0101"]
