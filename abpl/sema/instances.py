"""Instantiating objects and groups, and giving every property its initial value."""

from __future__ import annotations

from dataclasses import dataclass

from abpl.diagnostics import DiagnosticSink, Label
from abpl.sema.model import (
    GroupInfo,
    InitialValue,
    Instance,
    PropertyInfo,
    SubObjectInfo,
    TypeInfo,
    type_name,
)
from abpl.sema.types import TypeTable
from abpl.syntax import ast

# Objects in a world, counting sub-objects and group members at every level. Each costs
# about 1 KB through checking and lowering; nested groups multiply (`group g(T)[100000]`
# of a type with its own group of 100,000 is 10**10), so the count is made from the types
# before anything is built, and a program past it is refused (E0503). See docs/limits.md.
MAX_INSTANCES = 250_000


@dataclass
class TopLevel:
    """A top-level object or group with the declaration that made it."""

    decl: ast.ObjectDecl | ast.GroupDecl
    type: TypeInfo
    instances: list[Instance]


class Instantiator:
    def __init__(self, table: TypeTable, sink: DiagnosticSink, recursive: set[str]) -> None:
        self.table = table
        self.sink = sink
        self.recursive = recursive
        self.top: dict[str, TopLevel] = {}
        self.by_path: dict[str, Instance] = {}
        self.broken: set[str] = set()  # top-level names whose declaration had an error
        self._instantiated: set[int] = set()  # ids of the types some object has
        self._defaults: dict[int, tuple[bool, InitialValue]] = {}
        self._counts: dict[int, int] = {}  # id of a type -> objects in one, capped
        self.too_big: set[int] = set()  # ids of types one object of which is over the limit
        self.total = 0  # objects declared so far

    # ---- resource limit ----
    def count(self, t: TypeInfo) -> int:
        """Objects in one object of type `t` (itself and all its parts), capped at
        MAX_INSTANCES + 1. The first member that takes a type over the limit is reported.
        Containment is at most MAX_NESTING deep here (deeper types are in `recursive`)."""
        key = id(t)
        if key in self._counts:
            return self._counts[key]
        self._counts[key] = 1  # a cycle not caught upstream counts as one object
        total = 1
        if t.name not in self.recursive:
            for info in t.all_members().values():
                if isinstance(info, SubObjectInfo):
                    total += self.count(info.type)
                elif isinstance(info, GroupInfo):
                    total += info.size * self.count(info.type)
                else:
                    continue
                if total > MAX_INSTANCES:
                    if id(info.type) not in self.too_big:
                        self.sink.report(
                            "E0503",
                            f"one `{t.name}` would have more than {MAX_INSTANCES:,} objects "
                            f"(`{info.name}` and the parts before it)",
                            info.span,
                            help="a program has at most "
                            f"{MAX_INSTANCES:,} objects, counting sub-objects and group "
                            "members at every level; see docs/limits.md",
                        )
                    total = MAX_INSTANCES + 1
                    self.too_big.add(key)
                    break
        self._counts[key] = total
        return total

    def _admit(self, decl: ast.ObjectDecl | ast.GroupDecl, t: TypeInfo, n: int) -> bool:
        """Whether `n` objects of type `t` still fit in the program (else report E0503)."""
        one = self.count(t)
        if id(t) in self.too_big:
            return False  # reported where the type itself goes over
        if self.total > MAX_INSTANCES:
            return False  # reported at the declaration that went over
        if self.total + n * one > MAX_INSTANCES:
            self.sink.report(
                "E0503",
                f"`{decl.name}` would take the program to more than {MAX_INSTANCES:,} objects "
                f"({n:,} x {one:,} here, {self.total:,} before it)",
                decl.span,
                help="a program has at most "
                f"{MAX_INSTANCES:,} objects, counting sub-objects and group members at "
                "every level; see docs/limits.md",
            )
            self.total = MAX_INSTANCES + 1
            return False
        self.total += n * one
        return True

    # ---- structure ----
    def declare(self, decls: list[ast.ObjectDecl | ast.GroupDecl]) -> None:
        for decl in decls:
            if decl.name in self.top:
                self.sink.report(
                    "E0202",
                    f"`{decl.name}` is declared twice",
                    decl.span,
                    labels=(Label(self.top[decl.name].decl.span, "first declared here"),),
                )
                continue
            if isinstance(decl, ast.GroupDecl):
                if decl.size < 1:
                    self.sink.report(
                        "E0502",
                        f"group `{decl.name}` has size {decl.size}",
                        decl.size_span,
                        help="a group has at least one member",
                    )
                    self.broken.add(decl.name)
                    continue
                t = self.table.object_type_named(decl.type_name, decl.type_span)
                if t is None or not self._admit(decl, t, decl.size):
                    self.broken.add(decl.name)
                    continue
                members = [
                    self._build(t, f"{decl.name}[{i}]", None, decl.name, i)
                    for i in range(decl.size)
                ]
                self.top[decl.name] = TopLevel(decl, t, members)
            else:
                t = self.table.object_decl_type(decl, decl.name)
                if t is None or not self._admit(decl, t, 1):
                    self.broken.add(decl.name)
                    continue
                self.top[decl.name] = TopLevel(
                    decl, t, [self._build(t, decl.name, None, None, None)]
                )

    def _build(
        self,
        t: TypeInfo,
        path: str,
        parent: Instance | None,
        group: str | None,
        index: int | None,
        register: bool = True,
    ) -> Instance:
        inst = Instance(path, t, parent, group, index)
        if register:
            self.by_path[path] = inst
            self._instantiated.add(id(t))
        if t.name in self.recursive:
            return inst
        for name, info in t.all_members().items():
            if isinstance(info, SubObjectInfo):
                inst.children[name] = self._build(
                    info.type, f"{path}.{name}", inst, None, None, register
                )
            elif isinstance(info, GroupInfo):
                inst.groups[name] = [
                    self._build(info.type, f"{path}.{name}[{i}]", inst, name, i, register)
                    for i in range(info.size)
                ]
        return inst

    # ---- values ----
    def assign_values(self) -> None:
        # types no object has are checked too: their defaults and inits, on a prototype
        # object that is not part of the world
        for t in list(self.table.types.values()) + [a for a, _ in self.table.anonymous]:
            if (
                id(t) not in self._instantiated
                and t.name not in self.recursive
                and self.count(t) <= MAX_INSTANCES
            ):
                self._assign(self._build(t, f"<{t.name}>", None, None, None, register=False))
        for top in self.top.values():
            inits = top.decl.inits
            for inst in top.instances:
                self._assign(inst)
                for init in inits:
                    self.apply_init(inst, init)

    def _assign(self, inst: Instance) -> None:
        for name, info in inst.type.all_members().items():
            if isinstance(info, PropertyInfo):
                ok, value = self._default(info)
                inst.values[name] = value
        for name, child in inst.children.items():
            self._assign(child)
            info = inst.type.member(name)
            for init in info.inits:
                self.apply_init(child, init)
        for name, members in inst.groups.items():
            info = inst.type.member(name)
            for m in members:
                self._assign(m)
                for init in info.inits:
                    self.apply_init(m, init)

    def _default(self, prop: PropertyInfo) -> tuple[bool, InitialValue]:
        key = id(prop)
        if key not in self._defaults:
            if prop.default_ast is None:
                self._defaults[key] = (True, False if prop.is_bool else None)
            else:
                self._defaults[key] = self.value_for(prop, prop.default_ast)
        return self._defaults[key]

    def apply_init(self, inst: Instance, init: ast.Init) -> None:
        target = self.init_target(inst, init.target)
        if target is None:
            return
        owner, prop = target
        ok, value = self.value_for(prop, init.value)
        if ok:
            owner.values[prop.name] = value

    def init_target(self, inst: Instance, path: ast.Path) -> tuple[Instance, PropertyInfo] | None:
        """Walk `path` from `inst` to a property; concrete indices."""
        steps = [ast.Field(path.root_span, path.root), *path.selectors]
        current: Instance | list[Instance] = inst
        for i, sel in enumerate(steps):
            last = i == len(steps) - 1
            if isinstance(sel, ast.Index):
                current = self._index(current, sel, _prefix(path, i))
                if current is None:
                    return None
                if last:
                    break
                continue
            info = self._member(current, sel, _prefix(path, i))
            if info is None:
                return None
            if isinstance(info, PropertyInfo):
                if not last:
                    nxt = steps[i + 1]
                    if isinstance(nxt, ast.Index):
                        self.sink.report(
                            "E0306",
                            f"`{_prefix(path, i + 1)}` is a property, not a group",
                            nxt.span,
                        )
                    else:
                        self.sink.report(
                            "E0308",
                            f"`{_prefix(path, i + 1)}` is a property; its "
                            "value has no members to select",
                            nxt.span,
                        )
                    return None
                return current, info
            current = _part(current, sel.name, info)
            if current is None:  # a type on a containment cycle (E0601) has no parts
                return None
        kind = "group" if isinstance(current, list) else "sub-object"
        self.sink.report(
            "E0401",
            f"cannot assign to {kind} `{path}`: the structure is fixed",
            path.span,
            help="assign to one of its properties instead",
        )
        return None

    def _index(self, current, sel: ast.Index, prefix: str) -> Instance | None:
        """Member `sel.index` of the group `current` (concrete), or None after reporting."""
        if not isinstance(current, list):
            self.sink.report("E0306", f"`{prefix}` is not a group", sel.span)
            return None
        if sel.index >= len(current):
            self.sink.report(
                "E0501",
                f"index {sel.index} is out of range for a group of {len(current)}",
                sel.span,
                help=f"indices run from 0 to {len(current) - 1}",
            )
            return None
        return current[sel.index]

    def _member(self, current, sel: ast.Field, prefix: str):
        """The member `sel.name` of the object `current`, or None after reporting."""
        if isinstance(current, list):
            self.sink.report(
                "E0307",
                f"group `{prefix}` must be indexed",
                sel.span,
                help=f"write `{prefix}[0]` for its first member",
            )
            return None
        info = current.type.member(sel.name)
        if info is None and not self.table.is_broken(current.type, sel.name):
            self.sink.report(
                "E0103",
                f"`{current.type.name}` has no member `{sel.name}`",
                sel.span,
                help=_member_help(current.type),
            )
        return info

    def value_for(self, prop: PropertyInfo, value: ast.Value) -> tuple[bool, InitialValue]:
        """A constant value (in defaults and inits), type-checked against `prop`."""
        if isinstance(value, ast.BoolLit):
            if not prop.is_bool:
                self.sink.report(
                    "E0301",
                    f"`{prop.name}` holds a `{type_name(prop.value_type)}` reference, not a bool",
                    value.span,
                )
                return False, None
            return True, value.value
        if isinstance(value, ast.NoneLit):
            if prop.is_bool:
                self.sink.report(
                    "E0303",
                    f"`{prop.name}` is a bool and cannot be None",
                    value.span,
                    help="use `True` or `False`",
                )
                return False, None
            return True, None
        inst = self.resolve_concrete(value, want="object")
        if inst is None:
            return False, None
        if prop.is_bool:
            self.sink.report(
                "E0301", f"`{prop.name}` is a bool, but `{value}` is an object", value.span
            )
            return False, None
        if not inst.type.is_subtype_of(prop.value_type):
            self.sink.report(
                "E0302",
                f"`{value}` is a `{inst.type.name}`, but `{prop.name}` "
                f"holds a `{prop.value_type.name}`",
                value.span,
            )
            return False, None
        return True, inst

    def resolve_concrete(self, path: ast.Path, want: str) -> Instance | list[Instance] | None:
        """Resolve a global path with concrete indices: to an instance, or to a group when
        `want` is "object or group"."""
        top = self.top.get(path.root)
        if top is None and path.root in self.broken:
            return None
        if top is None:
            if path.root in self.table.types or path.root == "bool":
                self.sink.report(
                    "E0309",
                    f"`{path.root}` is a type, not a value",
                    path.root_span,
                    help="a value names an object, `True`, `False` or `None`",
                )
                return None
            self.sink.report(
                "E0102",
                f"undefined name `{path.root}`",
                path.root_span,
                help=_suggest(path.root, list(self.top)),
            )
            return None
        current: Instance | list[Instance] = (
            top.instances if isinstance(top.decl, ast.GroupDecl) else top.instances[0]
        )
        for i, sel in enumerate(path.selectors):
            if isinstance(sel, ast.Index):
                current = self._index(current, sel, _prefix(path, i + 1))
                if current is None:
                    return None
                continue
            info = self._member(current, sel, _prefix(path, i + 1))
            if info is None:
                return None
            if isinstance(info, PropertyInfo):
                self.sink.report(
                    "E0305",
                    f"`{_prefix(path, i + 2)}` is a property, not an object",
                    sel.span,
                    help="a value names an object, `True`, `False` or `None`",
                )
                return None
            current = _part(current, sel.name, info)
            if current is None:  # a type on a containment cycle (E0601) has no parts
                return None
        if isinstance(current, list) and want == "object":
            self.sink.report(
                "E0304",
                f"`{path}` is a group, not an object",
                path.span,
                help=f"name one member, e.g. `{path}[0]`",
            )
            return None
        return current


def check_init_blocks(items: list[ast.Item], sink: DiagnosticSink) -> None:
    """Report a property given two initial values in one `{ ... }` block (E0407)."""

    def block(decl: ast.ObjectDecl | ast.GroupDecl) -> None:
        seen: dict[str, ast.Init] = {}
        for init in decl.inits:
            key = str(init.target)
            if key in seen:
                sink.report(
                    "E0407",
                    f"`{key}` is given an initial value twice",
                    init.span,
                    labels=(Label(seen[key].span, "first given here"),),
                    help="keep one of the two",
                )
            else:
                seen[key] = init
        for m in getattr(decl, "members", None) or ():
            member(m)

    def member(m) -> None:
        if isinstance(m, (ast.ObjectDecl, ast.GroupDecl)):
            block(m)

    for item in items:
        if isinstance(item, ast.TypeDecl):
            for m in item.members:
                member(m)
        else:
            member(item)


def _part(inst: Instance, name: str, info) -> Instance | list[Instance] | None:
    parts = inst.children if isinstance(info, SubObjectInfo) else inst.groups
    return parts.get(name)


def _prefix(path: ast.Path, n_selectors_plus_root: int) -> str:
    """The text of `path` up to (not including) step `n` of [root, *selectors]."""
    sub = ast.Path(path.span, path.root, path.selectors[: max(0, n_selectors_plus_root - 1)])
    return str(sub)


def _member_help(t: TypeInfo) -> str | None:
    names = sorted(t.all_members())
    return f"`{t.name}` has: {', '.join(names)}" if names else f"`{t.name}` has no members"


def _suggest(name: str, candidates: list[str]) -> str | None:
    import difflib

    close = difflib.get_close_matches(name, candidates, 1, 0.6)
    return f"did you mean `{close[0]}`?" if close else None
