"""Relations and `init` blocks: top-level relation declarations, initial facts, and
per-member initial values given with concrete global paths."""

from __future__ import annotations

from dataclasses import dataclass, field

from abpl.diagnostics import DiagnosticSink, Label
from abpl.sema.instances import Instantiator
from abpl.sema.model import Instance, NumberInfo, PropertyInfo, RelationInfo, TypeInfo
from abpl.sema.types import TypeTable, first_of_each
from abpl.syntax import ast


def declare_relations(
    items: list[ast.Item], table: TypeTable, sink: DiagnosticSink
) -> dict[str, RelationInfo]:
    """The top-level relations by name (E0208 for a name declared twice)."""
    out: dict[str, RelationInfo] = {}
    decls = [item for item in items if isinstance(item, ast.RelationDecl)]
    for item in first_of_each(decls, sink, "E0208", _twice):
        info = table.relation_info(item, None)
        if info is not None:
            out[item.name] = info
    return out


def declare_numbers(
    items: list[ast.Item], table: TypeTable, sink: DiagnosticSink, taken: dict
) -> dict[str, NumberInfo]:
    """The `static number` declarations by name (E0208 for a name of a relation or number
    declared before)."""
    out: dict[str, NumberInfo] = {}
    decls = [item for item in items if isinstance(item, ast.NumberDecl)]
    first = {name: rel for name, rel in taken.items()}  # a relation's name is taken too
    for item in first_of_each(decls, sink, "E0208", _twice, first):
        types = [table.object_type_named(n, sp) for n, sp in zip(item.arg_types, item.arg_spans)]
        if all(t is not None for t in types):
            out[item.name] = NumberInfo(item.name, tuple(types), item.span)
    return out


def _twice(decl) -> str:
    kind = "relation" if isinstance(decl, ast.RelationDecl) else "number"
    return f"{kind} `{decl.name}` is declared twice"


def member_relations(table: TypeTable) -> dict[str, RelationInfo]:
    """Relations declared in types, by `Type.name`."""
    out: dict[str, RelationInfo] = {}
    for t in list(table.types.values()) + [a for a, _ in table.anonymous]:
        for m in t.members.values():
            if isinstance(m, RelationInfo):
                out[m.label] = m
    return out


def arity_ok(rel: RelationInfo | NumberInfo, given: int, span, sink: DiagnosticSink) -> bool:
    """E0310 unless `given` arguments is what the relation or number takes (a member
    relation's owner is not an argument of its calls)."""
    want = len(rel.arg_types) - (1 if _owned(rel) else 0)
    if given == want:
        return True
    sink.report(
        "E0310",
        f"{_kind(rel)} `{rel.label}` takes {want} argument{'s' if want != 1 else ''}, not {given}",
        span,
    )
    return False


def arg_type_ok(
    rel: RelationInfo | NumberInfo,
    i: int,
    got: TypeInfo,
    span,
    sink: DiagnosticSink,
    *,
    either_way: bool = False,
) -> bool:
    """E0310 unless argument `i` (counting a member relation's owner) of type `got` fits
    the declared type; `either_way` also accepts a supertype (a parameter that may be
    bound to a fitting object, as a cost's)."""
    want = rel.arg_types[i]
    if got.is_subtype_of(want) or (either_way and want.is_subtype_of(got)):
        return True
    shown = i + (0 if _owned(rel) else 1)
    sink.report(
        "E0310",
        f"argument {shown} of {_kind(rel)} `{rel.label}` is a `{want.name}`, not a `{got.name}`",
        span,
    )
    return False


def _owned(rel: RelationInfo | NumberInfo) -> bool:
    return isinstance(rel, RelationInfo) and rel.owner is not None


def _kind(rel: RelationInfo | NumberInfo) -> str:
    return "relation" if isinstance(rel, RelationInfo) else "number"


@dataclass
class InitBlocks:
    """Applies the top-level `init { ... }` blocks after every object has its values."""

    inst: Instantiator
    relations: dict[str, RelationInfo]
    sink: DiagnosticSink
    numbers: dict[str, NumberInfo] = field(default_factory=dict)
    number_values: dict[tuple[int, tuple[str, ...]], int] = field(default_factory=dict)
    facts: set[tuple[int, tuple[str, ...]]] = field(default_factory=set)
    distinguished: set[str] = field(default_factory=set)
    _given: dict[tuple[str, str], ast.Init] = field(default_factory=dict)

    def apply(self, items: list[ast.Item]) -> None:
        for item in items:
            if isinstance(item, ast.InitDecl):
                for entry in item.items:
                    if isinstance(entry, ast.Fact):
                        self.fact(entry.call)
                    elif isinstance(entry, ast.NumberFact):
                        self.number(entry)
                    else:
                        self.value(entry)

    def fact(self, call: ast.Call) -> None:
        found = self.relation(call.target)
        if found is None:
            return
        rel, owner = found
        if not arity_ok(rel, len(call.args), call.span, self.sink):
            return
        args: list[Instance] = [owner] if owner is not None else []
        for a in call.args:
            if not isinstance(a, ast.Path):
                self.sink.report("E0310", f"a fact's arguments name objects, not `{a}`", a.span)
                return
            obj = self.inst.resolve_concrete(a, want="object")
            if obj is None:
                return
            if not arg_type_ok(rel, len(args), obj.type, a.span, self.sink):
                return
            args.append(obj)
        for a in args:
            self._note(a)
        self.facts.add((id(rel), tuple(a.path for a in args)))

    def number(self, entry: ast.NumberFact) -> None:
        call = entry.call
        num = self.numbers.get(call.target.root) if not call.target.selectors else None
        if num is None:
            self.sink.report("E0106", f"undefined number `{call.target}`", call.target.span)
            return
        if not arity_ok(num, len(call.args), call.span, self.sink):
            return
        paths: list[str] = []
        for i, a in enumerate(call.args):
            obj = self.inst.resolve_concrete(a, "object") if isinstance(a, ast.Path) else None
            if obj is None:
                if not isinstance(a, ast.Path):
                    self.sink.report("E0310", f"`{a}` is not an object", a.span)
                return
            if not arg_type_ok(num, i, obj.type, a.span, self.sink):
                return
            paths.append(obj.path)
        key = (id(num), tuple(paths))
        if key in self.number_values:
            self.sink.report("E0407", f"`{call}` is given two values", entry.span)
            return
        self.number_values[key] = entry.value

    def relation(self, target: ast.Path) -> tuple[RelationInfo, Instance | None] | None:
        """The relation a call applies, and the object it is applied to (a member relation)."""
        if not target.selectors:
            rel = self.relations.get(target.root)
            if rel is None:
                self.sink.report("E0106", f"undefined relation `{target.root}`", target.span)
            return (rel, None) if rel is not None else None
        last = target.selectors[-1]
        if not isinstance(last, ast.Field):
            self.sink.report("E0310", f"`{target}` is not a relation", target.span)
            return None
        base = ast.Path(target.span, target.root, target.selectors[:-1])
        owner = self.inst.resolve_concrete(base, want="object")
        if owner is None:
            return None
        rel = owner.type.member(last.name)
        if not isinstance(rel, RelationInfo):
            self.sink.report(
                "E0106", f"`{owner.type.name}` has no relation `{last.name}`", last.span
            )
            return None
        return rel, owner

    def value(self, init: ast.Init) -> None:
        path = init.target
        last = path.selectors[-1] if path.selectors else None
        if not isinstance(last, ast.Field):
            self.sink.report(
                "E0401",
                f"cannot assign to `{path}`: only properties have initial values",
                path.span,
            )
            return
        base = ast.Path(path.span, path.root, path.selectors[:-1])
        owner = self.inst.resolve_concrete(base, want="object")
        if owner is None:
            return
        prop = owner.type.member(last.name)
        if not isinstance(prop, PropertyInfo):
            if prop is None:
                self.sink.report(
                    "E0103", f"`{owner.type.name}` has no property `{last.name}`", last.span
                )
            else:
                self.sink.report(
                    "E0401", f"cannot assign to `{path}`: it is not a property", path.span
                )
            return
        key = (owner.path, prop.name)
        if key in self._given:
            self.sink.report(
                "E0407",
                f"`{path}` is given two initial values",
                init.span,
                labels=(Label(self._given[key].span, "first given here"),),
            )
            return
        self._given[key] = init
        ok, value = self.inst.value_for(prop, init.value)
        if ok:
            owner.values[prop.name] = value
            self._note(owner)
            if isinstance(value, Instance):
                self._note(value)

    def _note(self, inst: Instance) -> None:
        """A group member named here leaves its group's interchangeable class."""
        node: Instance | None = inst
        while node is not None:
            if node.group is not None:
                self.distinguished.add(node.path)
            node = node.parent
