"""Typing action and goal bodies: paths become terms, statements typed conditions/effects.

Inside a body a group index is symbolic: `leg[0]` is any member of `leg`, `leg[1]` any
other member; the same index denotes the same member throughout the action or goal.
"""

from __future__ import annotations

from dataclasses import dataclass

from abpl.diagnostics import DiagnosticSink, Label
from abpl.sema.instances import Instantiator, _member_help, _prefix, _suggest
from abpl.sema.model import (
    BOOL,
    ActionInfo,
    BoolConst,
    Const,
    Deref,
    GoalInfo,
    Member,
    NoneConst,
    ObjValue,
    ParamInfo,
    PropertyInfo,
    PropValue,
    RelationInfo,
    RelValue,
    Sub,
    SubObjectInfo,
    TAnd,
    TAssign,
    TCompare,
    TCond,
    TExists,
    TNot,
    TOr,
    TValue,
    TypeInfo,
    Var,
    rel_value,
    term_str,
    type_name,
)
from abpl.sema.relations import arg_type_ok, arity_ok
from abpl.sema.types import TypeTable
from abpl.syntax import ast


@dataclass(frozen=True)
class _GroupRef:
    """A path that stopped at a group: it still needs an index."""

    base: object  # ObjTerm, None for a top-level group, or a ParamInfo for a group parameter
    name: str
    type: TypeInfo
    size: int


class BodyChecker:
    def __init__(self, table: TypeTable, inst: Instantiator, sink: DiagnosticSink) -> None:
        self.table = table
        self.inst = inst
        self.sink = sink
        self.params: dict[str, ParamInfo] = {}
        self.broken: set[str] = set()  # parameters already reported: their uses stay quiet
        self.relations: dict[str, RelationInfo] = {}  # top-level relations
        self.numbers: dict = {}  # `static number` declarations, for costs
        self.bound: dict[str, TValue] = {}  # quantified variables in scope
        self.named: set[str] = set()  # members named by a concrete index `g[#i]`
        self._deref = False  # resolving an effect's target: a reference may be followed
        self._exists = 0

    # ---- declarations ----
    def params_of(self, decls: tuple[ast.Param, ...]) -> list[ParamInfo] | None:
        out: list[ParamInfo] = []
        seen: dict[str, ast.Param] = {}
        ok = True
        self.broken = set()
        for p in decls:
            if p.name in seen:
                self.sink.report(
                    "E0205",
                    f"parameter `{p.name}` is declared twice",
                    p.span,
                    labels=(Label(seen[p.name].span, "first declared here"),),
                )
                ok = False
                continue
            seen[p.name] = p
            if p.type_name == BOOL:
                self.sink.report("E0104", "a parameter has an object type, not `bool`", p.type_span)
                ok = False
                self.broken.add(p.name)
                continue
            t = self.table.types.get(p.type_name)
            if t is None:
                self.sink.report(
                    "E0104",
                    f"undefined parameter type `{p.type_name}`",
                    p.type_span,
                    help=self.table._suggest(p.type_name),
                )
                ok = False
                self.broken.add(p.name)
                continue
            if p.count is not None and p.count < 1:
                self.sink.report(
                    "E0502",
                    f"group parameter `{p.name}` has size {p.count}",
                    p.count_span,
                    help="a group parameter has at least one member",
                )
                ok = False
                self.broken.add(p.name)
                continue
            out.append(ParamInfo(p.name, t, p.count, p.span))
        self.params = {p.name: p for p in out}  # the good ones, so their uses still check
        return out if ok else None

    def action(self, decl: ast.ActionDecl) -> ActionInfo | None:
        params = self.params_of(decl.params)
        pre = self.conditions(decl.pre, "pre")
        post = self.effects(decl.post)
        if params is None or pre is None or post is None:
            return None
        if isinstance(decl.cost, ast.Call):
            number = self.cost_number(decl.cost, params)
            if number is None:
                return None
            return ActionInfo(decl.name, params, pre, post, decl.span, 1, number)
        cost = decl.cost if decl.cost is not None else 1
        return ActionInfo(decl.name, params, pre, post, decl.span, cost)

    def cost_number(self, call: ast.Call, params: list[ParamInfo]):
        """`cost travel(f1, f2)`: a static number read for one-object parameters."""
        num = self.numbers.get(call.target.root) if not call.target.selectors else None
        if num is None:
            self.sink.report("E0106", f"undefined number `{call.target}`", call.target.span)
            return None
        if not arity_ok(num, len(call.args), call.span, self.sink):
            return None
        by_name = {p.name: p for p in params}
        names: list[str] = []
        for i, a in enumerate(call.args):
            p = by_name.get(a.root) if isinstance(a, ast.Path) and not a.selectors else None
            if p is None or p.count is not None:
                self.sink.report(
                    "E0310",
                    f"a cost reads a number for the action's parameters; `{a}` is not one",
                    a.span,
                )
                return None
            if not arg_type_ok(num, i, p.type, a.span, self.sink, either_way=True):
                return None
            names.append(p.name)
        return (num, tuple(names))

    def goal(self, decl: ast.GoalDecl) -> GoalInfo | None:
        params = self.params_of(decl.params)
        conds = self.conditions(decl.body, "goal")
        if params is None or conds is None:
            return None
        return GoalInfo(decl.name, params, conds, decl.span)

    # ---- statements ----
    def conditions(self, stmts: tuple[ast.Statement, ...], where: str) -> list[TCond] | None:
        out, ok = [], True
        for stmt in stmts:
            if isinstance(stmt, ast.Quantified):
                cond = self.quantified(stmt, where)
                ok = ok and cond is not None
                if cond is not None:
                    out.append(cond)
                continue
            if isinstance(stmt, ast.Assign):
                self.sink.report(
                    "E0402",
                    f"`=` assigns; a `{where}` block holds conditions",
                    stmt.span,
                    help=f"compare with `==`: `{stmt.target} == {_text(stmt.value)};`",
                )
                ok = False
                continue
            cond = self.cond(stmt.cond)
            ok = ok and cond is not None
            if cond is not None:
                out.append(cond)
        return out if ok else None

    def effects(self, stmts: tuple[ast.Statement, ...]) -> list[TAssign] | None:
        out: list[TAssign] = []
        ok = True
        seen: dict[PropValue, ast.Assign] = {}
        for stmt in stmts:
            if isinstance(stmt, ast.Quantified):
                self.sink.report(
                    "E0409",
                    f"`{stmt.kind}` quantifies conditions; a `post` block holds effects",
                    stmt.span,
                    help="write one effect per object, or quantify in `pre` or a goal",
                )
                ok = False
                continue
            if isinstance(stmt, ast.CondStmt):
                c = stmt.cond
                hint = (
                    f"assign with `=`: `{_text(c.left)} = {_text(c.right)};`"
                    if isinstance(c, ast.Compare) and c.op == "=="
                    else "a `post` block holds effects of the form `path = value;`"
                )
                self.sink.report("E0403", "a condition cannot be an effect", stmt.span, help=hint)
                ok = False
                continue
            effect = self.effect(stmt)
            if effect is None:
                ok = False
                continue
            if effect.target in seen:
                self.sink.report(
                    "E0405",
                    f"`{stmt.target}` is assigned twice in one action",
                    stmt.span,
                    labels=(Label(seen[effect.target].span, "first assigned here"),),
                )
                ok = False
                continue
            seen[effect.target] = stmt
            out.append(effect)
        return out if ok else None

    def effect(self, stmt: ast.Assign) -> TAssign | None:
        self._deref = True  # `e.to.visited = True`: through the reference `e.to`
        try:
            target = self.value(stmt.target)
        finally:
            self._deref = False
        value = self.value(stmt.value)
        if target is None or value is None:
            return None
        if isinstance(target, RelValue):
            if target.rel.static:
                self.sink.report(
                    "E0408",
                    f"relation `{target.rel.label}` is static: no action may change it",
                    stmt.target.span,
                    labels=(Label(target.rel.span, "declared static here"),),
                )
                return None
            if not isinstance(value, BoolConst):
                self.sink.report(
                    "E0301",
                    f"`{stmt.target}` is a relation: assign `True` or `False`",
                    stmt.value.span,
                )
                return None
            return TAssign(target, value, stmt.span)
        if isinstance(target, PropValue) and target.prop.static:
            self.sink.report(
                "E0408",
                f"property `{target.prop.owner.name}.{target.prop.name}` is static: "
                "no action may change it",
                stmt.target.span,
                labels=(Label(target.prop.span, "declared static here"),),
            )
            return None
        if not isinstance(target, PropValue):
            kind = (
                "a parameter"
                if isinstance(target, ObjValue) and isinstance(target.term, Var)
                else "a sub-object or group member"
            )
            self.sink.report(
                "E0401",
                f"cannot assign to `{stmt.target}`: it is {kind}, and the structure is fixed",
                stmt.target.span,
                help="assign to one of its properties instead",
            )
            return None
        if isinstance(value, PropValue):
            self.sink.report(
                "E0406",
                f"an effect assigns a constant or an object, not the value of `{stmt.value}`",
                stmt.value.span,
                help="bind the value with a parameter and a precondition instead",
            )
            return None
        if not self._compatible(target, value, stmt.value.span, stmt.target):
            return None
        return TAssign(target, value, stmt.span)

    # ---- quantifiers ----
    def quantified(self, q: ast.Quantified, where: str) -> TCond | None:
        """`forall` over a type or a group: the conjunction over its (known, finite) objects;
        `exists` over a type: a fresh variable; `exists` over a group: the disjunction over
        its members (a group parameter's members are symbolic, so no variable could range
        over them)."""
        if q.var in self.params or q.var in self.bound:
            self.sink.report(
                "E0205", f"`{q.var}` is already a parameter or quantified variable", q.var_span
            )
            return None
        if q.group is not None:
            objs = self._group_members(q.group)
        else:
            t = self.table.object_type_named(q.type_name, q.type_span, code="E0104")
            if t is None:
                return None
            if q.kind == "exists":
                self._exists += 1
                var = Var(f"{q.var}#{self._exists}", t)
                body = self._with(q.var, ObjValue(var), q.body, where)
                return TExists(var, TAnd(tuple(body), q.span), q.span) if body is not None else None
            objs = [
                ObjValue(Const(i, i.path))
                for i in self.inst.by_path.values()
                if i.type.is_subtype_of(t)
            ]
        if objs is None:
            return None
        parts: list[TCond] = []
        options: list[TCond] = []
        for obj in objs:
            body = self._with(q.var, obj, q.body, where)
            if body is None:
                return None
            parts += body
            options.append(TAnd(tuple(body), q.span))
        if q.kind == "exists":
            return TOr(tuple(options), q.span)
        return TAnd(tuple(parts), q.span)

    def _with(self, name: str, value: TValue, body, where: str) -> list[TCond] | None:
        self.bound[name] = value
        try:
            return self.conditions(body, where)
        finally:
            del self.bound[name]

    def _group_members(self, path: ast.Path) -> list[TValue] | None:
        g = self.resolve(path)
        if g is None:
            return None
        if not isinstance(g, _GroupRef):
            self.sink.report("E0409", f"`{path}` is not a group", path.span)
            return None
        return [self._pick(g, i) for i in range(g.size)]

    # ---- relations ----
    def call(self, c: ast.Call) -> RelValue | None:
        target = c.target
        if not target.selectors:
            rel = self.relations.get(target.root)
            if rel is None:
                self.sink.report("E0106", f"undefined relation `{target.root}`", target.span)
                return None
            terms: list = []
        else:
            last = target.selectors[-1]
            base = self.value(ast.Path(target.span, target.root, target.selectors[:-1]))
            if base is None:
                return None
            if not isinstance(last, ast.Field) or not isinstance(base, ObjValue):
                self.sink.report("E0310", f"`{target}` is not a relation", target.span)
                return None
            rel = base.term.type.member(last.name)
            if not isinstance(rel, RelationInfo):
                self.sink.report(
                    "E0106", f"`{base.term.type.name}` has no relation `{last.name}`", last.span
                )
                return None
            terms = [base.term]
        if not arity_ok(rel, len(c.args), c.span, self.sink):
            return None
        for a in c.args:
            v = self.value(a)
            if v is None:
                return None
            if not isinstance(v, ObjValue):
                self.sink.report(
                    "E0310",
                    f"a relation's arguments name objects; `{a}` is not an object",
                    a.span,
                    help="bind the value with a parameter and a precondition",
                )
                return None
            if not arg_type_ok(rel, len(terms), v.term.type, a.span, self.sink):
                return None
            terms.append(v.term)
        return rel_value(rel, tuple(terms))

    # ---- conditions ----
    def cond(self, c: ast.Cond) -> TCond | None:
        if isinstance(c, ast.Compare):
            left, right = self.value(c.left), self.value(c.right)
            if left is None or right is None:
                return None
            if not self._comparable(left, right, c):
                return None
            return TCompare(left, c.op, right, c.span)
        if isinstance(c, ast.Truth):
            v = self.value(c.value)
            if v is None:
                return None
            if v.value_type != BOOL:
                what = "None" if isinstance(v, NoneConst) else f"a `{type_name(v.value_type)}`"
                self.sink.report(
                    "E0301",
                    f"a condition must be a bool, but `{_text(c.value)}` is {what}",
                    c.span,
                    help="compare it: `... == None`",
                )
                return None
            return TCompare(v, "==", BoolConst(True), c.span)
        if isinstance(c, ast.Not):
            inner = self.cond(c.operand)
            return TNot(inner, c.span) if inner is not None else None
        parts = [self.cond(o) for o in c.operands]
        if any(p is None for p in parts):
            return None
        return (TAnd if isinstance(c, ast.And) else TOr)(tuple(parts), c.span)

    def _comparable(self, left: TValue, right: TValue, c: ast.Compare) -> bool:
        lt, rt = left.value_type, right.value_type
        if lt is None and rt is None:
            return True
        if lt is None or rt is None:
            other, side = (rt, c.right) if lt is None else (lt, c.left)
            if other == BOOL:
                self.sink.report(
                    "E0303",
                    f"`{_text(side)}` is a bool and is never None",
                    c.span,
                    help="compare with `True` or `False`",
                )
                return False
            return True
        if (lt == BOOL) != (rt == BOOL):
            self.sink.report(
                "E0301", f"cannot compare a `{type_name(lt)}` with a `{type_name(rt)}`", c.span
            )
            return False
        if lt == BOOL:
            return True
        if not (lt.is_subtype_of(rt) or rt.is_subtype_of(lt)):
            self.sink.report(
                "E0302",
                f"a `{lt.name}` is never a `{rt.name}`: `{_text(c.left)}` "
                f"and `{_text(c.right)}` can never be equal",
                c.span,
            )
            return False
        return True

    def _compatible(self, target: PropValue, value: TValue, span, target_path: ast.Path) -> bool:
        prop = target.prop
        if isinstance(value, NoneConst):
            if prop.is_bool:
                self.sink.report(
                    "E0303",
                    f"`{target_path}` is a bool and cannot be None",
                    span,
                    help="use `True` or `False`",
                )
                return False
            return True
        vt = value.value_type
        if prop.is_bool != (vt == BOOL):
            self.sink.report(
                "E0301",
                f"`{target_path}` holds a `{type_name(prop.value_type)}`, not a `{type_name(vt)}`",
                span,
            )
            return False
        if not prop.is_bool and not vt.is_subtype_of(prop.value_type):
            self.sink.report(
                "E0302",
                f"`{target_path}` holds a `{prop.value_type.name}`, not a `{vt.name}`",
                span,
            )
            return False
        return True

    # ---- paths ----
    def value(self, v: ast.Value) -> TValue | None:
        if isinstance(v, ast.BoolLit):
            return BoolConst(v.value)
        if isinstance(v, ast.NoneLit):
            return NoneConst()
        if isinstance(v, ast.Call):
            return self.call(v)
        resolved = self.resolve(v)
        if resolved is None:
            return None
        if isinstance(resolved, _GroupRef):
            self.sink.report(
                "E0307",
                f"group `{v}` must be indexed",
                v.span,
                help=f"`{v}[0]` means any member, `{v}[1]` any other member",
            )
            return None
        return resolved

    def resolve(self, path: ast.Path):
        current = self._root(path)
        if current is None:
            return None
        for i, sel in enumerate(path.selectors):
            if isinstance(current, PropValue) and isinstance(sel, ast.Index):
                self.sink.report(
                    "E0306", f"`{_prefix(path, i + 1)}` is a property, not a group", sel.span
                )
                return None
            if (
                isinstance(current, PropValue)
                and self._deref
                and not current.prop.is_bool
                and isinstance(sel, ast.Field)
            ):
                current = ObjValue(
                    Deref(current.term, current.prop, current.prop.name, current.prop.value_type)
                )
            if isinstance(current, PropValue):
                self.sink.report(
                    "E0308",
                    f"`{_prefix(path, i + 1)}` is a property; its value has no members to select",
                    sel.span,
                )
                return None
            if isinstance(sel, ast.Index):
                if not isinstance(current, _GroupRef):
                    self.sink.report("E0306", f"`{_prefix(path, i + 1)}` is not a group", sel.span)
                    return None
                if sel.index >= current.size:
                    self.sink.report(
                        "E0501",
                        f"index {sel.index} is out of range for "
                        f"`{_prefix(path, i + 1)}`, a group of {current.size}",
                        sel.span,
                        help=f"indices run from 0 to {current.size - 1}",
                    )
                    return None
                current = (
                    self._concrete(current, sel, path, i)
                    if sel.concrete
                    else self._pick(current, sel.index)
                )
                if current is None:
                    return None
                continue
            if isinstance(current, _GroupRef):
                self.sink.report(
                    "E0307",
                    f"group `{_prefix(path, i + 1)}` must be indexed",
                    sel.span,
                    help=f"write `{_prefix(path, i + 1)}[0]` for any member",
                )
                return None
            term = current.term
            info = term.type.member(sel.name)
            if info is None and self.table.is_broken(term.type, sel.name):
                return None
            if info is None:
                self.sink.report(
                    "E0103",
                    f"`{term.type.name}` has no member `{sel.name}`",
                    sel.span,
                    help=_member_help(term.type),
                )
                return None
            if isinstance(info, PropertyInfo):
                current = PropValue(term, info, info.name)
            elif isinstance(info, RelationInfo):
                self.sink.report(
                    "E0310",
                    f"`{_prefix(path, i + 2)}` is a relation: apply it to its arguments",
                    sel.span,
                    help=f"write `{_prefix(path, i + 2)}(...)`",
                )
                return None
            elif isinstance(info, SubObjectInfo):
                sub = (
                    Const(term.instance.children[sel.name], f"{term.instance.path}.{sel.name}")
                    if isinstance(term, Const) and sel.name in term.instance.children
                    else Sub(term, sel.name, info.type)
                )
                current = ObjValue(sub)
            else:
                current = _GroupRef(term, sel.name, info.type, info.size)
        return current

    def _concrete(self, g: _GroupRef, sel: ast.Index, path: ast.Path, i: int):
        """`leg[#2]`: the member at index 2 itself, of a group whose members are known."""
        if g.base is None:
            members = self.inst.top[g.name].instances
        elif isinstance(g.base, Const):
            members = g.base.instance.groups[g.name]
        else:
            self.sink.report(
                "E0311",
                f"`{_prefix(path, i + 1)}` belongs to a parameter: its members are not known, "
                "so a concrete index cannot name one",
                sel.span,
                help=f"write `[{sel.index}]` for a symbolic member",
            )
            return None
        inst = members[sel.index]
        self.named.add(inst.path)
        return ObjValue(Const(inst, inst.path))

    def _pick(self, g: _GroupRef, index: int):
        if isinstance(g.base, ParamInfo):
            return ObjValue(Var(f"{g.name}[{index}]", g.type))
        return ObjValue(Member(g.base, g.name, index, g.type, g.size))

    def _root(self, path: ast.Path):
        if path.root in self.bound:
            v = self.bound[path.root]
            return v
        if path.root in self.broken and path.root not in self.params:
            return None
        p = self.params.get(path.root)
        if p is not None:
            if p.count is None:
                return ObjValue(Var(p.name, p.type))
            return _GroupRef(p, p.name, p.type, p.count)
        top = self.inst.top.get(path.root)
        if top is not None:
            if isinstance(top.decl, ast.GroupDecl):
                return _GroupRef(None, path.root, top.type, len(top.instances))
            return ObjValue(Const(top.instances[0], path.root))
        if path.root in self.inst.broken:
            return None
        if path.root in self.table.types or path.root == BOOL:
            self.sink.report(
                "E0309",
                f"`{path.root}` is a type, not a value",
                path.root_span,
                help="name a parameter or an object of that type",
            )
            return None
        self.sink.report(
            "E0102",
            f"undefined name `{path.root}`",
            path.root_span,
            help=_suggest(path.root, list(self.params) + list(self.inst.top)),
        )
        return None


def _text(v: ast.Value) -> str:
    return str(v)


def describe(term) -> str:
    return term_str(term)
