"""The semantic analysis entry point: AST items in, checked `Model` plus diagnostics out."""

from __future__ import annotations

from abpl.diagnostics import DiagnosticSink, Label, Span
from abpl.sema.bodies import BodyChecker
from abpl.sema.instances import Instantiator, check_init_blocks
from abpl.sema.lints import lint
from abpl.sema.model import GroupInfo, Model
from abpl.sema.relations import InitBlocks, declare_numbers, declare_relations, member_relations
from abpl.sema.types import TypeTable
from abpl.syntax import ast


def check_items(items: list[ast.Item], sink: DiagnosticSink, root_file: str) -> Model | None:
    """Check a program (imports already expanded). Returns None when there are errors.

    `root_file` names the file checked, for diagnostics about the program as a whole.
    """
    table = TypeTable(sink)
    table.declare([i for i in items if isinstance(i, ast.TypeDecl)])
    table.link_parents()
    table.fill_members()

    top_decls = [i for i in items if isinstance(i, (ast.ObjectDecl, ast.GroupDecl))]
    # a top-level inline type cannot be named, so it cannot close a containment cycle
    recursive = table.check_containment()
    inst = Instantiator(table, sink, recursive)
    inst.declare(top_decls)
    check_init_blocks(items, sink)
    inst.assign_values()
    relations = declare_relations(items, table, sink)
    numbers = declare_numbers(items, table, sink, relations)
    init_blocks = InitBlocks(inst, relations, sink, numbers)
    init_blocks.apply(items)

    bodies = BodyChecker(table, inst, sink)
    bodies.relations = relations
    bodies.numbers = numbers
    actions, goals = {}, {}
    first: dict[str, ast.Node] = {}
    for item in items:
        if not isinstance(item, (ast.ActionDecl, ast.GoalDecl)):
            continue
        is_action = isinstance(item, ast.ActionDecl)
        key = ("action " if is_action else "goal ") + item.name
        if key in first:
            code = "E0204" if is_action else "E0206"
            sink.report(
                code,
                f"{key.split()[0]} `{item.name}` is defined twice",
                item.span,
                labels=(Label(first[key].span, "first defined here"),),
            )
            continue
        first[key] = item
        info = bodies.action(item) if is_action else bodies.goal(item)
        if info is not None:
            (actions if is_action else goals)[item.name] = info

    if sink.has_errors:
        return None
    model = Model(
        types={**table.types, **_anonymous_types(table)},
        object_type=table.object_type,
        objects={
            n: t.instances[0] for n, t in inst.top.items() if isinstance(t.decl, ast.ObjectDecl)
        },
        groups={n: t.instances for n, t in inst.top.items() if isinstance(t.decl, ast.GroupDecl)},
        group_infos={
            n: GroupInfo(n, None, t.type, len(t.instances), t.decl.span, t.decl.inits)
            for n, t in inst.top.items()
            if isinstance(t.decl, ast.GroupDecl)
        },
        actions=actions,
        goals=goals,
        top_order=list(inst.top),
        by_path=dict(inst.by_path),
        relations={**relations, **member_relations(table)},
        facts=init_blocks.facts,
        numbers=numbers,
        number_values=init_blocks.number_values,
        distinguished=frozenset(init_blocks.distinguished | _with_owners(inst, bodies.named)),
    )
    lint(model, sink, Span(root_file, 1, 1, 1, 2))
    return model


def _anonymous_types(table: TypeTable) -> dict:
    """Inline object types by a key no named type has: `object T {}` beside `type T {}`
    must not hide the named type (its instances would have no type in the model)."""
    out = {}
    for anon, _ in table.anonymous:
        key = anon.name
        while key in table.types or key in out:
            key += "'"
        out[key] = anon
    return out


def _with_owners(inst: Instantiator, paths: set[str]) -> set[str]:
    """The paths and those of the group members that contain them."""
    out: set[str] = set()
    for path in paths:
        node = inst.by_path.get(path)
        while node is not None:
            if node.group is not None:
                out.add(node.path)
            node = node.parent
    return out
