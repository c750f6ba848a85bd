"""The ABPL blueprint of an assembly, in the form of Listing 2 of the paper.

The blueprint declares robots and attachment spots (the prelude, which `import assembly;`
will provide once the standard library has it), a type per part type with its hole spots,
the parts and robots, a `pick_up_<part>` action per part type that gets placed, an
`attach_<part>_to_<partners>` action per kind of mating the preplanner found, and a team
action `flip_<root>` whose preconditions are all the joins found; its effect is the goal.
The search's placement order is a plan: `witness_recipe` writes it out (Listing 3's form).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from ikeabot.blueprint.abpl_ir import (
    Action,
    Assignment,
    Blueprint,
    Condition,
    Goal,
    GroupDecl,
    ObjectDecl,
    Param,
    Property,
    TypeDecl,
    format_blueprint,
)
from ikeabot.blueprint.structure import PartSymbols, part_symbols
from ikeabot.preplan.model import Assembly, Join

ROBOT, SPOT = "Robot", "AttachmentSpot"


def prelude_types() -> tuple[TypeDecl, ...]:
    """Robots with an arm that holds one thing, and spots that record what they attach to."""
    arm = ObjectDecl("arm", None, (Property("Object", "holding", "None"),))
    return (
        TypeDecl(ROBOT, (arm,)),
        TypeDecl(SPOT, (Property("Object", "attached_to", "None"),)),
    )


@dataclass(frozen=True)
class RecipeStep:
    """One step of a recipe: `step name(args) where symbol = object, ...;`."""

    action: str
    args: tuple[str, ...]
    bindings: tuple[tuple[str, str], ...] = ()

    def text(self) -> str:
        where = (
            " where " + ", ".join(f"{s} = {o}" for s, o in self.bindings) if self.bindings else ""
        )
        return f"step {self.action}({', '.join(self.args)}){where};"


@dataclass(frozen=True)
class _Attach:
    action: Action
    detail: str
    step: tuple[tuple[str, ...], tuple[tuple[str, str], ...]]


@dataclass(frozen=True)
class _Scope:
    """How one action names the parts it takes: a reference per part instance."""

    refs: dict[str, str]
    params: tuple[Param, ...]


class _Builder:
    def __init__(self, assembly: Assembly, robots: int) -> None:
        self.assembly = assembly
        self.robots = robots
        self.symbols = part_symbols(assembly)
        self.type_of = {p.name: p.type for p in assembly.parts}
        self.index_of = {p.name: p.index for p in assembly.parts}
        self.root = assembly.frame
        self.root_type = self.type_of[self.root]
        self.action_names: set[str] = set()

    def sym(self, part: str) -> PartSymbols:
        return self.symbols[self.type_of[part]]

    def hole_ref(self, part_ref: str, part: str, hole: int, rank: int | None = None) -> str:
        slot, own_rank = self.sym(part).slot_of(hole)
        return f"{part_ref}.{slot.ref(own_rank if rank is None else rank)}"

    # ---- declarations ----

    def types(self) -> tuple[TypeDecl, ...]:
        decls = []
        for sym in self.symbols.values():
            members: list[Property | ObjectDecl | GroupDecl] = [
                GroupDecl(slot.member, SPOT, len(slot.holes))
                if slot.grouped
                else ObjectDecl(slot.member, SPOT)
                for slot in sym.slots
            ]
            if sym.part == self.root_type:
                members.append(Property("bool", "upside_down", "True"))
            decls.append(TypeDecl(sym.type_name, tuple(members)))
        return tuple(decls)

    def objects(self) -> tuple[ObjectDecl | GroupDecl, ...]:
        objects: list[ObjectDecl | GroupDecl] = [
            ObjectDecl(sym.part, sym.type_name)
            if sym.count == 1
            else GroupDecl(sym.part, sym.type_name, sym.count)
            for sym in self.symbols.values()
        ]
        objects.append(GroupDecl("robot", ROBOT, self.robots))
        return tuple(objects)

    # ---- actions ----

    def unique(self, name: str) -> str:
        """`name`, or `name_2`, `name_3`, ... if an action already has it."""
        candidate, suffix = name, 2
        while candidate in self.action_names:
            candidate, suffix = f"{name}_{suffix}", suffix + 1
        self.action_names.add(candidate)
        return candidate

    def pick_up(self, part_type: str) -> Action:
        sym = self.symbols[part_type]
        pre = [Condition("robot.arm.holding", "None")]
        for slot in sym.slots:
            for rank in range(len(slot.holes)):
                pre.append(Condition(f"{sym.part}.{slot.ref(rank)}.attached_to", "None"))
        return Action(
            self.unique(f"pick_up_{sym.part}"),
            (Param("robot", ROBOT), Param(sym.part, sym.type_name)),
            tuple(pre),
            (Assignment("robot.arm.holding", sym.part),),
        )

    def scope(self, parts: list[str]) -> _Scope:
        """Parameters binding `parts` (distinct instances, first the moved one) by type."""
        by_type: dict[str, list[str]] = {}
        for part in parts:
            by_type.setdefault(self.type_of[part], []).append(part)
        refs: dict[str, str] = {}
        params: list[Param] = [Param("robot", ROBOT)]
        for part_type, members in by_type.items():
            sym = self.symbols[part_type]
            if len(members) == 1:
                refs[members[0]] = sym.part
                params.append(Param(sym.part, sym.type_name))
            else:
                refs.update({m: f"{sym.part}[{k}]" for k, m in enumerate(members)})
                params.append(Param(sym.part, sym.type_name, len(members)))
        return _Scope(refs, tuple(params))

    def attach(self, moved: str, joins: list[Join]) -> _Attach:
        """The attach action for one mating, with the step that performs it."""
        joins = sorted(joins, key=lambda j: (j.b.hole, j.b.end))
        partners: list[str] = []
        for join in joins:
            if join.a.part not in partners:
                partners.append(join.a.part)
        scope = self.scope([moved, *partners])
        ranks: dict[tuple[str, str], int] = {}
        bindings: list[tuple[str, str]] = []

        def ref(part: str, hole: int) -> str:
            slot, own_rank = self.sym(part).slot_of(hole)
            key = (scope.refs[part], slot.member)
            rank = ranks.get(key, 0)
            ranks[key] = rank + 1
            symbol = self.hole_ref(scope.refs[part], part, hole, rank)
            if slot.grouped:
                bindings.append(
                    (symbol, self.hole_ref(self.global_ref(part), part, hole, own_rank))
                )
            return symbol

        pairs = [(ref(j.a.part, j.a.hole), ref(j.b.part, j.b.hole)) for j in joins]
        pre = [Condition("robot.arm.holding", scope.refs[moved])]
        pre.extend(Condition(f"{base}.attached_to", "None") for base, _ in pairs)
        # Implied by the pick-up, but stating it tells the compiler every old value.
        pre.extend(Condition(f"{own}.attached_to", "None") for _, own in pairs)
        post = [Assignment("robot.arm.holding", "None")]
        for base, own in pairs:
            post.append(Assignment(f"{base}.attached_to", own))
            post.append(Assignment(f"{own}.attached_to", base))
        partner_types = list(dict.fromkeys(self.type_of[p] for p in partners))
        name = f"attach_{self.type_of[moved]}_to_{'_and_'.join(partner_types)}"
        detail = "_".join(
            base.split(".", 1)[1].replace("[", "").replace("]", "") for base, _ in pairs
        )
        members = [
            (symbol, self.global_ref(part))
            for part, symbol in scope.refs.items()
            if symbol.endswith("]")
        ]
        args = ["robot[0]"]
        for param in scope.params[1:]:
            if param.count is None:
                args.append(
                    next(self.global_ref(p) for p, s in scope.refs.items() if s == param.name)
                )
            else:
                args.append(param.name)
        step = (tuple(args), tuple(members + bindings))
        return _Attach(Action(name, scope.params, tuple(pre), tuple(post)), detail, step)

    def global_ref(self, part: str) -> str:
        return self.sym(part).instance_ref(self.index_of[part])

    def team(self) -> tuple[Action, RecipeStep]:
        params: list[Param] = [Param("robot", ROBOT, self.robots)]
        for sym in self.symbols.values():
            params.append(Param(sym.part, sym.type_name, sym.count if sym.count > 1 else None))
        pre = []
        bindings: list[tuple[str, str]] = [
            (f"robot[{k}]", f"robot[{k}]") for k in range(self.robots)
        ]
        for sym in self.symbols.values():
            if sym.count > 1:
                bindings.extend(
                    (sym.instance_ref(k), sym.instance_ref(k)) for k in range(sym.count)
                )
        for join in self.assembly.joins:
            own = self.hole_ref(self.global_ref(join.b.part), join.b.part, join.b.hole)
            base = self.hole_ref(self.global_ref(join.a.part), join.a.part, join.a.hole)
            pre.append(Condition(f"{own}.attached_to", base))
            for part, hole, text in (
                (join.b.part, join.b.hole, own),
                (join.a.part, join.a.hole, base),
            ):
                if self.sym(part).slot_of(hole)[0].grouped:
                    bindings.append((text, text))
        root = self.global_ref(self.root)
        pre.append(Condition(f"{root}.upside_down", "True"))
        action = Action(
            self.unique(f"flip_{self.root_type}"),
            tuple(params),
            tuple(pre),
            (Assignment(f"{root}.upside_down", "False"),),
        )
        args = ["robot", *(sym.part for sym in self.symbols.values())]
        return action, RecipeStep(action.name, tuple(args), tuple(bindings))

    def pick_up_step(self, action: Action, part: str) -> RecipeStep:
        sym = self.sym(part)
        bindings = []
        for slot in sym.slots:
            if slot.grouped:
                bindings.extend(
                    (f"{sym.part}.{slot.ref(r)}", f"{self.global_ref(part)}.{slot.ref(r)}")
                    for r in range(len(slot.holes))
                )
        return RecipeStep(action.name, ("robot[0]", self.global_ref(part)), tuple(bindings))

    def build(self) -> tuple[tuple[Action, ...], tuple[RecipeStep, ...]]:
        """Every action of the blueprint, and a recipe reaching the goal with them."""
        placed_types = [self.type_of[m.part] for m in self.assembly.matings[1:]]
        pick_ups = {t: self.pick_up(t) for t in self.symbols if t in placed_types}
        actions = list(pick_ups.values())
        joins = self.assembly.joins
        attaches = [
            (m.part, self.attach(m.part, [joins[k] for k in m.joins]))
            for m in self.assembly.matings[1:]
        ]
        kinds: dict[tuple[object, ...], _Attach] = {}
        for _part, attach in attaches:
            kinds.setdefault((attach.action.params, attach.action.pre, attach.action.post), attach)
        # Kinds of mating that share a name are told apart by the spots they fill.
        base_names = Counter(attach.action.name for attach in kinds.values())
        named: dict[tuple[object, ...], Action] = {}
        for key, attach in kinds.items():
            action = attach.action
            name = (
                action.name if base_names[action.name] == 1 else f"{action.name}_at_{attach.detail}"
            )
            named[key] = Action(self.unique(name), action.params, action.pre, action.post)
            actions.append(named[key])
        steps: list[RecipeStep] = []
        for part, attach in attaches:
            key = (attach.action.params, attach.action.pre, attach.action.post)
            steps.append(self.pick_up_step(pick_ups[self.type_of[part]], part))
            steps.append(RecipeStep(named[key].name, *attach.step))
        team, team_step = self.team()
        actions.append(team)
        steps.append(team_step)
        return tuple(actions), tuple(steps)

    def goal(self) -> Goal:
        sym = self.symbols[self.root_type]
        return Goal(
            "assembly",
            (Param(sym.part, sym.type_name),),
            (Condition(f"{sym.part}.upside_down", "False"),),
        )


def build_blueprint(
    assembly: Assembly, *, robots: int = 2, import_assembly: bool = False
) -> Blueprint:
    """The blueprint of `assembly` as a model; `import_assembly` takes the prelude from the stdlib."""
    builder = _Builder(assembly, robots)
    actions, _steps = builder.build()
    header = (
        f"Blueprint of {assembly.kit.path.name}, generated by the IkeaBot geometric preplanner:",
        f"{len(assembly.parts)} parts, {len(assembly.joins)} joins, score {assembly.score:g}.",
    )
    return Blueprint(
        header,
        ("assembly",) if import_assembly else (),
        (() if import_assembly else prelude_types()) + builder.types(),
        builder.objects(),
        actions,
        (builder.goal(),),
    )


def generate_abpl(assembly: Assembly, *, robots: int = 2, import_assembly: bool = False) -> str:
    """ABPL text of the blueprint of `assembly`."""
    return format_blueprint(
        build_blueprint(assembly, robots=robots, import_assembly=import_assembly)
    )


def witness_recipe(assembly: Assembly, *, robots: int = 2) -> str:
    """A recipe for the blueprint: parts picked up and attached in the order they were placed."""
    _actions, steps = _Builder(assembly, robots).build()
    return "".join(step.text() + "\n" for step in steps)
