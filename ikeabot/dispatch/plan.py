"""What the dispatcher knows before execution starts: robots, roles, episodes, the order.

- Robots are the instances of the ABPL type `Robot`; a robot's role is its most specific
  standard-library type (`DeliveryRobot`, `AssemblyRobot`) or its own type name.
- The robots a step uses (its slots) are its Robot-typed parameters and member bindings.
- A robot's steps in the plan split into *episodes*: stretches from its rest state (the
  robot's own fluents as initially, or as in the first plan for a re-plan) back to it (pick up then hand off; take the tool, screw
  four legs, dock it). Robots of the same role and state are interchangeable, so an episode
  may go to any robot whose type fits every parameter it fills: that is how the dispatcher
  hands steps out by role rather than by the name the planner happened to use.
- Episodes that share a step (a hand-off joins a delivery and an assembly episode) form a
  group. The dispatch order is the plan's partial order over the fluents robots do not own,
  plus the order of steps inside each episode; a robot runs one episode at a time.

If some fluent not owned by a robot ever refers to a robot (or a step touches a robot's
fluents without taking that robot as a parameter), renaming robots would change meaning,
and every step stays with the robot the plan names (`rebinding` is then False).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from abpl.interp import Interpreter, State
from abpl.lift.recipe import RecipeStep
from abpl.sema.model import Instance, Model, TypeInfo
from ikeabot.dispatch.effects import BoundStep, DispatchError, bind_recipe
from ikeabot.dispatch.order import Edge, PartialOrder, deorder

ROBOT_TYPE = "Robot"
ROLE_TYPES = ("DeliveryRobot", "AssemblyRobot")

OwnedKey = tuple[str, str]  # (path relative to the robot, "" for the robot itself; property)


@dataclass(frozen=True)
class RobotInfo:
    path: str
    type: TypeInfo
    role: str  # "DeliveryRobot", "AssemblyRobot", or the robot's type name

    def fits(self, t: TypeInfo) -> bool:
        return self.type.is_subtype_of(t)


@dataclass(frozen=True)
class Slot:
    """One robot a step uses: the symbol that names it, the robot the plan chose, its type."""

    symbol: str
    robot: str
    type: TypeInfo


@dataclass(frozen=True)
class Episode:
    """Consecutive steps of one robot (as planned) from one rest state to the next."""

    id: int
    robot: str  # the robot the plan named
    steps: tuple[int, ...]
    start: tuple[tuple[OwnedKey, object], ...]  # the planned robot's own fluents at the start
    reads: frozenset[OwnedKey]  # own fluents the episode's steps read
    types: tuple[TypeInfo, ...]  # parameter types the robot fills
    group: int = -1

    def start_state(self) -> dict[OwnedKey, object]:
        return dict(self.start)


def role_of(t: TypeInfo) -> str:
    for a in (t, *t.ancestors()):
        if a.name in ROLE_TYPES:
            return a.name
    return t.name


def robots_of(model: Model) -> dict[str, RobotInfo]:
    rt = model.types.get(ROBOT_TYPE)
    if rt is None:
        return {}
    return {i.path: RobotInfo(i.path, i.type, role_of(i.type)) for i in model.instances_of(rt)}


def owner_of(path: str, robots: Mapping[str, RobotInfo]) -> str | None:
    """The robot whose fluent `path` is (the robot itself or one of its parts)."""
    head = path
    while True:
        if head in robots:
            return head
        cut = max(head.rfind("."), head.rfind("["))
        if cut <= 0:
            return None
        head = head[:cut]


def _norm(value: object, robot: str) -> object:
    """A fluent value relative to its robot: its own parts become `~rel`, others a path."""
    if isinstance(value, Instance):
        if (
            value.path == robot
            or value.path.startswith(robot + ".")
            or value.path.startswith(robot + "[")
        ):
            return "~" + value.path[len(robot) :]
        return value.path
    return value


def owned_state(
    state: State, robot: str, robots: Mapping[str, RobotInfo]
) -> dict[OwnedKey, object]:
    out = {}
    for (path, prop), v in state.values.items():
        if owner_of(path, robots) == robot:
            out[(path[len(robot) :], prop)] = _norm(v, robot)
    return out


@dataclass
class DispatchPlan:
    model: Model
    steps: list[BoundStep]
    states: list[State]
    robots: dict[str, RobotInfo]
    slots: list[tuple[Slot, ...]]
    episodes: list[Episode]
    slot_episode: dict[tuple[int, str], int]  # (step, planned robot) -> episode id
    groups: list[tuple[int, ...]]  # episode ids per group
    order: PartialOrder  # what dispatch respects
    plan_order: PartialOrder  # the plan's partial order over every fluent
    rebinding: bool
    rest: dict[str, dict[OwnedKey, object]]  # every robot's initial own fluents
    group_deps: dict[int, frozenset[int]] = field(default_factory=dict)  # group -> episodes

    @property
    def interp(self) -> Interpreter:
        return Interpreter(self.model)

    def is_team(self, j: int) -> bool:
        return len(self.slots[j]) >= 2

    def episode_of(self, j: int, planned: str) -> Episode:
        return self.episodes[self.slot_episode[(j, planned)]]

    def type_fits(self, ep: Episode, robot: str) -> bool:
        if not self.rebinding:
            return robot == ep.robot
        info = self.robots[robot]
        return all(info.fits(t) for t in ep.types)

    def state_fits(self, ep: Episode, own: Mapping[OwnedKey, object]) -> bool:
        """A robot whose own fluents are `own` can start `ep` (agrees on what it reads)."""
        start = ep.start_state()
        return all(own.get(k, _MISSING) == start.get(k, _MISSING) for k in ep.reads)

    def concrete(self, j: int, mapping: Mapping[str, str]) -> RecipeStep:
        """Step j with planned robots renamed to the robots that run it (simultaneously)."""
        s = self.steps[j].step

        def ren(path: str) -> str:
            for planned, actual in mapping.items():
                if path == planned:
                    return actual
                for sep in (".", "["):
                    if path.startswith(planned + sep):
                        return actual + path[len(planned) :]
            return path

        return RecipeStep(
            s.action, tuple(ren(a) for a in s.args), tuple((sym, ren(p)) for sym, p in s.bindings)
        )

    @staticmethod
    def build(
        model: Model,
        recipe: list[RecipeStep],
        rebinding: bool = True,
        rest: Mapping[str, Mapping[OwnedKey, object]] | None = None,
    ) -> DispatchPlan:
        """The plan of `recipe`. `rest`: the robots' rest states when the recipe does not
        start from them (a re-plan from an observed state: the deliverer may hold a leg,
        and its episodes still end when its arm is empty again); by default the initial
        state's own fluents."""
        steps, states = bind_recipe(model, recipe)
        robots = robots_of(model)
        slots = [_slots(s, robots) for s in steps]
        for s, sl in zip(steps, slots):
            if not sl:
                raise DispatchError(
                    f"step {s.index + 1} `{s.text()}` uses no robot "
                    f"(no parameter of a type derived from `{ROBOT_TYPE}`)"
                )
        rebinding = rebinding and _renamable(steps, states, slots, robots)
        rest = {
            r: dict(rest[r]) if rest and r in rest else owned_state(states[0], r, robots)
            for r in robots
        }
        episodes, slot_ep = _episodes(steps, states, slots, robots, rest)
        groups = _groups(episodes, slot_ep, len(steps))
        episodes = [
            Episode(
                e.id,
                e.robot,
                e.steps,
                e.start,
                e.reads,
                e.types,
                next(g for g, eps in enumerate(groups) if e.id in eps),
            )
            for e in episodes
        ]
        plan_order = deorder(steps)
        if rebinding:
            chain = {(a, b): "episode" for e in episodes for a, b in zip(e.steps, e.steps[1:])}
            order = deorder(steps, keep=lambda f: owner_of(f[0], robots) is None, extra=chain)
        else:
            order = plan_order
        plan = DispatchPlan(
            model,
            steps,
            states,
            robots,
            slots,
            episodes,
            slot_ep,
            groups,
            order,
            plan_order,
            rebinding,
            rest,
        )
        plan.group_deps = _group_deps(plan)
        return plan

    def describe(self) -> str:
        """A plain-text listing: steps, their robots and predecessors, episodes."""
        lines = []
        for j, s in enumerate(self.steps):
            who = ", ".join(f"{sl.symbol}={sl.robot}" for sl in self.slots[j])
            pre = ", ".join(str(i + 1) for i in self.order.reduced().preds(j)) or "-"
            lines.append(f"{j + 1:3d}. {s.text()}  [{who}]  after {pre}")
        for e in self.episodes:
            lines.append(
                f"episode {e.id} ({e.robot}, group {e.group}): "
                + " ".join(str(j + 1) for j in e.steps)
            )
        return "\n".join(lines)


_MISSING = object()


def _slots(s: BoundStep, robots: Mapping[str, RobotInfo]) -> tuple[Slot, ...]:
    out = []
    for p in s.action.params:
        for v in p.vars():
            inst = s.env.get(v.name)
            if inst is not None and inst.path in robots:
                out.append(Slot(v.name, inst.path, p.type))
    named = {sl.robot for sl in out}
    for sym, inst in sorted(s.env.items()):
        if isinstance(inst, Instance) and inst.path in robots and inst.path not in named:
            out.append(Slot(sym, inst.path, _robot_root(robots[inst.path].type)))
            named.add(inst.path)
    return tuple(out)


def _robot_root(t: TypeInfo) -> TypeInfo:
    for a in (t, *t.ancestors()):
        if a.name == ROBOT_TYPE:
            return a
    return t


def _renamable(steps, states, slots, robots) -> bool:
    if not robots:
        return False
    for s, sl in zip(steps, slots):
        mine = {x.robot for x in sl}
        for path, _ in s.reads | s.writes:
            o = owner_of(path, robots)
            if o is not None and o not in mine:
                return False
    for st in states:
        for (path, _), v in st.values.items():
            if isinstance(v, Instance):
                o = owner_of(v.path, robots)
                if o is not None and owner_of(path, robots) != o:
                    return False
    return True


def _episodes(steps, states, slots, robots, rest):
    episodes: list[Episode] = []
    slot_ep: dict[tuple[int, str], int] = {}
    for r in robots:
        thread = [j for j, sl in enumerate(slots) if any(x.robot == r for x in sl)]
        cur: list[int] = []
        for k, j in enumerate(thread):
            cur.append(j)
            after = owned_state(states[j + 1], r, robots)
            if after == rest[r] or k == len(thread) - 1:
                start = owned_state(states[cur[0]], r, robots)
                reads: set[OwnedKey] = set()
                for i in cur:
                    reads |= {
                        (path[len(r) :], prop)
                        for path, prop in steps[i].reads
                        if owner_of(path, robots) == r
                    }
                types = tuple(x.type for i in cur for x in slots[i] if x.robot == r)
                ep = Episode(
                    len(episodes),
                    r,
                    tuple(cur),
                    tuple(sorted(start.items(), key=str)),
                    frozenset(reads),
                    types,
                )
                for i in cur:
                    slot_ep[(i, r)] = ep.id
                episodes.append(ep)
                cur = []
    return episodes, slot_ep


def _groups(episodes, slot_ep, n) -> list[tuple[int, ...]]:
    parent = list(range(len(episodes)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    by_step: dict[int, list[int]] = {}
    for (j, _), e in slot_ep.items():
        by_step.setdefault(j, []).append(e)
    for eps in by_step.values():
        for e in eps[1:]:
            parent[find(e)] = find(eps[0])
    out: dict[int, list[int]] = {}
    for e in range(len(episodes)):
        out.setdefault(find(e), []).append(e)
    return sorted(
        (tuple(sorted(v)) for v in out.values()), key=lambda g: min(episodes[e].steps[0] for e in g)
    )


def _group_deps(plan: DispatchPlan) -> dict[int, frozenset[int]]:
    """Per group, the episodes outside it that some step of it (transitively) waits for."""
    ep_of_step: dict[int, set[int]] = {}
    for (j, _), e in plan.slot_episode.items():
        ep_of_step.setdefault(j, set()).add(e)
    out = {}
    for g, eps in enumerate(plan.groups):
        anc: set[int] = set()
        for e in eps:
            for j in plan.episodes[e].steps:
                anc |= plan.order.ancestors(j)
        deps = set()
        for j in anc:
            deps |= ep_of_step.get(j, set())
        out[g] = frozenset(deps - set(eps))
    return out


__all__ = ["DispatchPlan", "Edge", "Episode", "RobotInfo", "Slot", "robots_of", "role_of"]
