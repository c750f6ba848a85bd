"""Declaring types: names, inheritance, members, and containment checks."""

from __future__ import annotations

from abpl.diagnostics import DiagnosticSink, Label
from abpl.sema.model import (
    BOOL,
    GroupInfo,
    PropertyInfo,
    RelationInfo,
    SubObjectInfo,
    TypeInfo,
)
from abpl.syntax import ast

BUILTIN_BOOL = BOOL
OBJECT = "Object"
MAX_NESTING = 64  # levels of sub-objects and groups inside one another


def first_of_each(
    decls, sink: DiagnosticSink, code: str, message, first: dict | None = None
) -> list:
    """The declarations whose name was not declared before (in `first`, name -> the first
    declaration, which it fills); each repeat is `code` with `message(decl)`, labelled at
    the first."""
    first = {} if first is None else first
    out = []
    for decl in decls:
        if decl.name in first:
            sink.report(
                code,
                message(decl),
                decl.span,
                labels=(Label(first[decl.name].span, "first declared here"),),
            )
            continue
        first[decl.name] = decl
        out.append(decl)
    return out


class TypeTable:
    """All object types of a program, with `Object` at the root."""

    def __init__(self, sink: DiagnosticSink) -> None:
        self.sink = sink
        self.object_type = TypeInfo(OBJECT, None, None)
        self.types: dict[str, TypeInfo] = {OBJECT: self.object_type}
        self._decls: dict[str, ast.TypeDecl] = {}
        self.anonymous: list[tuple[TypeInfo, ast.ObjectDecl]] = []
        self._broken: set[tuple[int, str]] = set()  # (id of owner, member) already reported

    # ---- pass 1: names ----
    def declare(self, decls: list[ast.TypeDecl]) -> None:
        for decl in decls:
            if decl.name in (OBJECT, BUILTIN_BOOL):
                self.sink.report("E0201", f"type `{decl.name}` is built in", decl.span)
                continue
            if decl.name in self.types:
                first = self._decls[decl.name]
                self.sink.report(
                    "E0201",
                    f"type `{decl.name}` is defined twice",
                    decl.span,
                    labels=(Label(first.span, "first defined here"),),
                )
                continue
            self.types[decl.name] = TypeInfo(decl.name, self.object_type, decl.span)
            self._decls[decl.name] = decl

    # ---- pass 2: parents ----
    def link_parents(self) -> None:
        for name, decl in self._decls.items():
            if decl.parent is None:
                continue
            if decl.parent == BUILTIN_BOOL:
                self.sink.report(
                    "E0604",
                    f"type `{name}` cannot extend `bool`",
                    decl.parent_span,
                    help="a type extends `Object` or another declared type",
                )
                continue
            parent = self.types.get(decl.parent)
            if parent is None:
                self.sink.report(
                    "E0101",
                    f"undefined type `{decl.parent}`",
                    decl.parent_span,
                    help=self._suggest(decl.parent),
                )
                continue
            self.types[name].parent = parent
        self._break_cycles()

    def _break_cycles(self) -> None:
        reported: set[str] = set()
        for name in self._decls:
            chain: list[str] = []
            t = self.types[name]
            while t is not None and t.name not in chain:
                chain.append(t.name)
                t = t.parent
            if t is None or t.name in reported:
                continue
            cycle = chain[chain.index(t.name) :]
            reported.update(cycle)
            first = self._decls[cycle[0]]
            shown = " -> ".join(cycle + [cycle[0]])
            self.sink.report(
                "E0602", f"inheritance cycle: {shown}", first.parent_span or first.span
            )
            for n in cycle:  # cut the cycle so later passes terminate
                self.types[n].parent = self.object_type

    # ---- pass 3: members ----
    def fill_members(self) -> None:
        for name, decl in self._decls.items():
            self.add_members(self.types[name], decl.members)
        self._check_inherited()

    def add_members(self, owner: TypeInfo, members: tuple) -> None:
        def twice(m) -> str:
            return f"member `{m.name}` is declared twice in `{owner.name}`"

        for m in first_of_each(members, self.sink, "E0203", twice):
            info = self.member_info(owner, m)
            if info is not None:
                owner.members[m.name] = info
            else:
                self._broken.add((id(owner), m.name))

    def member_info(self, owner: TypeInfo, m: ast.Node):
        if isinstance(m, ast.PropertyDecl):
            vt = self.value_type(m.type_name, m.type_span)
            if vt is None:
                return None
            return PropertyInfo(m.name, owner, vt, m.span, m.default, m.static)
        if isinstance(m, ast.RelationDecl):
            return self.relation_info(m, owner)
        if isinstance(m, ast.GroupDecl):
            t = self.object_type_named(m.type_name, m.type_span)
            if m.size < 1:
                self.sink.report(
                    "E0502",
                    f"group `{m.name}` has size {m.size}",
                    m.size_span,
                    help="a group has at least one member",
                )
                return None
            return GroupInfo(m.name, owner, t, m.size, m.span, m.inits) if t else None
        if isinstance(m, ast.ObjectDecl):
            t = self.object_decl_type(m, f"{owner.name}.{m.name}")
            return SubObjectInfo(m.name, owner, t, m.span, m.inits) if t else None
        return None

    def relation_info(self, m: ast.RelationDecl, owner: TypeInfo | None) -> RelationInfo | None:
        """A relation's argument types (the owner first for a member relation)."""
        types = [self.object_type_named(n, sp) for n, sp in zip(m.arg_types, m.arg_spans)]
        if any(t is None for t in types):
            return None
        args = ((owner,) if owner is not None else ()) + tuple(types)
        return RelationInfo(m.name, owner, args, m.span, m.static)

    def object_decl_type(self, decl: ast.ObjectDecl, anon_name: str) -> TypeInfo | None:
        if decl.members is None:
            return self.object_type_named(decl.type_name, decl.type_span)
        anon = TypeInfo(anon_name, self.object_type, decl.span, anonymous=True)
        self.add_members(anon, decl.members)
        self.anonymous.append((anon, decl))
        return anon

    def _check_inherited(self) -> None:
        for t in self.types.values():
            if t.parent is None:
                continue
            inherited = t.parent.all_members()
            for name, info in t.members.items():
                if name in inherited:
                    self.sink.report(
                        "E0207",
                        f"`{t.name}.{name}` redefines a member inherited "
                        f"from `{inherited[name].owner.name}`",
                        info.span,
                        labels=(Label(inherited[name].span, "inherited from here"),),
                    )

    # ---- lookups ----
    def is_broken(self, t: TypeInfo, name: str) -> bool:
        """Whether `t` (or an ancestor) declares member `name` with an error already reported:
        its uses are then not reported again as undefined."""
        seen: TypeInfo | None = t
        while seen is not None:
            if (id(seen), name) in self._broken:
                return True
            seen = seen.parent
        return False

    def value_type(self, name: str, span) -> str | TypeInfo | None:
        if name == BUILTIN_BOOL:
            return BOOL
        t = self.types.get(name)
        if t is None:
            self.sink.report("E0101", f"undefined type `{name}`", span, help=self._suggest(name))
        return t

    def object_type_named(self, name: str, span, code: str = "E0101") -> TypeInfo | None:
        if name == BUILTIN_BOOL:
            self.sink.report(
                "E0605",
                "`bool` is not an object type",
                span,
                help="objects, groups and parameters have an object type",
            )
            return None
        t = self.types.get(name)
        if t is None:
            self.sink.report(code, f"undefined type `{name}`", span, help=self._suggest(name))
        return t

    def _suggest(self, name: str) -> str | None:
        import difflib

        close = difflib.get_close_matches(name, [n for n in self.types] + [BUILTIN_BOOL], 1, 0.6)
        return f"did you mean `{close[0]}`?" if close else None

    # ---- containment ----
    def check_containment(self) -> set[str]:
        """Report types that contain themselves through sub-objects or groups (E0601), and
        containment nested deeper than MAX_NESTING (E0006).

        Returns the names of the types on a cycle or too deep, which must not be
        instantiated. Iterative, so that long chains of types cannot exhaust the stack.
        """
        on_cycle: set[str] = set()
        state: dict[int, int] = {}  # id -> 1 visiting, 2 done
        height: dict[int, int] = {}  # id -> levels of objects below and including it
        all_types = list(self.types.values()) + [a for a, _ in self.anonymous]

        def parts(t: TypeInfo) -> list:
            return [
                info
                for info in t.all_members().values()
                if isinstance(info, (SubObjectInfo, GroupInfo))
            ]

        for root in all_types:
            if id(root) in state:
                continue
            state[id(root)] = 1
            stack: list[tuple[TypeInfo, list, int]] = [(root, parts(root), 0)]
            while stack:
                t, todo, i = stack[-1]
                if i == len(todo):
                    stack.pop()
                    state[id(t)] = 2
                    height[id(t)] = 1 + max(
                        (height.get(id(info.type), 0) for info in todo), default=0
                    )
                    continue
                stack[-1] = (t, todo, i + 1)
                info = todo[i]
                child = info.type
                if state.get(id(child)) == 1:
                    names = [s.name for s, _, _ in stack]
                    start = next((k for k, n in enumerate(names) if n == child.name), 0)
                    cycle = names[start:] + [child.name]
                    if not on_cycle.intersection(cycle):
                        self.sink.report(
                            "E0601",
                            "recursive containment: " + " contains ".join(f"`{n}`" for n in cycle),
                            info.span,
                            help="an object cannot contain itself; use a property to refer to it",
                        )
                    on_cycle.update(cycle)
                elif id(child) not in state:
                    state[id(child)] = 1
                    stack.append((child, parts(child), 0))
        too_deep = [
            t for t in all_types if height.get(id(t), 0) > MAX_NESTING and t.name not in on_cycle
        ]
        if too_deep:
            first = next((t for t in too_deep if t.span is not None), too_deep[0])
            span = first.span or next(iter(self._decls.values())).span
            self.sink.report(
                "E0006",
                f"objects of `{first.name}` are nested more than "
                f"{MAX_NESTING} levels deep through sub-objects and groups",
                span,
                help="flatten the structure: refer with properties instead",
            )
        return on_cycle | {t.name for t in too_deep}
