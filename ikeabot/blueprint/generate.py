"""The ABPL blueprint of an assembly, on the standard library's assembly model.

The blueprint imports `assembly` (stdlib/assembly.abpl) and declares, from the joins found:
a type per part type (`type TableTop : Base { group hole(Hole)[4]{} }`, `type Leg : Insert {}`;
see `structure`), the parts and the robots (`object deliverer(DeliveryRobot){}`, ...), and the
team action `flip_<first part>` (`flip_table` for a `table_top`) whose preconditions are every
join found, every placed part fastened and two robots' arms empty; its effect is the goal.
Every part is fetched and handed over by the library's `pick_up` and `hand_off`. Inserts are
placed by the library's `place`, held to the holes the blueprint joins them to by a `Fit`
object the hole and the insert's end share (`leg_fit`), and fastened by `screw` or, for a
dowel, `press_fit` (`fasteners.fastener_kind`). Parts placed through several joins at once get
their own actions, in the library's style: `place_<part>_on_<partners>` (one per kind of
mating found, naming every spot it fills) and `press_fit_<part>` and/or `screw_<part>`.
The search's placement order is a plan: `witness_recipe` writes it out (Listing 3's form).
`generate(..., base_last=True)` writes the floor build's blueprint instead, the base part set
on last (`ikeabot.blueprint.base_last`: `stand_<part>` for a part joined to nothing before it).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass, replace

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
from ikeabot.blueprint.base_last import base_last_order
from ikeabot.blueprint.durations import seconds_of_kind
from ikeabot.blueprint.fasteners import FastenerKind, fastener_kind
from ikeabot.blueprint.lift import team_carried
from ikeabot.blueprint.robots import (
    ASSEMBLY,
    DEFAULT_ROBOTS,
    DELIVERY,
    RobotDecl,
    robot_problem,
)
from ikeabot.blueprint.structure import (
    END,
    STDLIB_ACTIONS,
    PartSymbols,
    part_symbols,
)
from ikeabot.blueprint.team_carry import (
    carry_action,
    carry_name,
    slide_action,
    slide_name,
    team_bindings,
)
from ikeabot.blueprint.upright import turned_over
from ikeabot.preplan.model import Assembly, HoleRef, Join

HOLE, ROBOT, FIT = "Hole", "Robot", "Fit"
TEAM_ROBOTS = 2  # the flip takes two robots
#: The floor build's flag of a part stood or placed (what goes onto it waits for it).
IN_PLACE = "in_place"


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
class _Place:
    """A place action for one mating, the spots it fills, and the step that performs it."""

    action: Action
    detail: str
    args: tuple[str, ...]
    bindings: tuple[tuple[str, str], ...]
    refs: tuple[tuple[str, str], ...] = ()  # part -> its symbol in the action

    @property
    def key(self) -> tuple[object, ...]:
        return (self.action.params, self.action.pre, self.action.post)


@dataclass(frozen=True)
class _Scope:
    """How one action names the parts it takes: a reference per part instance."""

    refs: dict[str, str]
    params: tuple[Param, ...]


def team_action_name(root_part: str) -> str:
    """`flip_<root>`, a trailing `_top` dropped: the Lack's `table_top` gives `flip_table`."""
    stem = root_part[: -len("_top")] if root_part.endswith("_top") else root_part
    return f"flip_{stem}"


class _Builder:
    def __init__(
        self,
        assembly: Assembly,
        robots: Sequence[RobotDecl],
        slid: frozenset[str] = frozenset(),
        base_last: bool = False,
    ) -> None:
        problem = robot_problem(robots, (part.name for part in assembly.kit.parts))
        if problem is not None:
            raise ValueError(problem)
        self.assembly = assembly
        self.robots = tuple(robots)
        self.deliverer = next(r.name for r in robots if r.type == DELIVERY)
        self.assembler = next(r.name for r in robots if r.type == ASSEMBLY)
        self.symbols = part_symbols(assembly)
        self.type_of = {p.name: p.type for p in assembly.parts}
        self.index_of = {p.name: p.index for p in assembly.parts}
        self.root = assembly.frame
        self.root_type = self.type_of[self.root]
        self.action_names: set[str] = set(STDLIB_ACTIONS)
        self.kinds: dict[str, str] = {}  # blueprint action -> the library skill it is
        self.fastening = self._fastening()
        self.fits = self._fits()
        # Part types one arm cannot lift (their simulated mass and grasp, ikeabot.blueprint.lift)
        self.heavy = team_carried(assembly)
        # Heavy part types one robot slides along the platform (`ikeabot.blueprint.sliding`)
        self.slid = frozenset(slid) & self.heavy
        self.pair = (self.deliverer, self.assembler)  # the robots of a team step
        # The floor build: the base part set on last (`ikeabot.blueprint.base_last`)
        self.floor = base_last_order(assembly) if base_last else None
        if self.floor is not None:
            self.heavy |= self.floor.heavy
            insert = next(
                (p.name for p in assembly.parts if self.sym(p.name).kind == "insert"), None
            )
            if insert is not None:
                raise ValueError(
                    "a base-last blueprint places parts through their holes only: "
                    f"`{insert}` is joined by its end (an insert)"
                )

    def _fastening(self) -> dict[str, tuple[FastenerKind, ...]]:
        """Per part type, how the joins placing its parts are fastened (press-fits first);
        a fastener of unknown kind counts as screwed (the demo refuses it before simulating)."""
        kit, joins = self.assembly.kit, self.assembly.joins
        kinds: dict[str, set[FastenerKind]] = {}
        for mating in self.assembly.matings[1:]:
            found = kinds.setdefault(self.type_of[mating.part], set())
            for k in mating.joins:
                found.add(fastener_kind(kit, joins[k].fastener) or "screw")
        order: tuple[FastenerKind, ...] = ("press_fit", "screw")
        return {t: tuple(k for k in order if k in found) for t, found in kinds.items()}

    def _fits(self) -> tuple[dict[str, str], dict[tuple[str, int], str]]:
        """The `Fit` object of every Insert type, and of every (part type, hole) that takes
        inserts of one type only: `place` puts an insert into a hole of its own fit."""
        taken = {p.name for p in self.assembly.kit.parts} | {r.name for r in self.robots}
        names: dict[str, str] = {}
        holes: dict[tuple[str, int], set[str]] = {}
        for join in self.assembly.joins:
            sym = self.sym(join.b.part)
            if sym.kind != "insert" or join.b.hole != sym.end:
                continue
            if sym.part not in names:
                name = f"{sym.part}_fit"
                while name in taken:
                    name += "_"
                taken.add(name)
                names[sym.part] = name
            holes.setdefault((self.type_of[join.a.part], join.a.hole), set()).add(names[sym.part])
        return names, {key: next(iter(f)) for key, f in holes.items() if len(f) == 1}

    def sym(self, part: str) -> PartSymbols:
        return self.symbols[self.type_of[part]]

    def global_ref(self, part: str) -> str:
        return self.sym(part).instance_ref(self.index_of[part])

    def spot(self, ref: HoleRef) -> str:
        """The global path of a join end's spot."""
        return f"{self.global_ref(ref.part)}.{self.sym(ref.part).spot(ref.hole)}"

    def unique(self, name: str) -> str:
        """`name`, or `name_2`, `name_3`, ... if an action already has it."""
        candidate, suffix = name, 2
        while candidate in self.action_names:
            candidate, suffix = f"{name}_{suffix}", suffix + 1
        self.action_names.add(candidate)
        return candidate

    # ---- declarations ----

    def types(self) -> tuple[TypeDecl, ...]:
        decls = []
        for sym in self.symbols.values():
            members: list[Property | ObjectDecl | GroupDecl] = [
                GroupDecl(slot.member, HOLE, len(slot.holes))
                if slot.grouped
                else ObjectDecl(slot.member, HOLE)
                for slot in sym.slots
            ]
            if self.floor is not None and any(
                t == sym.part and p != self.root for p, t in self.type_of.items()
            ):
                members.append(Property("bool", IN_PLACE, "False"))
            if sym.own_actions:  # as the library's Screw end has
                members.append(Property("bool", "fastened", "False"))
                if len(self.fastening.get(sym.part, ())) > 1:  # dowels in, then bolts
                    members.append(Property("bool", "pressed", "False"))
            decls.append(TypeDecl(sym.type_name, tuple(members), sym.parent))
        return tuple(decls)

    def inits(self, sym: PartSymbols) -> tuple[tuple[str, str], ...]:
        """Initial values of a part's spots: the fits of its holes and of an insert's end."""
        ends, hole_fits = self.fits
        out: list[tuple[str, str]] = [("heavy", "True")] if sym.part in self.heavy else []
        if sym.kind == "insert":
            out.append((f"{END}.fits", ends[sym.part]))
            if self.fastening.get(sym.part) == ("press_fit",):
                out.append((f"{END}.press", "True"))
        for slot in sym.slots:
            for rank, hole in enumerate(slot.holes):
                fit = hole_fits.get((sym.part, hole))
                if fit is not None:
                    out.append((f"{slot.ref(rank)}.fits", fit))
        return tuple(out)

    def objects(self) -> tuple[ObjectDecl | GroupDecl, ...]:
        objects: list[ObjectDecl | GroupDecl] = [
            ObjectDecl(name, FIT) for name in dict.fromkeys(self.fits[0].values())
        ]
        objects.extend(
            ObjectDecl(sym.part, sym.type_name, inits=self.inits(sym))
            if sym.count == 1
            else GroupDecl(sym.part, sym.type_name, sym.count, self.inits(sym))
            for sym in self.symbols.values()
        )
        objects.extend(ObjectDecl(robot.name, robot.type) for robot in self.robots)
        return tuple(objects)

    # ---- the actions of parts placed through several joins ----

    def end_spots(self, sym: PartSymbols, part_ref: str, instance: str) -> list[tuple[str, str]]:
        """(symbolic spot in an action on `part_ref`, the spot of `instance`) per end of `sym`."""
        ranks: Counter[str] = Counter()
        spots = []
        for hole in sym.ends:
            slot, own_rank = sym.slot_of(hole)
            rank = ranks[slot.member]
            ranks[slot.member] += 1
            spots.append((f"{part_ref}.{slot.ref(rank)}", f"{instance}.{slot.ref(own_rank)}"))
        return spots

    def grouped(self, spots: list[tuple[str, str]]) -> tuple[tuple[str, str], ...]:
        """The recipe bindings of symbolic spots (those in a group)."""
        return tuple((symbolic, actual) for symbolic, actual in spots if symbolic.endswith("]"))

    def fasten(self, sym: PartSymbols, kind: FastenerKind) -> Action:
        """`screw_<part>` (holding the tool) or `press_fit_<part>` (hand empty): every end
        joined, then fastened; with both kinds the dowels are pressed (`pressed`) first."""
        both = len(self.fastening.get(sym.part, ())) > 1
        holding = "robot.torq" if kind == "screw" else "None"
        pre = [Condition("robot.arm.holding", holding)]
        pre.extend(
            Condition(f"{spot}.attached_to", "None", "!=")
            for spot, _ in self.end_spots(sym, "part", "part")
        )
        flag = "pressed" if both and kind == "press_fit" else "fastened"
        if both and kind == "screw":
            pre.append(Condition("part.pressed", op=""))
        pre.append(Condition(f"part.{flag}", "False"))
        return Action(
            self.unique(f"{kind}_{sym.part}"),
            (Param("robot", ASSEMBLY), Param("part", sym.type_name)),
            tuple(pre),
            (Assignment(f"part.{flag}", "True"),),
        )

    def scope(self, parts: list[str]) -> _Scope:
        """Parameters binding `parts` (distinct instances, first the moved one) by type."""
        by_type: dict[str, list[str]] = {}
        for part in parts:
            by_type.setdefault(self.type_of[part], []).append(part)
        refs: dict[str, str] = {}
        params: list[Param] = [Param("robot", ASSEMBLY)]
        for part_type, members in by_type.items():
            sym = self.symbols[part_type]
            if len(members) == 1:
                refs[members[0]] = sym.part
                params.append(Param(sym.part, sym.type_name))
            else:
                refs.update({m: f"{sym.part}[{k}]" for k, m in enumerate(members)})
                params.append(Param(sym.part, sym.type_name, len(members)))
        return _Scope(refs, tuple(params))

    def place(self, moved: str, joins: list[Join]) -> _Place:
        """The place action for one mating (holding the part, every spot to join free, then
        both spots of every join point at each other), with the step that performs it."""
        joins = sorted(joins, key=lambda j: (j.b.hole, j.b.end))
        partners: list[str] = []
        for join in joins:
            if join.a.part not in partners:
                partners.append(join.a.part)
        scope = self.scope([moved, *partners])
        ranks: Counter[tuple[str, str]] = Counter()
        bindings: list[tuple[str, str]] = []

        def ref(end: HoleRef) -> str:
            sym = self.sym(end.part)
            slot, _own_rank = sym.slot_of(end.hole)
            key = (scope.refs[end.part], slot.member)
            symbol = f"{scope.refs[end.part]}.{slot.ref(ranks[key])}"
            ranks[key] += 1
            if slot.grouped:
                bindings.append((symbol, self.spot(end)))
            return symbol

        pairs = [(ref(j.a), ref(j.b)) for j in joins]
        pre = [Condition("robot.arm.holding", scope.refs[moved])]
        pre.extend(Condition(f"{base}.attached_to", "None") for base, _ in pairs)
        pre.extend(Condition(f"{own}.attached_to", "None") for _, own in pairs)
        post = [Assignment("robot.arm.holding", "None")]
        for base, own in pairs:
            post.append(Assignment(f"{base}.attached_to", own))
            post.append(Assignment(f"{own}.attached_to", base))
        partner_names = list(dict.fromkeys(self.type_of[p] for p in partners))
        name = f"place_{self.type_of[moved]}_on_{'_and_'.join(partner_names)}"
        detail = "_".join(
            base.split(".", 1)[1].replace("[", "").replace("]", "") for base, _ in pairs
        )
        members = [
            (symbol, self.global_ref(part))
            for part, symbol in scope.refs.items()
            if symbol.endswith("]")
        ]
        args = [self.assembler]
        for param in scope.params[1:]:
            if param.count is None:
                args.append(
                    next(self.global_ref(p) for p, s in scope.refs.items() if s == param.name)
                )
            else:
                args.append(param.name)
        action = Action(name, scope.params, tuple(pre), tuple(post))
        refs = tuple(scope.refs.items())
        return _Place(action, detail, tuple(args), tuple(members + bindings), refs)

    # ---- the team carry of a heavy part ----

    def ready(self, partners: Sequence[tuple[str, str]]) -> list[Condition]:
        """`partner.end.fastened` (or `partner.fastened`) for every partner that is fastened
        in its turn: a heavy part is set down onto parts already fastened."""
        out = []
        for part, symbol in partners:
            sym = self.sym(part)
            if part == self.root:
                continue
            if sym.kind == "insert":
                out.append(Condition(f"{symbol}.{END}.fastened", op=""))
            elif self.fastening.get(sym.part):
                out.append(Condition(f"{symbol}.fastened", op=""))
        return out

    def joined_later(self, part: str, symbol: str) -> list[tuple[str, str]]:
        """(symbolic spot, the spot of `part`) for each of its holes that later parts join."""
        sym = self.sym(part)
        ranks: Counter[str] = Counter()
        out = []
        for join in self.assembly.joins:
            if join.a.part != part:
                continue
            slot, own_rank = sym.slot_of(join.a.hole)
            rank = ranks[slot.member]
            ranks[slot.member] += 1
            out.append(
                (f"{symbol}.{slot.ref(rank)}", f"{self.global_ref(part)}.{slot.ref(own_rank)}")
            )
        return out

    def carry(self, place: _Place, name: str) -> Action:
        """The team carry made from the place action of one mating (`team_carry`); the
        one-robot slide for a part type the cell slides."""
        refs = dict(place.refs)
        moved = next(iter(refs))
        both = len(self.fastening.get(self.type_of[moved], ())) > 1
        kinds = self.fastening.get(self.type_of[moved], ())
        seated = None if "press_fit" not in kinds else ("pressed" if both else "fastened")
        partners = [(p, s) for p, s in refs.items() if p != moved]
        free = [spot for spot, _ in self.joined_later(moved, refs[moved])]
        named = replace(place.action, name=name)
        if self.type_of[moved] in self.slid:
            return slide_action(
                self.unique(slide_name(named)),
                place.action,
                self.ready(partners),
                free,
                seated,
            )
        return carry_action(
            self.unique(carry_name(named)),
            place.action,
            self.ready(partners),
            free,
            seated,
        )

    def carry_step(
        self, part: str, mating, place: _Place | None, named: dict[tuple[object, ...], Action]
    ) -> RecipeStep:
        """The recipe step that carries the heavy `part` (its insert into one hole by the
        library's `carry_place`)."""
        team = team_bindings(self.pair)
        if place is None:
            (join,) = (self.assembly.joins[k] for k in mating.joins)
            return RecipeStep(
                "carry_place", ("robot", self.global_ref(part), self.spot(join.a)), team
            )
        symbol = dict(place.refs)[part]
        later = [b for b in self.joined_later(part, symbol) if b[0].endswith("]")]
        if self.type_of[part] in self.slid:  # one robot pushes it home
            return RecipeStep(
                named[place.key].name, (self.assembler, *place.args[1:]), (*place.bindings, *later)
            )
        return RecipeStep(
            named[place.key].name, ("robot", *place.args[1:]), (*team, *place.bindings, *later)
        )

    # ---- the team action and the goal ----

    def team(self) -> tuple[Action, RecipeStep]:
        root_sym = self.symbols[self.root_type]
        ordered = [s for s in self.symbols.values() if s is not root_sym] + [root_sym]
        params: list[Param] = [Param("robot", ROBOT, TEAM_ROBOTS)]
        params.extend(
            Param(sym.part, sym.type_name, sym.count if sym.count > 1 else None) for sym in ordered
        )
        team = (self.deliverer, self.assembler)
        bindings: list[tuple[str, str]] = [(f"robot[{k}]", team[k]) for k in range(TEAM_ROBOTS)]
        for sym in ordered:
            if sym.count > 1:
                bindings.extend(
                    (sym.instance_ref(k), sym.instance_ref(k)) for k in range(sym.count)
                )
        pre = []
        for join in self.assembly.joins:
            own, base = self.spot(join.b), self.spot(join.a)
            pre.append(Condition(f"{own}.attached_to", base))
            for end, text in ((join.b, own), (join.a, base)):
                sym = self.sym(end.part)
                if end.hole != sym.end and sym.slot_of(end.hole)[0].grouped:
                    bindings.append((text, text))
        pre.extend(self.fastened_conditions())
        pre.extend(Condition(f"robot[{k}].arm.holding", "None") for k in range(TEAM_ROBOTS))
        root = self.global_ref(self.root)
        pre.append(Condition(f"{root}.upside_down", op=""))
        action = Action(
            self.unique(team_action_name(root_sym.part)),
            tuple(params),
            tuple(pre),
            (Assignment(f"{root}.upside_down", "False"),),
        )
        args = ("robot", *(sym.part for sym in ordered))
        return action, RecipeStep(action.name, args, tuple(bindings))

    def root_turned(self) -> bool:
        """Whether the team action turns the built assembly over (`upright.turned_over`);
        never built on the floor (it stands as built)."""
        return self.floor is None and turned_over(self.assembly)

    def goal(self) -> Goal:
        sym = self.symbols[self.root_type]
        if self.root_turned():
            return Goal(
                "assembled",
                (Param(sym.part, sym.type_name),),
                (Condition(f"{sym.part}.upside_down", "False"),),
            )
        # Nothing to turn over: assembled when every join is made (as the team action's
        # preconditions say; without them a part of the base part's type could stand in for
        # it: the bookshelf's shelves put into the second side panel, the base left alone)
        # and every moved part is fastened.
        ordered = [s for s in self.symbols.values() if s is not sym]
        params = tuple(
            Param(s.part, s.type_name, s.count if s.count > 1 else None) for s in ordered
        )
        joined = [
            Condition(f"{self.spot(j.b)}.attached_to", self.spot(j.a)) for j in self.assembly.joins
        ]
        return Goal("assembled", params, (*joined, *self.fastened_conditions()))

    def fastened_conditions(self) -> list[Condition]:
        """`<part>.fastened` (an Insert's `<part>.end.fastened`) for every moved part."""
        out = []
        for mating in self.assembly.matings[1:]:
            ref = self.global_ref(mating.part)
            insert = self.sym(mating.part).kind == "insert"
            out.append(Condition(f"{ref}.{END}.fastened" if insert else f"{ref}.fastened", op=""))
        return out

    # ---- everything ----

    def fasten_step(
        self, part: str, kind: FastenerKind, own: dict[str, dict[str, Action]]
    ) -> RecipeStep | None:
        """The step fastening `part` by `kind` (`own`: each type's fasten actions), or None
        when it is not fastened so."""
        ref, sym = self.global_ref(part), self.sym(part)
        if sym.kind == "insert":
            return (
                RecipeStep(kind, (self.assembler, ref))
                if self.fastening[sym.part] == (kind,)
                else None
            )
        if kind not in own[sym.part]:
            return None
        ends = self.grouped(self.end_spots(sym, "part", ref))
        return RecipeStep(own[sym.part][kind].name, (self.assembler, ref), ends)

    def build(self) -> tuple[tuple[Action, ...], tuple[RecipeStep, ...]]:
        """Every action the blueprint declares, and a recipe reaching the goal with all of
        the blueprint's and the library's actions: the parts in placement order."""
        if self.floor is not None:
            return self.build_base_last()
        joins = self.assembly.joins
        places = {
            m.part: self.place(m.part, [joins[k] for k in m.joins])
            for m in self.assembly.matings[1:]
            if self.sym(m.part).kind != "insert"
        }
        # Kinds of mating that share a name are told apart by the spots they fill.
        kinds: dict[tuple[object, ...], tuple[str, _Place]] = {}
        for part, place in places.items():
            kinds.setdefault(place.key, (self.type_of[part], place))
        base_names = Counter(place.action.name for _type, place in kinds.values())
        actions: list[Action] = []
        own: dict[str, dict[str, Action]] = {}
        named: dict[tuple[object, ...], Action] = {}
        for sym in self.symbols.values():
            if not sym.own_actions:
                continue
            for key, (part_type, place) in kinds.items():
                if part_type != sym.part:
                    continue
                name = place.action.name
                if base_names[name] > 1:
                    name = f"{name}_at_{place.detail}"
                if part_type in self.heavy:
                    named[key] = self.carry(place, name)
                    slides = part_type in self.slid
                    self.kinds[named[key].name] = "slide_place" if slides else "carry_place"
                else:
                    named[key] = Action(
                        self.unique(name), place.action.params, place.action.pre, place.action.post
                    )
                    self.kinds[named[key].name] = "place_joins"
                actions.append(named[key])
            kinds_of = self.fastening.get(sym.part, ())
            if sym.part in self.heavy:  # the team carry pushes its dowels home
                kinds_of = tuple(k for k in kinds_of if k != "press_fit")
            own[sym.part] = {k: self.fasten(sym, k) for k in kinds_of}
            actions.extend(own[sym.part].values())
            self.kinds.update((a.name, kind) for kind, a in own[sym.part].items())
        steps: list[RecipeStep] = []
        deliver, assemble = self.deliverer, self.assembler

        def fasten_step(part: str, kind: FastenerKind) -> RecipeStep | None:
            return self.fasten_step(part, kind, own)

        screwed: list[RecipeStep] = []

        def screw_pending() -> None:
            if screwed:
                steps.extend([RecipeStep("take_tool", (assemble,)), *screwed])
                steps.append(RecipeStep("dock_tool", (assemble,)))
                screwed.clear()

        for mating in self.assembly.matings[1:]:
            part = mating.part
            ref, sym = self.global_ref(part), self.sym(part)
            if sym.part in self.heavy:  # what it goes onto is fastened first
                screw_pending()
                steps.append(self.carry_step(part, mating, places.get(part), named))
            elif sym.kind == "insert":
                (join,) = (joins[k] for k in mating.joins)
                steps.append(RecipeStep("pick_up", (deliver, ref)))
                steps.append(RecipeStep("hand_off", (deliver, assemble, ref)))
                steps.append(RecipeStep("place", (assemble, ref, self.spot(join.a))))
            else:
                place = places[part]
                steps.append(RecipeStep("pick_up", (deliver, ref)))
                steps.append(RecipeStep("hand_off", (deliver, assemble, ref)))
                steps.append(RecipeStep(named[place.key].name, place.args, place.bindings))
            pressed = fasten_step(part, "press_fit")
            if pressed is not None:
                steps.append(pressed)
            screw = fasten_step(part, "screw")
            if screw is not None:
                screwed.append(screw)
        screw_pending()
        if self.root_turned():
            team, team_step = self.team()
            actions.append(team)
            self.kinds[team.name] = "team"
            steps.append(team_step)
        return tuple(actions), tuple(steps)

    # ---- the floor build: the base part set on last ----

    def stand(self, part: str) -> Action:
        """`stand_<part>`: a part joined to nothing yet set standing on the floor at its pose,
        by two robots with empty hands when one arm cannot lift it, else by the robot
        holding it."""
        sym = self.sym(part)
        pre = [Condition(f"part.{IN_PLACE}", "False")]
        post = [Assignment(f"part.{IN_PLACE}", "True")]
        if sym.part in self.heavy:
            robot = Param("robot", ROBOT, TEAM_ROBOTS)
            pre = [Condition(f"robot[{k}].arm.holding", "None") for k in range(TEAM_ROBOTS)] + pre
        else:
            robot = Param("robot", ASSEMBLY)
            pre.insert(0, Condition("robot.arm.holding", "part"))
            post.insert(0, Assignment("robot.arm.holding", "None"))
        return Action(
            self.unique(f"stand_{sym.part}"),
            (robot, Param("part", sym.type_name)),
            tuple(pre),
            tuple(post),
        )

    def build_base_last(self) -> tuple[tuple[Action, ...], tuple[RecipeStep, ...]]:
        """`build` for the floor build (`self.floor`): the parts joined to nothing before
        them stood (`stand`), each other part placed through its joins to the parts before
        it once those are in place (`place_...`, `carry_...` by two robots; `in_place`), the
        base part last; each part fastened as soon as all its joins are made."""
        floor = self.floor
        assert floor is not None
        actions: list[Action] = []
        stood: dict[str, Action] = {}
        for part in floor.stood:
            if self.type_of[part] not in stood:
                stood[self.type_of[part]] = self.stand(part)
                actions.append(stood[self.type_of[part]])
                self.kinds[stood[self.type_of[part]].name] = "stand"
        places = {part: self.place(part, list(joins)) for part, joins in floor.placed.items()}
        named: dict[tuple[object, ...], Action] = {}
        for part, place in places.items():
            if place.key in named:
                continue
            refs = dict(place.refs)
            ready = [Condition(f"{s}.{IN_PLACE}", op="") for p, s in place.refs if p != part]
            if part != self.root:  # what goes onto it next waits for it
                ready_post = (Assignment(f"{refs[part]}.{IN_PLACE}", "True"),)
            else:
                ready_post = ()
            if self.type_of[part] in self.heavy:
                action = carry_action(
                    self.unique(carry_name(place.action)), place.action, ready, (), None
                )
                self.kinds[action.name] = "carry_place"
            else:
                pre = (*place.action.pre, *ready)
                action = replace(place.action, name=self.unique(place.action.name), pre=pre)
                self.kinds[action.name] = "place_joins"
            action = replace(action, post=(*action.post, *ready_post))
            named[place.key] = action
            actions.append(action)
        own: dict[str, dict[str, Action]] = {}
        for sym in self.symbols.values():
            if sym.own_actions:
                own[sym.part] = {k: self.fasten(sym, k) for k in self.fastening.get(sym.part, ())}
                actions.extend(own[sym.part].values())
                self.kinds.update((a.name, kind) for kind, a in own[sym.part].items())
        steps: list[RecipeStep] = []
        screwed: list[RecipeStep] = []
        team = team_bindings(self.pair)
        fastening = {m.part: m.joins for m in self.assembly.matings[1:]}
        done: set[str] = set()  # the parts in place
        fastened: set[str] = set()

        def screw_pending() -> None:
            if screwed:
                steps.extend([RecipeStep("take_tool", (self.assembler,)), *screwed])
                steps.append(RecipeStep("dock_tool", (self.assembler,)))
                screwed.clear()

        for part in floor.order:
            ref = self.global_ref(part)
            heavy = self.type_of[part] in self.heavy
            if heavy:
                screw_pending()  # both hands of the team empty
            else:
                steps.append(RecipeStep("pick_up", (self.deliverer, ref)))
                steps.append(RecipeStep("hand_off", (self.deliverer, self.assembler, ref)))
            if part in floor.stood:
                name = stood[self.type_of[part]].name
                steps.append(
                    RecipeStep(name, ("robot", ref), team)
                    if heavy
                    else RecipeStep(name, (self.assembler, ref))
                )
            else:
                place = places[part]
                name = named[place.key].name
                if heavy:
                    steps.append(
                        RecipeStep(name, ("robot", *place.args[1:]), (*team, *place.bindings))
                    )
                else:
                    steps.append(RecipeStep(name, place.args, place.bindings))
            done.add(part)
            for moved, joins in fastening.items():
                made = (self.assembly.joins[k] for k in joins)
                if moved in fastened or not {e.part for j in made for e in (j.a, j.b)} <= done:
                    continue
                fastened.add(moved)
                pressed = self.fasten_step(moved, "press_fit", own)
                if pressed is not None:
                    steps.append(pressed)
                screw = self.fasten_step(moved, "screw", own)
                if screw is not None:
                    screwed.append(screw)
        screw_pending()
        return tuple(actions), tuple(steps)


@dataclass(frozen=True)
class Generated:
    """The blueprint model, the name of its team action ("" when nothing is turned over),
    and what each action does.

    `kinds` maps every action a recipe of this blueprint can use to the library skill that
    performs it (`place_lower_top_on_upper_leg` -> `place_joins`, `press_fit_lower_top` ->
    `press_fit`, the team action -> `team`), so that no one
    downstream has to guess an action's meaning from its name.
    """

    model: Blueprint
    team_action: str
    kinds: dict[str, str]
    witness: tuple[RecipeStep, ...]
    carried: frozenset[str] = frozenset()  # the parts two robots carry (one arm cannot)
    slid: frozenset[str] = frozenset()  # the heavy part types one robot slides instead


def generate(
    assembly: Assembly,
    *,
    robots: Sequence[RobotDecl] = DEFAULT_ROBOTS,
    slid: frozenset[str] = frozenset(),
    base_last: bool = False,
) -> Generated:
    """The blueprint of `assembly` with its team action and action kinds; ValueError when
    `robots` cannot staff it. `slid`: heavy part types the cell slides along the platform
    (`ikeabot.blueprint.sliding.slid_types`): one robot's step each. `base_last`: the floor
    build, the base part set on last (`ikeabot.blueprint.base_last`; nothing turned over)."""
    builder = _Builder(assembly, robots, slid, base_last)
    actions, steps = builder.build()
    actions = _with_costs(actions, builder.kinds)
    header = (
        f"Blueprint of {assembly.kit.path.name}, generated by the IkeaBot geometric preplanner:",
        f"{len(assembly.parts)} parts, {len(assembly.joins)} joins, score {assembly.score:g}.",
    )
    model = Blueprint(
        header,
        ("assembly",),
        builder.types(),
        builder.objects(),
        actions,
        (builder.goal(),),
    )
    kinds = {name: name for name in STDLIB_ACTIONS}
    kinds.update(builder.kinds)
    team = next((name for name, kind in builder.kinds.items() if kind == "team"), "")
    # moved parts only: the base part may be of a carried type (a bookshelf's side panels)
    carried = frozenset(
        p.name
        for p in assembly.parts
        if p.type in builder.heavy and (base_last or p.name != assembly.frame)
    )
    return Generated(model, team, kinds, steps, carried, builder.slid)


def _with_costs(actions: tuple[Action, ...], kinds: dict[str, str]) -> tuple[Action, ...]:
    """Each action costs its kind's duration (`ikeabot/blueprint/durations.py`)."""
    return tuple(replace(a, cost=seconds_of_kind(kinds[a.name])) for a in actions)


def build_blueprint(
    assembly: Assembly, *, robots: Sequence[RobotDecl] = DEFAULT_ROBOTS
) -> Blueprint:
    """The blueprint of `assembly` as a model; ValueError when `robots` cannot staff it."""
    return generate(assembly, robots=robots).model


def generate_abpl(assembly: Assembly, *, robots: Sequence[RobotDecl] = DEFAULT_ROBOTS) -> str:
    """ABPL text of the blueprint of `assembly`."""
    return format_blueprint(build_blueprint(assembly, robots=robots))


def witness_recipe(assembly: Assembly, *, robots: Sequence[RobotDecl] = DEFAULT_ROBOTS) -> str:
    """A recipe for the blueprint: the first delivery robot fetches and hands over each part
    in the order the search placed them, the first assembly robot places it, then screws
    every part in that order; both flip the assembly."""
    _actions, steps = _Builder(assembly, robots).build()
    return "".join(step.text() + "\n" for step in steps)
