"""The symbol index of a program: every declaration and every use of a name, with positions.

Built from the compiler's own phases: the AST of the program and its imports, and the type
table of `abpl.sema.types` (types, inheritance, members), which exists even when the program
has errors, so that an editor can navigate a program while it is being written.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from abpl.diagnostics import DiagnosticSink, SourceFile, Span
from abpl.sema.model import TypeInfo
from abpl.sema.types import TypeTable
from abpl.syntax import ast

KINDS = ("type", "property", "object", "group", "action", "goal", "parameter", "module")


@dataclass(eq=False)
class Symbol:
    """A declaration. Identity is the symbol: two indexes never share one."""

    kind: str  # one of KINDS
    name: str
    span: Span  # the whole declaration
    name_span: Span  # just its name
    detail: str  # the declaration's first line, e.g. `property(bool) held = False`
    parent: Symbol | None = None  # the type of a member, the action of a parameter
    doc: str = ""
    value_type: TypeInfo | None = field(default=None, repr=False)  # the type it denotes
    is_group: bool = False  # a group, or a parameter `p(T)[N]`

    @property
    def qualified(self) -> str:
        return f"{self.parent.name}.{self.name}" if self.parent else self.name


@dataclass(frozen=True)
class Ref:
    """A use of a name; `path` is the path up to and including it (`robot.arm.holding`)."""

    span: Span
    target: Symbol = field(compare=False)
    path: str = ""
    type_text: str = ""  # the declared type of that path, e.g. `Object` or `bool`


@dataclass(frozen=True)
class Scope:
    """The names visible in an action or goal body: its parameters, then the top level."""

    span: Span
    params: dict[str, Symbol]


@dataclass
class Index:
    """Declarations and uses, for every file the program loaded."""

    symbols: list[Symbol] = field(default_factory=list)
    refs: list[Ref] = field(default_factory=list)
    top: dict[str, Symbol] = field(default_factory=dict)  # top-level objects and groups
    types: dict[str, Symbol] = field(default_factory=dict)
    actions: dict[str, Symbol] = field(default_factory=dict)
    scopes: list[Scope] = field(default_factory=list)
    table: TypeTable | None = field(default=None, repr=False)

    def in_file(self, file: str) -> tuple[list[Symbol], list[Ref]]:
        return (
            [s for s in self.symbols if s.name_span.file == file],
            [r for r in self.refs if r.span.file == file],
        )

    def at(self, file: str, line: int, column: int) -> tuple[Symbol, Ref | None] | None:
        """The symbol named at a 1-based position (a declaration or a use), if any."""
        for ref in self.refs:
            if _contains(ref.span, file, line, column):
                return ref.target, ref
        for sym in self.symbols:
            if _contains(sym.name_span, file, line, column):
                return sym, None
        return None

    def uses(self, sym: Symbol) -> list[Ref]:
        return [r for r in self.refs if r.target is sym]

    def scope_at(self, file: str, line: int) -> Scope | None:
        for scope in self.scopes:
            s = scope.span
            if s.file == file and s.line <= line <= s.end_line:
                return scope
        return None

    def member_symbols(self, t: TypeInfo) -> list[Symbol]:
        """The symbols of a type's members, inherited ones included."""
        out = []
        for info in t.all_members().values():
            sym = self._by_decl.get(_key(info.span))
            if sym is not None:
                out.append(sym)
        return out

    def member_symbol(self, t: TypeInfo | None, name: str) -> Symbol | None:
        info = t.member(name) if t is not None else None
        return self._by_decl.get(_key(info.span)) if info is not None else None

    def resolve(self, names: list[str | int], scope: Scope | None) -> Symbol | None:
        """The symbol a path (names and indices) ends at, or None."""
        walk = _Walk(self, scope)
        target = None
        for i, part in enumerate(names):
            target = walk.step(part, first=i == 0)
            if walk.dead:
                return None
        return target

    def type_after(self, names: list[str | int], scope: Scope | None) -> TypeInfo | None:
        """The object type a path denotes (for completion after a `.`), or None."""
        walk = _Walk(self, scope)
        for i, part in enumerate(names):
            walk.step(part, first=i == 0)
            if walk.dead:
                return None
        return None if walk.is_group else walk.type

    _by_decl: dict[tuple, Symbol] = field(default_factory=dict, repr=False)


def _key(span: Span) -> tuple:
    return (span.file, span.line, span.column, span.end_line, span.end_column)


def _contains(span: Span, file: str, line: int, column: int) -> bool:
    if span.file != file or not span.line <= line <= span.end_line:
        return False
    if line == span.line and column < span.column:
        return False
    return not (line == span.end_line and column > span.end_column)  # the end is a hit too


class _Walk:
    """One path walked selector by selector from a scope: the type so far, group or not."""

    def __init__(self, index: Index, scope: Scope | None) -> None:
        self.index, self.scope = index, scope
        self.type: TypeInfo | None = None
        self.is_group = False
        self.dead = False
        self.type_text = ""

    def step(self, part: str | int, first: bool) -> Symbol | None:
        if first:
            sym = (self.scope.params.get(part) if self.scope else None) or self.index.top.get(part)
            if sym is None:
                self.dead = True
                return None
            self._enter(sym)
            return sym
        if isinstance(part, int):
            if not self.is_group:
                self.dead = True
            self.is_group = False
            self.type_text = self.type.name if self.type else ""
            return None
        if self.is_group or self.type is None:
            self.dead = True
            return None
        sym = self.index.member_symbol(self.type, part)
        if sym is None:
            self.dead = True
            return None
        self._enter(sym)
        return sym

    def _enter(self, sym: Symbol) -> None:
        self.type = sym.value_type
        self.is_group = sym.is_group
        if sym.kind == "property":
            self.type_text = sym.detail.split("(", 1)[1].split(")", 1)[0]
            if sym.value_type is None:  # bool: nothing to select
                self.type = None
        else:
            name = sym.value_type.name if sym.value_type else "?"
            self.type_text = f"{name}[{_size(sym)}]" if sym.is_group else name


def _size(sym: Symbol) -> str:
    m = re.search(r"\[(\d+)\]\s*$", sym.detail)
    return m.group(1) if m else ""


def build_index(items: list[ast.Item], sources: dict[str, SourceFile]) -> Index:
    """Index a program whose imports are expanded (`abpl.sema.load_program`)."""
    return _Builder(items, sources).build()


def index_recipe(recipe: ast.Recipe, blueprint: Index, source: SourceFile) -> Index:
    """Index a recipe against its blueprint: step names are actions, arguments top-level paths."""
    out = Index(
        top=blueprint.top,
        types=blueprint.types,
        actions=blueprint.actions,
        table=blueprint.table,
        _by_decl=blueprint._by_decl,
    )
    builder = _Builder([], {source.name: source})
    builder.index = out
    for step in recipe.steps:
        action = blueprint.actions.get(step.action)
        if action is not None:
            out.refs.append(
                Ref(builder.name_span(step.span, step.action, "step"), action, step.action)
            )
        for arg in step.args:
            builder.path(arg, None)
        for binding in step.bindings:
            builder.path(binding.symbol, None)
            builder.path(binding.member, None)
    return out


class _Builder:
    def __init__(self, items: list[ast.Item], sources: dict[str, SourceFile]) -> None:
        self.items = items
        self.sources = sources
        self.index = Index()
        self.table = TypeTable(DiagnosticSink())  # its diagnostics are the checker's to report
        self._module_syms: dict[str, Symbol] = {}

    def build(self) -> Index:
        table = self.table
        table.declare([i for i in self.items if isinstance(i, ast.TypeDecl)])
        table.link_parents()
        table.fill_members()
        self.index.table = table
        anonymous = {id(decl): t for t, decl in table.anonymous}
        # declarations first, so that uses anywhere (also before the declaration) resolve
        for item in self.items:
            if isinstance(item, ast.TypeDecl):
                t = table.types.get(item.name)
                sym = self.declare("type", item, item.name, f"type {item.name}", None, t)
                if item.parent:
                    sym.detail += f" : {item.parent}"
                if t is not None and t.span is item.span:
                    self.index.types[item.name] = sym
                self._members(item.members, sym, t, anonymous)
            elif isinstance(item, (ast.ObjectDecl, ast.GroupDecl)):
                if isinstance(item, ast.ObjectDecl) and item.members is not None:
                    t = table.object_decl_type(item, item.name)
                    anonymous[id(item)] = t
                sym = self._part(item, None, anonymous)
                self.index.top.setdefault(item.name, sym)
            elif isinstance(item, ast.RelationDecl):
                self._relation(item, None)
        for item in self.items:
            if isinstance(item, (ast.ActionDecl, ast.GoalDecl)):
                self._body(item)
        # uses in declarations
        for item in self.items:
            if isinstance(item, ast.TypeDecl):
                if item.parent and item.parent_span is not None:
                    self.type_ref(item.parent, item.parent_span)
                self._member_uses(item.members, table.types.get(item.name), anonymous)
            elif isinstance(item, (ast.ObjectDecl, ast.GroupDecl)):
                self._member_uses((item,), None, anonymous, top=True)
            elif isinstance(item, ast.ImportDecl):
                self._import(item)
            elif isinstance(item, (ast.RelationDecl, ast.NumberDecl)):
                for name, span in zip(item.arg_types, item.arg_spans):
                    self.type_ref(name, span)
            elif isinstance(item, ast.InitDecl):
                for entry in item.items:
                    if isinstance(entry, (ast.Fact, ast.NumberFact)):
                        self.value(entry.call, None)
                    else:
                        self.path(entry.target, None)
                        self.value(entry.value, None)
        return self.index

    # ---- declarations ----
    def declare(
        self,
        kind: str,
        node: ast.Node,
        name: str,
        detail: str,
        parent: Symbol | None,
        value_type: TypeInfo | None = None,
        is_group: bool = False,
        keyword: str | None = None,
    ) -> Symbol:
        span = node.span
        after = {"type": "type", "action": "action", "goal": "goal"}.get(kind, keyword)
        sym = Symbol(
            kind,
            name,
            span,
            self.name_span(span, name, after),
            detail,
            parent,
            self.doc_comment(span),
            value_type,
            is_group,
        )
        self.index.symbols.append(sym)
        self.index._by_decl[_key(span)] = sym
        if kind == "action":
            self.index.actions.setdefault(name, sym)
        return sym

    def _members(self, members, owner: Symbol, t: TypeInfo | None, anonymous) -> None:
        for m in members:
            if isinstance(m, ast.PropertyDecl):
                vt = self.table.types.get(m.type_name) if m.type_name != "bool" else None
                detail = f"{'static ' if m.static else ''}property({m.type_name}) {m.name}"
                if m.default is not None:
                    detail += f" = {m.default}"
                self.declare("property", m, m.name, detail, owner, vt, keyword=")")
            elif isinstance(m, ast.RelationDecl):
                self._relation(m, owner)
            else:
                self._part(m, owner, anonymous)

    def _relation(self, m: ast.RelationDecl, owner: Symbol | None) -> Symbol:
        static = "static " if m.static else ""
        detail = f"{static}relation {m.name}({', '.join(m.arg_types)})"
        return self.declare("relation", m, m.name, detail, owner, keyword="relation")

    def _part(self, decl, owner: Symbol | None, anonymous) -> Symbol:
        if isinstance(decl, ast.GroupDecl):
            t = self.table.types.get(decl.type_name)
            detail = f"group {decl.name}({decl.type_name})[{decl.size}]"
            return self.declare("group", decl, decl.name, detail, owner, t, True, "group")
        if decl.members is None:
            t = self.table.types.get(decl.type_name or "")
            detail = f"object {decl.name}({decl.type_name})"
            return self.declare("object", decl, decl.name, detail, owner, t, keyword="object")
        t = anonymous.get(id(decl))
        sym = self.declare(
            "object", decl, decl.name, f"object {decl.name} {{..}}", owner, t, keyword="object"
        )
        self._members(decl.members, sym, t, anonymous)
        return sym

    def _member_uses(self, members, owner_t: TypeInfo | None, anonymous, top=False) -> None:
        for m in members:
            if isinstance(m, ast.RelationDecl):
                for name, span in zip(m.arg_types, m.arg_spans):
                    self.type_ref(name, span)
                continue
            if isinstance(m, ast.PropertyDecl):
                if m.type_name != "bool":
                    self.type_ref(m.type_name, m.type_span)
                if isinstance(m.default, ast.Path):
                    self.path(m.default, None)
                continue
            if m.type_name is not None and m.type_span is not None:
                self.type_ref(m.type_name, m.type_span)
            if isinstance(m, ast.ObjectDecl) and m.members is not None:
                self._member_uses(m.members, anonymous.get(id(m)), anonymous)
                continue
            t = self.table.types.get(m.type_name or "")
            for init in m.inits:
                self.path(init.target, None, start=t)
                if isinstance(init.value, ast.Path):
                    self.path(init.value, None)

    def _body(self, decl: ast.ActionDecl | ast.GoalDecl) -> None:
        kind = "action" if isinstance(decl, ast.ActionDecl) else "goal"
        params = ", ".join(
            f"{p.name}({p.type_name})" + (f"[{p.count}]" if p.count is not None else "")
            for p in decl.params
        )
        sym = self.declare(kind, decl, decl.name, f"{kind} {decl.name}({params})", None)
        scope = Scope(decl.span, {})
        for p in decl.params:
            t = self.table.types.get(p.type_name)
            detail = f"{p.name}({p.type_name})" + (f"[{p.count}]" if p.count is not None else "")
            psym = self.declare("parameter", p, p.name, detail, sym, t, p.count is not None)
            psym.name_span = Span(
                p.span.file, p.span.line, p.span.column, p.span.line, p.span.column + len(p.name)
            )
            scope.params.setdefault(p.name, psym)
            self.type_ref(p.type_name, p.type_span)
        self.index.scopes.append(scope)
        stmts = list(decl.pre + decl.post if isinstance(decl, ast.ActionDecl) else decl.body)
        while stmts:
            stmt = stmts.pop(0)
            if isinstance(stmt, ast.Quantified):
                if stmt.type_name is not None and stmt.type_span is not None:
                    self.type_ref(stmt.type_name, stmt.type_span)
                if stmt.group is not None:
                    self.path(stmt.group, scope)
                stmts[:0] = stmt.body
            elif isinstance(stmt, ast.Assign):
                self.value(stmt.target, scope)
                self.value(stmt.value, scope)
            else:
                self.cond(stmt.cond, scope)

    def cond(self, c, scope: Scope) -> None:
        stack = [c]
        while stack:  # iterative: conditions nest up to the parser's depth limit
            c = stack.pop()
            if isinstance(c, ast.Compare):
                self.value(c.left, scope)
                self.value(c.right, scope)
            elif isinstance(c, ast.Truth):
                self.value(c.value, scope)
            elif isinstance(c, ast.Not):
                stack.append(c.operand)
            elif isinstance(c, (ast.And, ast.Or)):
                stack.extend(reversed(c.operands))

    def value(self, v, scope: Scope | None) -> None:
        if isinstance(v, ast.Path):
            self.path(v, scope)
        elif isinstance(v, ast.Call):
            if v.target.selectors:  # `x.rel(...)`: the object's path
                self.path(ast.Path(v.target.span, v.target.root, v.target.selectors[:-1]), scope)
            for a in v.args:
                self.value(a, scope)

    # ---- uses ----
    def path(self, p: ast.Path, scope: Scope | None, start: TypeInfo | None = None) -> None:
        """Record the uses along a path; `start` walks it from a type (an init's target)."""
        walk = _Walk(self.index, scope)
        text = p.root
        if start is not None:
            walk.type = start
            steps = [ast.Field(p.root_span, p.root), *p.selectors]
        else:
            sym = walk.step(p.root, first=True)
            if sym is None:
                return
            self.index.refs.append(Ref(p.root_span, sym, text, walk.type_text))
            steps = list(p.selectors)
        for sel in steps:
            if isinstance(sel, ast.Index):
                walk.step(sel.index, first=False)
                text += f"[{sel.index}]"
                if walk.dead:
                    return
                continue
            sym = walk.step(sel.name, first=False)
            text = f"{text}.{sel.name}" if text else sel.name
            if sym is None:
                return
            self.index.refs.append(Ref(sel.span, sym, text, walk.type_text))

    def type_ref(self, name: str, span: Span) -> None:
        sym = self.index.types.get(name)
        if sym is not None:
            self.index.refs.append(Ref(span, sym, name, name))

    def _import(self, item: ast.ImportDecl) -> None:
        target = None
        for name in self.sources:
            stem = name.replace("\\", "/").rsplit("/", 1)[-1]
            if (item.is_file and name.replace("\\", "/").endswith(item.target)) or (
                not item.is_file and stem == f"{item.target}.abpl"
            ):
                target = name
                break
        if target is None:
            return
        sym = self._module_syms.get(target)
        if sym is None:
            head = Span(target, 1, 1, 1, 1)
            sym = Symbol("module", item.target, head, head, f"import {item.target}")
            sym.doc = self.doc_comment(Span(target, 1, 1, 1, 1), header=True)
            self._module_syms[target] = sym
            self.index.symbols.append(sym)
        s = item.span
        self.index.refs.append(
            Ref(self.name_span(s, item.target.strip('"'), "import"), sym, item.target)
        )

    # ---- text around a declaration ----
    def name_span(self, span: Span, name: str, after: str | None) -> Span:
        """Where `name` is written in the declaration at `span` (after its keyword)."""
        src = self.sources.get(span.file)
        text = src.line_text(span.line) if src else ""
        start = span.column - 1
        if after:
            k = text.find(after, start)
            if k >= 0:
                start = k + len(after)
        m = re.compile(rf"(?<![\w]){re.escape(name)}(?![\w])").search(text, start)
        col = m.start() + 1 if m else span.column
        return Span(span.file, span.line, col, span.line, col + len(name))

    def doc_comment(self, span: Span, header: bool = False) -> str:
        """The `//` comments on the lines just above a declaration and at the end of its line."""
        src = self.sources.get(span.file)
        if src is None:
            return ""
        lines = src.text.split("\n")
        out: list[str] = []
        if header:
            for line in lines:
                if not line.strip().startswith("//"):
                    break
                out.append(line.strip()[2:].strip())
            return "\n".join(out)
        i = span.line - 2
        while 0 <= i < len(lines) and lines[i].strip().startswith("//"):
            out.insert(0, lines[i].strip()[2:].strip())
            i -= 1
        if i < 0:  # a block that opens the file is the file's header, not this declaration's
            out = []
        own = lines[span.line - 1] if 0 < span.line <= len(lines) else ""
        if "//" in own and not own.strip().startswith("//"):
            out.append(own.split("//", 1)[1].strip())
        return "\n".join(out)
