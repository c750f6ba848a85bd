"""One agent's view of the assembly: the replicated state every dispatcher loop keeps.

A `Board` changes only by applying bus messages, with deterministic rules, so all agents'
boards agree. It tracks which steps are pending, claimed, running or done, which robot runs
which episode, and the symbolic world state (ABPL interpreter state) that the steps' effects
and the world's observations build up. `choose` is the greedy rule of section VIII:

1. a step is ready when its predecessors in the partial order are done;
2. ready team steps (two robots or more) come first, then the others in plan order;
3. a robot takes a new episode only at rest, when its type fits every parameter of the
   episode and its own fluents agree with what the episode reads (delivery robots thus
   fetch and hand off, assembly robots place and screw, as their ABPL types say);
4. a team step may also reserve a robot that is finishing the last step of its episode:
   it finishes and then joins (and takes nothing else meanwhile);
5. a robot is not bound to an episode that waits for episodes nobody else could do
   (so a lone assembly robot does not take the tool while legs still need placing);
6. a step that gave up because robots busy with other steps were in its way (`Done.blocked_by`)
   costs no attempt: it is held until those steps are done, then retried (its robots wait
   meanwhile, so two steps whose work spots block each other run one after the other, not into
   a deadlock; a blocking step that fails and is retried keeps it held, so two steps that gave
   up on each other do not start again together).
7. a robot the plan names in a team step still pending that its robots all begin at rest (a
   carry, a flip) takes no episode the plan puts after that step (it would not be at rest
   when the team step needs it).
8. with a route model, two or more steps given out in the same moment that each have one
   robot to choose get their robots jointly (least travel, no crossing routes:
   `ikeabot.dispatch.assign`), from the robots rules 1-7 gave them and those left idle.
9. rule 5 made strict for episodes the robot could do itself: `r` takes an episode that
   waits for unbound episodes of a type `r` fits only if another robot is free for each of
   them now (at rest, or one step left of its only episode), so that `r` does not sit on a
   tool waiting for a part it would have to place itself.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

from abpl.interp import State, StepError
from abpl.interp.state import Env
from abpl.lift.recipe import RecipeStep
from abpl.sema.model import ActionInfo, Instance
from ikeabot.dispatch.assign import Choice, RouteModel, joint_assignment, routes_of
from ikeabot.dispatch.bus import Abort, Claim, Done, Message, Start, Value
from ikeabot.dispatch.effects import Fluent, effect_writes, read_write_sets
from ikeabot.dispatch.plan import DispatchPlan, Episode, owned_state

PENDING, CLAIMED, RUNNING, DONE, FAILED = "pending", "claimed", "running", "done", "failed"


@dataclass(frozen=True)
class StepRun:
    """A step as a robot executes it: the robots that really run it, every argument bound."""

    index: int
    step: RecipeStep  # with the robots that run it
    action: str
    robots: tuple[str, ...]  # in slot order
    args: dict[str, str]  # parameter / member symbol -> object path
    reads: frozenset[Fluent]
    writes: frozenset[Fluent]


@dataclass(frozen=True)
class StepEvent:
    index: int
    action: str
    text: str
    robots: tuple[str, ...]
    start: float
    end: float
    ok: bool
    attempt: int
    message: str = ""


@dataclass
class Board:
    plan: DispatchPlan
    max_attempts: int = 3
    routes: RouteModel | None = None  # rule 8
    state: State = field(init=False)
    status: list[str] = field(init=False)
    attempts: list[int] = field(init=False)
    claims: dict[int, Claim] = field(init=False, default_factory=dict)
    running: dict[int, tuple[Claim, float]] = field(init=False, default_factory=dict)
    ep_robot: dict[int, str] = field(init=False, default_factory=dict)
    robot_eps: dict[str, list[int]] = field(init=False, default_factory=dict)
    robot_step: dict[str, int] = field(init=False, default_factory=dict)
    robot_claim: dict[str, int] = field(init=False, default_factory=dict)
    free_since: dict[str, float] = field(init=False, default_factory=dict)
    events: list[StepEvent] = field(init=False, default_factory=list)
    rejected: int = field(init=False, default=0)
    aborted: str | None = field(init=False, default=None)
    version: int = field(init=False, default=0)
    mismatches: list[str] = field(init=False, default_factory=list)
    held: dict[int, frozenset[int]] = field(init=False, default_factory=dict)  # rule 6

    def __post_init__(self) -> None:
        self.interp = self.plan.interp
        self.state = self.plan.states[0].copy()
        n = len(self.plan.steps)
        self.status = [PENDING] * n
        self.attempts = [0] * n
        for r in self.plan.robots:
            self.robot_eps[r] = []
            self.free_since[r] = 0.0
        self._preds = [self.plan.order.preds(j) for j in range(n)]

    # ---- queries ----
    @property
    def finished(self) -> bool:
        return all(s == DONE for s in self.status)

    def ready(self, j: int) -> bool:
        return (
            self.status[j] == PENDING
            and j not in self.held
            and all(self.status[i] == DONE for i in self._preds[j])
        )

    def idle(self, r: str) -> bool:
        return r not in self.robot_step

    def finishing(self, r: str) -> bool:
        """Busy with the last step of its only unfinished episode."""
        j = self.robot_step.get(r)
        eps = self.robot_eps[r]
        return j is not None and len(eps) == 1 and self.plan.episodes[eps[0]].steps[-1] == j

    def mapping(self, j: int) -> dict[str, str | None]:
        return {
            sl.robot: self.ep_robot.get(self.plan.slot_episode[(j, sl.robot)])
            for sl in self.plan.slots[j]
        }

    def projected_own(self, r: str) -> dict:
        """The robot's own fluents once its running step (if any) has had its effects."""
        st = self.state
        j = self.robot_step.get(r)
        if j is not None:
            c = self.running[j][0]
            action, env = self._bind(j, dict(c.robots))
            st = self.interp.apply(st, action, env)
        return owned_state(st, r, self.plan.robots)

    def concrete(self, j: int, mapping: Mapping[str, str]) -> StepRun:
        action, env = self._bind(j, mapping)
        reads, writes = read_write_sets(action, env)
        step = self.plan.concrete(j, mapping)
        args = {k: v.path for k, v in env.items() if isinstance(v, Instance)}
        robots = tuple(mapping[sl.robot] for sl in self.plan.slots[j])
        return StepRun(j, step, step.action, robots, args, reads, writes)

    def failing(self, j: int, mapping: Mapping[str, str]) -> list[str]:
        """Preconditions of step j (with these robots) that the tracked state does not meet."""
        action, env = self._bind(j, mapping)
        return [
            f"line {c.span.line}"
            for c in self.interp.failing_preconditions(self.state, action, env)
        ]

    def _bind(self, j: int, mapping: Mapping[str, str]) -> tuple[ActionInfo, Env]:
        step = self.plan.concrete(j, mapping)
        action, env = self.interp.bind(step)
        return action, self.interp.complete(self.state, action, env) or env

    # ---- the greedy rule ----
    def _waits(self, ep: int) -> bool:
        g = self.plan.episodes[ep].group
        return any(e not in self.ep_robot for e in self.plan.group_deps[g])

    def _safe(self, ep: Episode, r: str, also: set[str]) -> bool:
        pend = [e for e in self.plan.group_deps[ep.group] if e not in self.ep_robot]
        if not pend:
            return True
        blocked = {q for q, eps in self.robot_eps.items() if any(self._waits(e) for e in eps)}
        blocked |= {r} | also
        others = [q for q in self.plan.robots if q not in blocked]
        # rule 9: one that `r` could do itself needs another robot free for it now, so that
        # `r` does not sit on a tool waiting for a part it would have to place
        free = [q for q in others if self._at_rest(q)]
        return all(
            any(
                self.plan.type_fits(self.plan.episodes[e], q)
                for q in (free if self.plan.type_fits(self.plan.episodes[e], r) else others)
            )
            for e in pend
        )

    def _at_rest(self, q: str) -> bool:
        """At rest, or with one unfinished episode of which one step is left (running,
        claimed or still to claim): free for a new episode once that step is done."""
        eps = self.robot_eps[q]
        if not eps:
            return self.idle(q) and q not in self.robot_claim
        left = [i for i in self.plan.episodes[eps[0]].steps if self.status[i] != DONE]
        return len(eps) == 1 and len(left) <= 1

    def _kept_for_team(self, ep: Episode, r: str) -> bool:
        """Rule 7: `r` is named in a team step still pending that the plan puts before `ep`
        (the team step needs `r` at rest, and `ep` may wait on it: the stool's deliverer
        fetching a lower leg while the carry of the lower top waits for it)."""
        first = ep.steps[0]
        return any(
            self.status[j] == PENDING
            and self.plan.is_team(j)
            and any(sl.robot == r for sl in self.plan.slots[j])
            and self._from_rest(j)
            for j in range(first)
        )

    def _from_rest(self, j: int) -> bool:
        """Every robot of step j begins an episode with it (a carry or a flip; not a
        hand-off, whose giver is holding the part it fetched)."""
        return all(self.plan.episode_of(j, sl.robot).steps[0] == j for sl in self.plan.slots[j])

    def can_take(self, ep: Episode, r: str, team: bool, also: set[str]) -> bool:
        if r in self.robot_claim or not self.plan.type_fits(ep, r):
            return False
        if not team and self._kept_for_team(ep, r):
            return False
        if self.robot_eps[r] or not self.idle(r):
            if not (team and self.finishing(r)):
                return False
        return self.plan.state_fits(ep, self.projected_own(r)) and self._safe(ep, r, also)

    def _candidates(self, j: int, taken: set[str]) -> dict[str, str] | None:
        team = self.plan.is_team(j)
        out: dict[str, str] = {}
        for sl in self.plan.slots[j]:
            ep = self.plan.episode_of(j, sl.robot)
            r = self.ep_robot.get(ep.id)
            if r is not None:
                if r in taken or r in out.values() or r in self.robot_claim or not self.idle(r):
                    return None
                if self.robot_eps[r][:1] != [ep.id]:
                    return None
                out[sl.robot] = r
                continue
            pool = sorted(self.plan.robots, key=lambda q: (not self.idle(q), self.free_since[q], q))
            chosen = next(
                (
                    q
                    for q in pool
                    if q not in taken
                    and q not in out.values()
                    and self.can_take(ep, q, team, set(out.values()))
                ),
                None,
            )
            if chosen is None:
                return None
            out[sl.robot] = chosen
        return out

    def choose(self, now: float, joint: bool = True) -> list[Claim]:
        """The claims the greedy rule makes now (each robot in at most one); `joint`: with
        rule 8 (the same steps, robots chosen jointly)."""
        if self.aborted is not None:
            return []
        ready = [j for j in range(len(self.status)) if self.ready(j)]
        ready.sort(key=lambda j: (not self.plan.is_team(j), j))
        taken = set(self.robot_claim)
        out = []
        for j in ready:
            m = self._candidates(j, taken)
            if m is None:
                continue
            lead = next((m[sl.robot] for sl in self.plan.slots[j] if self.idle(m[sl.robot])), None)
            if lead is None:
                continue
            out.append(Claim(j, lead, tuple(m.items()), now))
            taken |= set(m.values())
        if joint and self.routes is not None:
            return self._joint(out, now)
        return out

    def _free_slot(self, j: int) -> str | None:
        """The one slot (planned robot) of step j whose episode has no robot yet, if one."""
        free = [
            sl.robot
            for sl in self.plan.slots[j]
            if self.plan.slot_episode[(j, sl.robot)] not in self.ep_robot
        ]
        return free[0] if len(free) == 1 else None

    def _joint(self, claims: list[Claim], now: float) -> list[Claim]:
        """Rule 8: the claims' one-robot choices made jointly (`joint_assignment`)."""
        assert self.routes is not None
        picks = {c.step: s for c in claims if (s := self._free_slot(c.step)) is not None}
        # (a single choice left after an earlier claim of this moment stays greedy: see
        # docs/dispatcher.md, rule 8, "Not done")
        if len(picks) < 2:
            return claims
        given = {c.step: dict(c.robots) for c in claims}
        taken = set(self.robot_claim) | {r for m in given.values() for r in m.values()}
        pool = {given[j][s] for j, s in picks.items()} | {
            q for q in self.plan.robots if q not in taken and self.idle(q)
        }
        order = sorted(pool, key=lambda q: (not self.idle(q), self.free_since[q], q))
        choices = []
        for j, s in picks.items():
            others = {p: r for p, r in given[j].items() if p != s}
            ep = self.plan.episode_of(j, s)
            team = self.plan.is_team(j)
            cands = tuple(
                q
                for q in order
                if q not in others.values()
                and (q == given[j][s] or self.can_take(ep, q, team, set(others.values())))
            )
            choices.append(Choice(j, cands, given[j][s]))

        def route(j: int, q: str):
            m = {**given[j], picks[j]: q}
            return self.routes.route(self.concrete(j, m), q)  # type: ignore[union-attr]

        # what was given out in this same moment: its robots drive now too
        now_given = [c for c in self.claims.values() if c.t == now]
        now_given += [c for c, t in self.running.values() if t == now]
        out_now = {
            c.step: (self.concrete(c.step, dict(c.robots)), [r for _, r in c.robots])
            for c in now_given
        }
        out_now |= {
            c.step: (self.concrete(c.step, given[c.step]), list(given[c.step].values()))
            for c in claims
            if c.step not in picks
        }
        chosen = joint_assignment(choices, route, routes_of(out_now, self.routes))
        out = []
        for c in claims:
            if c.step not in picks:
                out.append(c)
                continue
            m = {**given[c.step], picks[c.step]: chosen[c.step]}
            slots = self.plan.slots[c.step]
            lead = next((m[sl.robot] for sl in slots if self.idle(m[sl.robot])), None)
            if lead is not None:
                out.append(Claim(c.step, lead, tuple(m.items()), c.t))
        return out

    def valid(self, c: Claim) -> bool:
        j = c.step
        if not (0 <= j < len(self.status)) or not self.ready(j):
            return False
        m = dict(c.robots)
        if set(m) != {sl.robot for sl in self.plan.slots[j]} or len(set(m.values())) != len(m):
            return False
        if c.lead not in m.values() or not self.idle(c.lead):
            return False
        team = self.plan.is_team(j)
        also: set[str] = set()
        for sl in self.plan.slots[j]:
            r = m[sl.robot]
            if r not in self.plan.robots or r in self.robot_claim:
                return False
            ep = self.plan.episode_of(j, sl.robot)
            bound = self.ep_robot.get(ep.id)
            if bound is not None:
                if bound != r or not self.idle(r) or self.robot_eps[r][:1] != [ep.id]:
                    return False
            elif not self.can_take(ep, r, team, also):
                return False
            also.add(r)
        return True

    def startable(self, j: int) -> bool:
        c = self.claims.get(j)
        if c is None:
            return False
        for planned, r in c.robots:
            ep = self.plan.slot_episode[(j, planned)]
            if not self.idle(r) or self.robot_eps[r][:1] != [ep]:
                return False
        return True

    def stuck(self) -> bool:
        return (
            not self.finished
            and self.aborted is None
            and not self.running
            and not any(self.startable(j) for j in self.claims)
            and not self.choose(0.0, joint=False)
        )

    # ---- applying messages ----
    def apply(self, msg: Message) -> bool:
        self.version += 1
        if isinstance(msg, Claim):
            return self._claim(msg)
        if isinstance(msg, Start):
            return self._start(msg)
        if isinstance(msg, Done):
            return self._done(msg)
        if isinstance(msg, Abort):
            self.aborted = self.aborted or msg.reason
            return True
        return False

    def _claim(self, c: Claim) -> bool:
        if self.aborted is not None or not self.valid(c):
            self.rejected += 1
            return False
        j = c.step
        self.status[j] = CLAIMED
        self.claims[j] = c
        for planned, r in c.robots:
            ep = self.plan.slot_episode[(j, planned)]
            if ep not in self.ep_robot:
                self.ep_robot[ep] = r
                self.robot_eps[r].append(ep)
            self.robot_claim[r] = j
        return True

    def _start(self, s: Start) -> bool:
        if not self.startable(s.step):
            self.rejected += 1
            return False
        c = self.claims.pop(s.step)
        self.status[s.step] = RUNNING
        self.running[s.step] = (c, s.t)
        for _, r in c.robots:
            self.robot_claim.pop(r, None)
            self.robot_step[r] = s.step
        return True

    def _done(self, d: Done) -> bool:
        if d.step not in self.running:
            self.rejected += 1
            return False
        j = d.step
        c, t0 = self.running.pop(j)
        m = dict(c.robots)
        ok, message = d.ok, d.message
        action, env = self._bind(j, m)
        observed = {k: self._value(v) for k, v in d.observed}
        busy = frozenset(
            self.robot_step[r] for r in d.blocked_by if not ok and self.robot_step.get(r, j) != j
        )
        if not busy:
            self.attempts[j] += 1
        else:
            message = (
                f"{message} (held until step {', '.join(str(i + 1) for i in sorted(busy))} ends)"
            )
        if ok:
            predicted = self.interp.apply(self.state, action, env)
            wrong = [
                f"{'.'.join(k)} is {_show(v)}, expected {_show(predicted.values.get(k))}"
                for k, v in observed.items()
                if k in {effect_writes(e, env) for e in action.post}
                and not _same(v, predicted.values.get(k))
            ]
            if wrong:
                ok, message = False, "the world disagrees: " + "; ".join(wrong)
                self.mismatches.append(f"step {j + 1}: {message}")
            else:
                self.state = predicted
        if ok:  # steps that waited for this one to be done may go again
            for i in list(self.held):
                self.held[i] -= {j}
                if not self.held[i]:
                    del self.held[i]
        if not ok:
            for k, v in observed.items():  # the world as it is now
                if k in self.state.values:
                    self.state.values[k] = v
        robots = tuple(m[sl.robot] for sl in self.plan.slots[j])
        self.events.append(
            StepEvent(
                j,
                self.plan.steps[j].step.action,
                self.plan.concrete(j, m).text(),
                robots,
                t0,
                d.t,
                ok,
                self.attempts[j],
                message,
            )
        )
        for r in robots:
            self.robot_step.pop(r, None)
            self.free_since[r] = d.t
        if ok:
            self.status[j] = DONE
            for planned, r in c.robots:
                ep = self.plan.slot_episode[(j, planned)]
                if self.plan.episodes[ep].steps[-1] == j and ep in self.robot_eps[r]:
                    self.robot_eps[r].remove(ep)
            return True
        # Reservations that counted on these robots finishing their episodes: void them.
        for i, other in sorted(self.claims.items()):
            if any(r in robots for _, r in other.robots):
                self._cancel(i)
        if busy:
            self.status[j] = PENDING
            self.held[j] = busy
        elif self.attempts[j] >= self.max_attempts:
            self.status[j] = FAILED
            self.aborted = (
                f"step {j + 1} `{self.plan.steps[j].text()}` failed "
                f"{self.attempts[j]} times: {message}"
            )
        else:
            self.status[j] = PENDING  # retried by the same robots (its episodes stay bound)
        return True

    def _cancel(self, j: int) -> None:
        """Withdraw the accepted claim of step j (not started) and the episodes it bound."""
        c = self.claims.pop(j)
        self.status[j] = PENDING
        for planned, r in c.robots:
            self.robot_claim.pop(r, None)
            ep = self.plan.slot_episode[(j, planned)]
            if all(self.status[i] == PENDING for i in self.plan.episodes[ep].steps):
                self.ep_robot.pop(ep, None)
                if ep in self.robot_eps[r]:
                    self.robot_eps[r].remove(ep)

    def _value(self, v: Value):
        if isinstance(v, str):
            inst = self.plan.model.lookup(v)
            if inst is None:
                raise StepError(f"observed value `{v}` is no object")
            return inst
        return v

    def goals_hold(self) -> bool:
        return self.interp.goals_hold(self.state)


def _same(a, b) -> bool:
    if isinstance(a, Instance) or isinstance(b, Instance):
        return a is b
    return a == b


def _show(v) -> str:
    return v.path if isinstance(v, Instance) else str(v)
