"""Recipe steps as simulation skills, and what the simulated world shows in ABPL terms.

The standard library's action kinds map to skills (`SKILL_BUILDERS`): pick_up -> PickUpAsItLies
(a panel: PickUpEdge) then carry to the hand-off station, hand_off -> HandOff (HandOffEdge),
place -> Place, place_joins -> PlaceJoins, take_tool -> TakeTool, screw -> ScrewIn (ScrewAround),
dock_tool -> DockTool, press_fit -> PressFit (a panel: PressJoins), and the blueprint's flip
action (team) -> Flip, a team carry (carry_place) -> CarryPlace. `observe` reads the
world back as fluents (who holds what, which screw is in which hole and seated, whether the
top is upside down), so the dispatcher checks every step against the world.

With a fault injector (ikeabot/faults/) the executor tells it when step attempts start and
lets it act on the world every control period; a monitor `Watch` looks at the robots meanwhile
and a divergence aborts the step it concerns where it happens. A failed attempt gets its local
recovery (ikeabot/recovery/local.py) before the dispatcher retries it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from functools import cached_property, partial
from types import MappingProxyType

import numpy as np

from ikeabot.demo.aside import Asides
from ikeabot.demo.carry_skill import carry_place, slide_place
from ikeabot.demo.cell import Cell, hole_pairs
from ikeabot.demo.routes import step_route
from ikeabot.dispatch import Outcome, StepRun
from ikeabot.dispatch.assign import Route
from ikeabot.faults.inject import Injector
from ikeabot.monitor.mapping import JOINTS, observe
from ikeabot.monitor.mapping import hole_of as _hole_of
from ikeabot.monitor.watch import Divergence, Watch
from ikeabot.problems import EXIT_BUG, BackendError, Problem
from ikeabot.recovery.around import FlipAround, GiverTurn, PlaceAround, ScrewAround, for_good
from ikeabot.recovery.local import (
    SETTLE_HOLD,
    BackOff,
    LocalRecovery,
    Settle,
    after_let_go,
    grasp_choice,
    recover,
)
from ikeabot.sim.skills import (
    Chain,
    DockTool,
    HandOff,
    Navigate,
    Skill,
    SkillFailure,
    SkillResult,
    SkillStatus,
    TakeTool,
)
from ikeabot.sim.skills.fasten import Fasten
from ikeabot.sim.skills.flip import Flip, assign_sides, flip_turns, reframe, resume_at
from ikeabot.sim.skills.manipulation import PLACE_REACH, HandOffEdge, PickUpEdge, PlaceJoins
from ikeabot.sim.skills.navigate import robots_blocking
from ikeabot.sim.skills.press import DowelFit, PressFit, PressJoins
from ikeabot.sim.skills.reach import REACH_MARGIN, level_height
from ikeabot.sim.skills.recover import PickUpAsItLies


@dataclass
class _Active:
    run: StepRun
    skill: Skill


class _Refused(Skill):
    """A step given to a robot that broke down: it fails at once."""

    name = "refused"

    def __init__(self, robots, message: str) -> None:
        super().__init__(robots)
        self.message = message

    def plan(self, world):
        raise SkillFailure(self.message)


class SimExecutor:
    """Starts a skill per step; `tick` drives every running skill for one control period."""

    def __init__(self, cell: Cell, injector: Injector | None = None) -> None:
        self.cell = cell
        self.world = cell.world
        self.kinds = cell.blueprint.kinds
        self.active: dict[int, _Active] = {}
        self.results: list[tuple[StepRun, SkillResult]] = []
        self.parking: dict[str, Skill] = {}
        self.injector = injector
        self.watch = Watch(dict(cell.robots))
        self.broken: set[str] = set()
        self.divergences: list[Divergence] = []
        self.recoveries: list[LocalRecovery] = []
        self._attempt = 1
        self._attempts: dict[str, int] = {}  # attempts by step text (across re-plans)
        self._next = 0
        self._flip_waits: dict[str, tuple[float, float, float]] = {}
        self.asides = Asides()  # robots at rest sent off the running steps' claims
        self._routes: tuple[float, dict[tuple, Route | None]] = (-math.inf, {})

    @cached_property
    def reach_top(self) -> float:
        """The highest a level hand places or screws a bar (`level_height`, less a margin)."""
        return level_height(self.world.kinematics, PLACE_REACH) - REACH_MARGIN

    def hole_height(self, part: str) -> float:
        """The highest hole (world z) a part of `part`'s type is placed into."""
        c = self.cell
        ptype = c.blueprint.parts[part][0]
        T_root = self.world.part_pose(c.root)
        bar = c.bars[part]
        return max(
            float(bar.point(T_root @ c.target_in_root(spot), 0.0)[2])
            for spot, p in c.bar_spots().items()
            if c.blueprint.parts[p][0] == ptype
        )

    def skill_for(self, run: StepRun) -> Skill:
        """The skill of the step's action kind (`SKILL_BUILDERS`)."""
        build = SKILL_BUILDERS.get(self.kinds.get(run.action, ""))
        if build is None:
            raise BackendError(
                Problem(f"no skill executes `{run.action}`", "recipe", exit_code=EXIT_BUG)
            )
        return build(self, run)

    def flip(self, robot_names: Iterable[str]) -> Flip:
        """The two-robot flip of the base part and everything fastened to it (the turns are
        laid out in its work frame, `Layout.work`)."""
        c = self.cell
        robots = [c.robots[x] for x in robot_names]
        # The spots on the hinge edge, and the parts the world has in them (the recipe may
        # have put other, interchangeable, parts there than the blueprint names).
        spots = tuple(c.spot_of_part(n) for n in c.near_hinge())
        near = tuple(self._part_in(s) or n for s, n in zip(spots, c.near_hinge()))
        turns = flip_turns(
            c.root,
            c.top_size,
            c.layout.stand_off,
            near,  # type: ignore[arg-type]
            c.bars[near[0]],
            tuple(c.in_work(c.target_in_root(s)) for s in spots),
            clear_y=self._platform_span(),
            corner=c.layout.root_centre - np.asarray(c.layout.root_half),
            outline=c.outline_in_work,
            profile=self._assembly_corners(),
        )
        turns = reframe(turns, c.root, c.layout.work)
        # A retry goes on from the turn the body's attitude shows (it began as laid out).
        start = c.layout.root_pose[:3, :3] if self._attempt > 1 else None
        first = (
            0 if start is None else resume_at(self.world.part_pose(c.root)[:3, :3], start, turns)
        )
        sides = assign_sides(self.world, robots, c.root, turns[min(first, len(turns) - 1)])
        flip = Flip(sides, c.root, turns, start=start)
        if self.broken:  # another hinge edge or grasp where a broken robot blocks a stance
            # (its own layouts start from the first turn: a retry does not resume)
            down = [c.robots[b] for b in sorted(self.broken)]
            flip = FlipAround(flip.robots, c.root, turns, cell=c, broken=down)
        if self._attempt > 1:  # a retry: hands back off the part first
            return Chain(flip.name, [BackOff(robots), flip])
        return flip

    def _assembly_corners(self) -> np.ndarray:
        """The box corners of every part joined to the base part, at their blueprint poses,
        in its work frame (what sticks out past its hinge edge, `flip_turns`)."""
        c, box = self.cell, np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
        pts = []
        for part, m in c.layout.models.items():
            T = c.in_work(c.blueprint.parts[part][1])
            pts.append((box * m.half_extents + m.centre) @ T[:3, :3].T + T[:3, 3])
        return np.vstack(pts)

    def _platform_span(self) -> tuple[float, float]:
        """The y span of the flip platform under the base part, in the base part's frame."""
        _, centre, half = next(b for b in self.cell.layout.platform if b[0] == "platform")
        T = np.linalg.inv(self.cell.work_pose())
        ys = [
            float((T @ np.array([centre[0], centre[1] + s * half[1], centre[2], 1.0]))[1])
            for s in (-1.0, 1.0)
        ]
        return (min(ys), max(ys))

    def _part_in(self, spot: str) -> str | None:
        """The part the world has joined at `spot` (None: none yet)."""
        return next(
            (
                p
                for p, th in self.world.threads.items()
                if isinstance(th, JOINTS) and _hole_of(self.cell, th) == spot
            ),
            None,
        )

    def _spot_of(self, part: str) -> str:
        th = self.world.threads.get(part)
        spot = _hole_of(self.cell, th) if isinstance(th, JOINTS) else None
        if spot is None:
            raise BackendError(Problem("it is in no hole", f"part `{part}`", exit_code=EXIT_BUG))
        return spot

    # ---- the Executor protocol ----
    def park_idle(self, idle: Iterable[str], at_rest: list[str]) -> None:
        """Send robots that have nothing to do to their waiting spots (out of the way); while
        a hand-off runs its taker has the hand-off spot and while a press-fit runs its robot
        comes where the placer stood: the others wait at home. While a flip (team) runs, its
        robots work all round the assembly: the others wait outside the flip's zone
        (`Layout.flip_wait_spot`, from where each was when the flip began). Otherwise a
        spot in a running drive's way is traded for one aside (`_off_the_ways`)."""
        kinds = {self.kinds.get(a.run.action) for a in self.active.values()}
        handing = bool(
            kinds & {"hand_off", "place", "place_joins", "press_fit", "carry_place", "slide_place"}
        )
        if "team" not in kinds:
            self._flip_waits.clear()
        for name in idle:
            if name in self.broken:
                continue
            rb = self.cell.robots[name]
            x, y, _ = rb.base_pose()
            spot = self.cell.homes[name] if handing else self.cell.park_spot(name, at_rest)
            if "team" in kinds:  # out of the flip's way, from where the flip found it
                spot = self._flip_waits.setdefault(
                    name, self.cell.layout.flip_wait_spot(rb.base_pose())
                )
            else:  # (a flip's robots work all round it: its waits are laid out for it)
                spot = self._off_the_ways(name, rb, spot)
            going = self.parking.get(name)
            if isinstance(going, Navigate) and tuple(going.goal) != tuple(spot):
                self._unpark([name])
            elif name in self.parking:
                continue
            if math.hypot(x - spot[0], y - spot[1]) < 0.15:
                continue
            sk = Navigate(rb, spot, tuck=rb.grasp is None)
            sk.start(self.world)
            self.parking[name] = sk

    def _off_the_ways(self, name: str, rb, spot: tuple[float, float, float]):
        """The waiting spot of robot `name` (at rest) off the space the running steps claim
        (`ikeabot/demo/aside.py`, `Asides.spot`)."""
        active = {h: a.skill for h, a in self.active.items()}
        return self.asides.spot(self.world, name, rb, spot, active, self.parking)

    def _unpark(self, names: Iterable[str]) -> None:
        for name in names:
            if self.parking.pop(name, None) is not None:
                self.cell.robots[name].hold_current()

    def start(self, run: StepRun, now: float) -> int:
        self._unpark(run.robots)
        self.asides.forget(run.robots)
        h = self._next
        self._next += 1
        kind = self.kinds.get(run.action, "")
        down = [r for r in run.robots if r in self.broken]
        if down:
            skill: Skill = _Refused(
                [self.cell.robots[r] for r in run.robots], f"{', '.join(down)} broke down"
            )
        else:
            text = run.step.text()
            self._attempt = self._attempts[text] = self._attempts.get(text, 0) + 1
            if self.injector is not None:
                self.injector.begin(run, kind, now)
            skill = self.skill_for(run)
        skill.start(self.world)
        self.active[h] = _Active(run, skill)
        if self.injector is not None and not down:
            self.injector.arm(h, run, kind, self._attempt, self.world)
        return h

    def tick(self) -> None:
        if self.injector is not None:
            running = {
                h: (a.run, self.kinds.get(a.run.action, ""), a.skill.state)
                for h, a in self.active.items()
            }
            for name in self.injector.tick(self.world, running):
                self.break_down(name)
        for act in self.active.values():
            act.skill.tick(self.world)
        for name, sk in list(self.parking.items()):
            if sk.tick(self.world) is not SkillStatus.RUNNING:
                del self.parking[name]
        spinning = {
            str(a.run.args.get("part")): a.run.robots[0]
            for a in self.active.values()
            if self.kinds.get(a.run.action) == "screw" and a.skill.state.endswith("spin")
        }
        for d in self.watch.check(self.world, spinning):
            self.divergences.append(d)
            self.abort_with(d.robot, d.message)

    def break_down(self, name: str) -> None:
        """Robot `name` stops for good: its step fails, it lets go, its motors hold still."""
        self.broken.add(name)
        msg = f"{name} broke down"
        self.divergences.append(Divergence("breakdown", name, "", self.world.time, msg))
        self.abort_with(name, msg)
        self.parking.pop(name, None)
        rb = self.cell.robots[name]
        if self.injector is not None:
            self.injector.let_fall(rb, self.world)
        elif rb.holding is not None and not rb.tool_held:
            rb.release()
        rb.hold_current()

    def abort_with(self, robot: str, message: str) -> None:
        """Abort the running step (if any) that `robot` takes part in."""
        for act in self.active.values():
            if robot in act.run.robots:
                act.skill.abort(self.world, message)

    def drain(self) -> None:
        """Forget the (aborted) running steps of a dispatch that is being replaced."""
        for h, act in list(self.active.items()):
            if act.skill.result is not None:
                self.results.append((act.run, act.skill.result))
            if self.injector is not None:
                self.injector.end(h)
            # what the aborted step held that only it can hold (a team's grip) is let go
            if (kind := self.kinds.get(act.run.action)) in ("team", "carry_place"):
                rec = recover(self.cell, act.run, kind, self.broken)
                if rec is not None:
                    self.recoveries.append(rec)
                    for r in act.run.robots:
                        self.watch.forget(r)
        self.active.clear()

    def abort_all(self, message: str) -> None:
        """Stop every running step and parking move (before a re-plan)."""
        for act in self.active.values():
            act.skill.abort(self.world, message)
        for name in list(self.parking):
            self._unpark([name])

    def poll(self, handle: object, now: float) -> Outcome | None:
        act = self.active[handle]  # type: ignore[index]
        if act.skill.status is SkillStatus.RUNNING:
            return None
        del self.active[handle]  # type: ignore[arg-type]
        res = act.skill.result
        assert res is not None
        self.results.append((act.run, res))
        if self.injector is not None:
            self.injector.end(handle)
        took = grasp_choice(act.run, act.skill, res.start)
        if took is not None:  # a fallen part taken from its stance or another side
            self.recoveries.append(took)
        # Robots busy with other steps in the way: the dispatcher holds the step until those
        # end (no attempt burned), and nothing was done to recover from.
        blocked = () if res.ok else self._busy_blockers(act.run, res.message)
        if not res.ok and not blocked and not isinstance(act.skill, _Refused):
            rec = recover(self.cell, act.run, self.kinds.get(act.run.action), self.broken)
            if rec is not None:
                self.recoveries.append(rec)
                for r in act.run.robots:
                    self.watch.forget(r)
        crew = [self.cell.robots[r] for r in act.run.robots]
        message = res.message if res.ok else for_good(res.message, self.broken, self.world, crew)
        return Outcome(res.ok, message, observe(self.cell, act.run.reads | act.run.writes), blocked)

    def _busy_blockers(self, run: StepRun, message: str) -> tuple[str, ...]:
        """The robots a failed step gave up on as in its way that are running other steps."""
        busy = {r for a in self.active.values() for r in a.run.robots} - set(run.robots)
        return tuple(r for r in robots_blocking(message, self.cell.robots) if r in busy)

    def running(self) -> list[tuple[StepRun, str]]:
        return [(a.run, a.skill.state) for a in self.active.values()]

    def route(self, run: StepRun, robot: str) -> Route | None:
        """Where `robot` would drive to begin `run` now (the dispatcher's route model,
        `ikeabot/demo/routes.py`; kept for the moment it was asked in)."""
        key = (run.action, tuple(sorted(run.args.items())), robot)
        if self._routes[0] != self.world.time:
            self._routes = (self.world.time, {})
        if key not in self._routes[1]:
            self._routes[1][key] = step_route(self, run, robot)
        return self._routes[1][key]


def _pick_up(ex: SimExecutor, run: StepRun) -> Skill:
    c, a = ex.cell, run.args
    robot = c.robots[a["robot"]]
    g = c.panel(a["part"])
    take: Skill = (
        PickUpEdge(robot, a["part"], tuple(g.pick), tuple(g.pick_in), g.thickness)
        if g is not None
        else PickUpAsItLies(robot, a["part"], c.bars[a["part"]])  # grasp from its stance
    )
    return Chain(
        "pick_up",
        [
            # a part that fell is picked up once it lies still (a retry: still for a while)
            Settle(a["part"], hold=SETTLE_HOLD if ex._attempt > 1 else 0.0),
            take,
            Navigate(robot, c.station),
        ],
    )


def _hand_off(ex: SimExecutor, run: StepRun) -> Skill:
    c, a = ex.cell, run.args
    giver, taker = c.robots[a["giver"]], c.robots[a["taker"]]
    g = c.panel(a["part"])
    if g is not None:  # the taker takes the edge it will place the panel by
        return HandOffEdge(giver, taker, a["part"], tuple(g.place), tuple(g.place_in), g.thickness)
    place_at = (ex.reach_top, ex.hole_height(a["part"]))  # the grasp is chosen for it
    hand = HandOff(giver, taker, a["part"], c.bars[a["part"]], place_at=place_at)
    if not ex.broken:
        return hand
    # a broken robot on the taker spot: the giver turns first, the spot with it
    broken = [c.robots[b] for b in sorted(ex.broken)]
    return Chain("hand_off", [GiverTurn(giver, taker, broken), hand])


def _place_joins(ex: SimExecutor, run: StepRun) -> Skill:
    """A held part onto every hole its place action joins, at its blueprint pose."""
    c = ex.cell
    robot = c.robots[run.args["robot"]]
    part = robot.holding or next(
        (str(v) for v in run.args.values() if str(v) in c.blueprint.parts), ""
    )
    # Dowels go into their holes' mouths, 3 mm short of seated: the press-fit pushes them home.
    short = 0.003 if c.fastener_kind(part) == "press_fit" else 0.0
    return PlaceJoins(
        robot, part, c.root, c.blueprint.parts[part][1], hole_pairs(c.blueprint, part), short=short
    )


def _place(ex: SimExecutor, run: StepRun) -> Skill:
    c, a = ex.cell, run.args
    spot = a["hole"]
    if ex.injector is not None:
        ex.injector.perceive(run, ex._attempt, ex.world.time)
    partner, target = c.spot_target(spot)  # the root or a part placed before it
    engage = None
    if c.fastener_kind(a["part"]) == "press_fit":  # the dowel's fit takes it, not a thread
        engage = partial(
            DowelFit.engage,
            part=a["part"],
            base_part=partner,
            target_in_base=target,
            axis=c.bars[a["part"]].axis_offset,
        )
    return PlaceAround(  # Place, from another spot where a broken robot blocks its own
        c.robots[a["robot"]],
        a["part"],
        partner,
        target,
        c.approach(spot),
        c.bars[a["part"]],
        engage=engage,
        broken=[c.robots[b] for b in sorted(ex.broken)],
        reach_top=ex.reach_top,
    )


def _screw(ex: SimExecutor, run: StepRun) -> Skill:
    c, a = ex.cell, run.args
    if c.panel(a["part"]) is not None or a["part"] in c.blueprint.carried:  # fasten.py
        from ikeabot.demo.panel_fasteners import panel_fasteners

        fasteners = panel_fasteners(c.blueprint, a["part"], c.layout.work)
        assert not isinstance(fasteners, str), fasteners  # refused by capability.py
        return Fasten(c.robots[a["robot"]], a["part"], fasteners)
    spot = ex._spot_of(a["part"])
    return ScrewAround(  # ScrewIn, from another spot where a broken robot blocks its own
        c.robots[a["robot"]],
        a["part"],
        c.bars[a["part"]],
        approach=c.approach(spot, tool=True),
        broken=[c.robots[b] for b in sorted(ex.broken)],
        reach_top=ex.reach_top,
    )


def _press_fit(ex: SimExecutor, run: StepRun) -> Skill:
    """Push the part's dowel end home into the hole the blueprint joins it at."""
    c, a = ex.cell, run.args
    robot = c.robots[a["robot"]]
    g = c.panel(a["part"])
    if g is not None:  # a panel on its dowels: by the edge it was placed by
        return PressJoins(robot, a["part"], tuple(g.place), tuple(g.place_in), g.thickness)
    spot = c.spot_of_part(a["part"])
    press = PressFit(
        robot,
        a["part"],
        c.root,
        c.target_in_root(spot),
        c.bars[a["part"]],
        approach=c.approach(spot, tool=True),
    )
    # A robot waiting at the hand-off spot leaves it first: the robot that placed the part
    # stands where this one presses, and takes the next part there (no tool step between).
    x, y, _ = robot.base_pose()
    tx, ty, _ = c.taker_spot()
    if math.hypot(x - tx, y - ty) > 0.3:
        return press
    return Chain("press_fit", [Navigate(robot, c.homes[a["robot"]], tuck=True), press])


#: The skill that executes each action kind of the standard library (the blueprint's
#: `kinds` map its actions to these): registration is data, keyed by what an action does.
SKILL_BUILDERS: Mapping[str, Callable[[SimExecutor, StepRun], Skill]] = MappingProxyType(
    {
        "pick_up": _pick_up,
        "hand_off": _hand_off,
        "place": _place,
        "place_joins": _place_joins,
        "take_tool": lambda ex, run: TakeTool(ex.cell.robots[run.args["robot"]]),
        "dock_tool": lambda ex, run: DockTool(ex.cell.robots[run.args["robot"]]),
        "screw": _screw,
        "press_fit": _press_fit,
        "team": lambda ex, run: ex.flip(run.robots),
        "carry_place": lambda ex, run: after_let_go(carry_place(ex, run), ex._attempt),
        "slide_place": slide_place,
    }
)
