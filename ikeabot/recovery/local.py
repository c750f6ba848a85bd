"""Local recovery: what a failed step attempt leaves is undone so that its retry can work."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.recovery.around import FlipAround, GiverTurn, PlaceAround, ScrewAround
from ikeabot.sim.skills.base import Chain, Phase, PhaseFactory, Skill
from ikeabot.sim.skills.recover import PickUpAsItLies
from ikeabot.sim.thread import ThreadState

if TYPE_CHECKING:
    from ikeabot.demo.cell import Cell
    from ikeabot.dispatch import StepRun
    from ikeabot.sim.world import World

#: How far (rad) a jammed screw is backed out before it is driven again, and how fast.
BACK_OUT = 2 * math.pi
BACK_OUT_RATE = 4 * math.pi


@dataclass(frozen=True)
class LocalRecovery:
    """One local recovery: its kind, the step, when, and what was done."""

    kind: str  # back_out | let_go | regrasp | reseat | side_grasp | lay_down | other_side | shift | other_spot
    step: str
    t: float
    detail: str

    def as_json(self, t0: float = 0.0) -> dict:
        return {
            "kind": self.kind,
            "step": self.step,
            "t": round(self.t - t0, 3),
            "detail": self.detail,
        }


def recover(cell: Cell, run: StepRun, kind: str | None, broken: set[str]) -> LocalRecovery | None:
    """Prepare the retry of a failed step attempt of library skill `kind`; None when there is
    nothing local to do (the retry, or a re-plan, decides)."""
    w = cell.world
    part = str(run.args.get("part", ""))
    robots = {n: cell.robots[n] for n in run.robots if n in cell.robots and n not in broken}
    if kind == "screw":
        th = w.threads.get(part)
        if isinstance(th, ThreadState) and not th.seated:
            th.jam_at = None
            _back_out(w, th)
            return LocalRecovery("back_out", run.step.text(), w.time, f"screw of {part} backed out")
        return None
    if kind == "team":
        let_go = []
        for name, r in robots.items():
            if r.holding is not None and not r.tool_held:
                r.release()
                let_go.append(name)
            r.open_to(0.076)
        if let_go:
            return LocalRecovery(
                "let_go", run.step.text(), w.time, f"{', '.join(let_go)} let go to grasp again"
            )
        return LocalRecovery("regrasp", run.step.text(), w.time, "grasp again")
    if kind == "carry_place":
        return _let_go_of_carried(cell, run, robots)
    if kind in ("pick_up", "hand_off") and part:
        if not any(r.holding == part for r in cell.robots.values()):
            for r in robots.values():
                if r.holding is None:
                    r.open_to(0.076)
            return LocalRecovery("regrasp", run.step.text(), w.time, f"{part} to be grasped again")
        return None
    if kind == "place" and part:
        if any(r.holding == part for r in robots.values()):
            return LocalRecovery("reseat", run.step.text(), w.time, f"{part} to be placed again")
    return None


def _let_go_of_carried(cell: Cell, run: StepRun, robots: dict) -> LocalRecovery | None:
    """A failed team carry: the hands still on its heavy part let go (it settles where they
    held it) and open, so that the step's preconditions (hands free) hold for its retry or a
    re-plan; held by two robots, the part is in no state the blueprint knows."""
    w = cell.world
    carried = {v for v in run.args.values() if v in cell.blueprint.carried}
    let_go, held = [], set()
    for name, r in robots.items():
        if r.holding is not None and r.holding in carried and not r.tool_held:
            held.add(r.release())
            r.open_to(0.076)
            let_go.append(name)
    if not let_go:
        return None
    what = ", ".join(sorted(held))
    return LocalRecovery(
        "let_go", run.step.text(), w.time, f"{', '.join(let_go)} let go of {what} to carry again"
    )


def let_go_of_held(cell: Cell, robots: Sequence[str]) -> tuple[LocalRecovery, list[str]] | None:
    """Before a re-plan again, when the first found no recipe: each of `robots` holding a
    part (not its tool) lets it fall (the blueprint has no action that puts a part down, so
    a part held where no step can use it leaves no recipe); the part is picked up again from
    where it comes to rest. The recovery and the robots that let go; None when no hand holds
    a part."""
    let_go: list[str] = []
    parts: list[str] = []
    for name in robots:
        r = cell.robots[name]
        if r.holding is not None and not r.tool_held:
            parts.append(r.release() or "")
            r.open_to(0.076)
            let_go.append(name)
    if not let_go:
        return None
    detail = ", ".join(f"{n} let go of {p}" for n, p in zip(let_go, parts))
    return LocalRecovery("let_go", "re-plan", cell.world.time, detail + " to re-plan"), let_go


def after_let_go(skill: Skill, attempt: int) -> Skill:
    """A team carry tried again (its hands let go of the part, `recover`): the hands back off
    the part first, so that tucking the arm for the new approach cannot knock it."""
    if attempt > 1 and len(skill.robots) > 1:
        return Chain(skill.name, [BackOff(skill.robots), skill])
    return skill


#: How a pick-up took its part, when not the usual way, as the recovery kind it counts as.
GRASP_KINDS = {
    "side": "side_grasp",
    "lay_down": "lay_down",
    "top_down_side": "other_side",
    "shift": "shift",
}


def grasp_choice(run: StepRun, skill: Skill, t: float) -> LocalRecovery | None:
    """A pick-up that took a fallen part another way than the usual top-down grasp (from
    its stance, from a free side), a screw driven, a part placed or handed over from another spot than its own (a broken
    robot stands there): recorded as a local recovery of its kind."""
    parts = skill.skills if isinstance(skill, Chain) else [skill]
    for sk in parts:
        if isinstance(sk, (ScrewAround, PlaceAround, GiverTurn, FlipAround)) and sk.turned():
            return LocalRecovery("other_spot", run.step.text(), t, sk.turned())
        if isinstance(sk, PickUpAsItLies) and sk.how in GRASP_KINDS:
            st = sk.stance.text() if sk.stance is not None else ""
            return LocalRecovery(
                GRASP_KINDS[sk.how], run.step.text(), t, f"{sk.part} {st}: {sk.how}"
            )
    return None


def _back_out(world, th: ThreadState) -> None:
    """Turn the screw back by BACK_OUT in small steps (a jump would drag the base part)."""
    left = [BACK_OUT]

    def hook(dt: float) -> bool:
        d = min(BACK_OUT_RATE * dt, left[0])
        th.turn(world, -d)
        th.quasi_static(world)
        left[0] -= d
        return left[0] > 1e-9

    world.substep_hooks.append(hook)


#: A part is at rest below these speeds (m/s, rad/s).
REST_SPEED, REST_SPIN = 0.01, 0.05


#: A part picked up again (a retry) must have lain still this long (s): a bar that landed on
#: its end can rest for a moment before it topples.
SETTLE_HOLD = 0.6


class _AtRest(Phase):
    """Done once the part has been at rest for `hold` seconds (at once when `hold` is 0 and
    it already is)."""

    name = "settle"
    timeout = 8.0

    def __init__(self, part: str, hold: float = 0.0) -> None:
        self.part = part
        self.hold = hold
        self.since: float | None = None

    def update(self, world: World, t: float) -> bool:
        v, w = world.part_velocity(self.part)
        if not (np.linalg.norm(v) < REST_SPEED and np.linalg.norm(w) < REST_SPIN):
            self.since = None
            return False
        if self.since is None:
            self.since = t
        return t - self.since >= self.hold


class Settle(Skill):
    """Wait until a part lies still (a dropped part is picked up where it came to rest);
    with `hold`, still for that long."""

    name = "settle"

    def __init__(self, part: str, hold: float = 0.0) -> None:
        super().__init__([])
        self.part = part
        self.hold = hold

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        return [("settle", lambda w: _AtRest(self.part, self.hold))]


class BackOff(Skill):
    """Before a failed team action is tried again: each robot draws its open hand back
    along its approach axis, clear of the part, so that its next approach (which starts by
    tucking the arm) cannot knock the part it is to grasp."""

    name = "back_off"

    def __init__(self, robots, distance: float = 0.08) -> None:
        super().__init__(robots)
        self.distance = distance

    def plan(self, world: World) -> list[tuple[str, PhaseFactory]]:
        from ikeabot.kinematics.ik import IkTarget
        from ikeabot.sim.skills.base import TcpMove

        def back(r) -> PhaseFactory:
            def make(w: World) -> Phase:
                T = r.tcp_pose()
                tgt = IkTarget(T[:3, 3] - T[:3, 2] * self.distance, T[:3, 2], T[:3, 0])
                return TcpMove(r, tgt, speed=0.12, whole_body=True, name="back_off")

            return make

        return [(f"back_off_{r.name}", back(r)) for r in self.robots]
