"""`ikeabot demo KIT`: kit -> preplanner -> blueprint -> ABPL solve -> dispatcher -> sim.

One in-memory pipeline: the kit is loaded once, `make_blueprint` gives the blueprint as
values (poses, joins, ABPL program, team action), the ABPL compiler solves the program text
into a recipe, `check_buildable` stops a kit the robots cannot build before simulation (exit
3), the dispatcher derives the partial order and runs one agent per robot, and their steps
run as skills in the pybullet world. Files are outputs only: blueprint/ (poses.json,
blueprint.abpl, blueprint.png), recipe.abpl, report.json, trace.csv, gantt.png, assembly.gif.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ikeabot.blueprint.durations import seconds_of_kind
from ikeabot.demo.blueprint import Blueprint, make_blueprint
from ikeabot.demo.capability import check_buildable
from ikeabot.demo.cell import Cell, build_cell, cell_work_frame
from ikeabot.demo.executor import SimExecutor
from ikeabot.faults import FaultPlan, FaultSpec
from ikeabot.faults.inject import Injector
from ikeabot.monitor import world_state
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError, Problem, ProblemSink
from ikeabot.recovery import CrewCannotFinish, ReplanStart, replan_freeing_hands
from ikeabot.recovery.around import BLOCKED_FOR_GOOD
from ikeabot.recovery.streak import failing_streak, out_of_time
from ikeabot.sim.bodies import spin_axis
from ikeabot.sim.world import DEMO_STEPPING, Stepping
from ikeabot.transforms import angle_between, inv

DEFAULT_ROBOTS = ("deliverer", "assembler", "assembler_2")
POSITION_TOL, ROTATION_TOL_DEG = 0.005, 3.0


@dataclass
class DemoOptions:
    kit: Path
    out: Path
    seed: int = 0
    gui: bool = False
    robots: Sequence[str] = DEFAULT_ROBOTS
    max_time: float = 900.0
    frame_period: float = 1.0  # simulated seconds between GIF frames
    gif_fps: float = 12.0
    progress: bool = True
    stepping: Stepping = DEMO_STEPPING
    faults: FaultSpec = field(default_factory=FaultSpec)
    max_replans: int = 6


@dataclass
class DemoResult:
    success: bool
    report: dict
    out: Path
    messages: list[str] = field(default_factory=list)
    verdict: str | None = None  # set when the robots still working cannot finish


@dataclass
class _Segment:
    """One dispatch of a recipe: the first plan, then one per re-plan."""

    plan: object
    crew: object
    results: list = field(default_factory=list)
    reason: str = ""


def solve_blueprint(bp: Blueprint, filename: str = "blueprint.abpl"):
    """The ABPL phase, in memory: check, lower, plan, lift and replay the blueprint's text."""
    from abpl.pipeline import solve_text

    sol = solve_text(bp.abpl_text, filename)
    if sol.status == "errors":
        diags = sol.sink.sorted() if sol.sink is not None else []
        first = diags[0].message if diags else "errors"
        raise BackendError(
            Problem(f"the generated blueprint does not compile: {first}", filename, exit_code=70)
        )
    if sol.status not in ("solved", "solved-optimally"):
        raise BackendError(
            Problem(
                f"no recipe ({sol.status}) {sol.detail}".strip(),
                filename,
                exit_code=EXIT_CANNOT_BUILD,
            )
        )
    return sol


def _pose_error(
    T: np.ndarray, goal: np.ndarray, axis: tuple[np.ndarray, np.ndarray] | None
) -> dict[str, float]:
    """Position and rotation error of a part frame `T` against `goal`; for a part that is a
    solid of revolution about `axis` (point, direction; part frame) a turn about that axis
    is no error: the rotation error is the axis's tilt and the position is that of the
    axis point nearest the part frame's origin."""
    if axis is None:
        return {
            "position_m": float(np.linalg.norm(T[:3, 3] - goal[:3, 3])),
            "rotation_deg": math.degrees(angle_between(T[:3, :3], goal[:3, :3])),
        }
    p, a = axis
    c = p - float(np.dot(p, a)) * a
    cos = float(np.clip(np.dot(T[:3, :3] @ a, goal[:3, :3] @ a), -1.0, 1.0))
    return {
        "position_m": float(
            np.linalg.norm(T[:3, :3] @ c + T[:3, 3] - goal[:3, :3] @ c - goal[:3, 3])
        ),
        "rotation_deg": math.degrees(math.acos(cos)),
    }


def pose_errors(cell: Cell) -> dict[str, dict]:
    """Every part's kit frame against its blueprint pose, in the base part's frame (the part
    placed at a spot is compared with the pose the blueprint gives that spot)."""
    from ikeabot.monitor.mapping import hole_of
    from ikeabot.sim.thread import ThreadState

    w = cell.world
    T_root = w.part_pose(cell.root)
    out = {cell.root: {"position_m": 0.0, "rotation_deg": 0.0, "spot": None}}
    for spot, planned in sorted(cell.bar_spots().items()):
        target = cell.target_in_root(spot)
        part = next(
            (
                p
                for p, th in w.threads.items()
                if isinstance(th, ThreadState) and hole_of(cell, th) == spot
            ),
            planned,
        )
        kit_frame = inv(cell.bar_in_part(part))
        T = inv(T_root) @ w.part_pose(part) @ kit_frame
        axis = spin_axis(cell.blueprint.part_type(part))
        bar = cell.bars[part]
        # a turn of the bar that leaves it the same is no error: the nearest one counts
        errors = [_pose_error(T, target @ bar.turned(k) @ kit_frame, axis) for k in bar.turns]
        out[part] = {**min(errors, key=lambda e: e["rotation_deg"]), "spot": spot}
    for part, (_type, planned_pose) in sorted(cell.blueprint.parts.items()):
        if part in out:
            continue  # a part not on the base part: against its blueprint pose
        T = inv(T_root) @ w.part_pose(part) @ inv(cell.bar_in_part(part))
        out[part] = {
            "position_m": float(np.linalg.norm(T[:3, 3] - planned_pose[:3, 3])),
            "rotation_deg": math.degrees(angle_between(T[:3, :3], planned_pose[:3, :3])),
            "spot": None,
        }
    return out


def run_demo(opts: DemoOptions, log: Callable[[str], None] = print) -> DemoResult:
    from abpl.lift.recipe import recipe_text
    from ikeabot.dispatch import Crew, DispatchPlan, makespan_bound, message_json
    from ikeabot.kit import load_kit
    from ikeabot.sim.world import World

    t_wall = time.perf_counter()
    out = opts.out
    out.mkdir(parents=True, exist_ok=True)
    wall: dict[str, float] = {}

    t = time.perf_counter()
    problems = ProblemSink()  # the kit's warnings (a hole off its part, ...), shown first
    kit = load_kit(opts.kit, problems)
    for warning in problems.warnings:
        log(warning.render())
    bp = make_blueprint(kit, opts.robots, work=cell_work_frame)
    _check_faults(opts.faults, [d.name for d in bp.robots], bp)
    bp.write(out / "blueprint")
    wall["preplan_s"] = time.perf_counter() - t
    log(f"preplanner: {len(bp.parts)} parts, {len(bp.joins)} joins -> {out / 'blueprint'}")

    t = time.perf_counter()
    sol = solve_blueprint(bp, str(out / "blueprint" / "blueprint.abpl"))
    model = sol.lowered.model
    (out / "recipe.abpl").write_text(recipe_text(sol.steps), encoding="utf-8")
    wall["solve_s"] = time.perf_counter() - t
    log(f"abpl solve: {len(sol.steps)} steps ({sol.planner}, {sol.time_s:.2f} s)")

    work = cell_work_frame(bp)
    check_buildable(bp, sol.steps, work)
    flip = bp.team_action
    plan = DispatchPlan.build(model, sol.steps)
    log(
        f"dispatcher: {len(plan.episodes)} episodes, {len(plan.order.reduced().edges)} "
        f"ordering constraints, robots {', '.join(f'{r} ({i.role})' for r, i in plan.robots.items())}"
    )

    from ikeabot.demo.cell import plan_layout

    layout = plan_layout(bp, {r: i.type.name for r, i in plan.robots.items()})
    world = World.with_stepping(
        opts.stepping,
        gui=opts.gui,
        frame_period=None if opts.frame_period <= 0 else opts.frame_period,
        camera=layout.camera,
    )
    try:
        cell = build_cell(world, bp, layout, opts.seed)
        world.step(10)  # let the parts settle on the floor and the platform
        injector = (
            None
            if opts.faults.empty
            else Injector(FaultPlan(opts.faults, opts.seed), dict(cell.robots), world.time)
        )
        world.faults = injector
        ex = SimExecutor(cell, injector)
        t, cpu = time.perf_counter(), time.process_time()
        sim_t0 = world.time
        t_end = world.time + opts.max_time
        segments: list[_Segment] = []
        replans: list[dict] = []
        verdict: str | None = None
        last_start: ReplanStart | None = None
        cur_bp, cur_plan, cur_model = bp, plan, model
        while True:
            crew = Crew(cur_plan, ex)
            seg = _Segment(cur_plan, crew)
            segments.append(seg)
            ex.results = seg.results
            interrupted, why = _loop(world, crew, ex, opts, len(cur_plan.steps), t_end)
            b = crew.observer
            if interrupted or (b.finished and b.goals_hold()):
                break
            every = [e for sg in segments for e in sg.crew.observer.events]
            if world.time >= t_end:  # never a silent stop: why it did not finish
                verdict = out_of_time(opts.max_time, every)
                log(f"verdict at {world.time - sim_t0:.1f} s: {verdict}")
                break
            if len(replans) >= opts.max_replans:
                verdict = f"gave up after {len(replans)} re-plans ({why})"
                break
            if BLOCKED_FOR_GOOD in why:  # a broken robot never moves: a re-plan cannot help
                verdict = why
                log(f"verdict at {world.time - sim_t0:.1f} s: {verdict}")
                break
            streak = failing_streak(every)
            if streak is not None:  # failing on and on, each time a little differently
                verdict = streak.verdict()
                log(f"verdict at {world.time - sim_t0:.1f} s: {verdict}")
                break
            ex.abort_all(f"re-planning: {why}")
            ex.drain()
            world.step(int(round(0.5 / world.dt)))  # what was let go comes to rest
            observed = world_state(cell, cur_model)
            start = ReplanStart.of(why, observed, cell)
            if start.repeats(last_start):  # the same failure from the same state
                verdict = f"a re-plan would repeat the failed step unchanged ({why})"
                log(f"verdict at {world.time - sim_t0:.1f} s: {verdict}")
                break
            last_start = start
            working = [r for r in cur_plan.robots if r not in ex.broken]
            t_plan = time.perf_counter()
            try:  # hands holding parts no recipe can use let go, once (docs/faults.md)
                rp, freed = replan_freeing_hands(
                    cur_bp,
                    working,
                    cell,
                    cur_model,
                    lambda: world.step(int(2.0 / world.dt)),
                    work,
                    belief=b.state.values,
                )
            except CrewCannotFinish as err:
                verdict = err.message
                log(f"re-plan at {world.time - sim_t0:.1f} s ({why}): {verdict}")
                break
            if freed is not None:
                ex.recoveries.append(freed[0])
                for name in freed[1]:
                    ex.watch.forget(name)
            cur_bp, sol_r = rp.blueprint, rp.solution
            cur_model = sol_r.lowered.model
            cur_plan = DispatchPlan.build(cur_model, sol_r.steps, rest=plan.rest)
            ex.kinds = cur_bp.kinds
            replans.append(
                {
                    "t": round(world.time - sim_t0, 3),
                    "reason": why,
                    "robots": working,
                    "steps": len(sol_r.steps),
                    "recipe": [s.text() for s in sol_r.steps],
                    "observed_changes": [f"{p}.{k} = {v}" for p, k, v in rp.initial],
                    "solve_s": round(time.perf_counter() - t_plan, 3),
                }
            )
            log(
                f"re-plan at {world.time - sim_t0:.1f} s ({why}): {len(sol_r.steps)} steps "
                f"for {', '.join(working)}"
            )
        wall["simulate_s"] = time.perf_counter() - t
        wall["simulate_cpu_s"] = time.process_time() - cpu  # this process's CPU (bench/)
        if verdict is None and not interrupted:
            world.step(int(round(1.0 / world.dt)))  # one second to settle before measuring
        else:
            ex.abort_all("stopped")
            ex.drain()
            world.step(int(round(1.0 / world.dt)))  # parts at rest before measuring
        board = segments[0].crew.observer
        last = segments[-1].crew.observer
        events = [e for sg in segments for e in sg.crew.observer.events]
        makespan = max((e.end for e in events), default=world.time) - sim_t0
        errors = pose_errors(cell)
        upright = cell.finished()
        ok_steps = {e.index: e for e in board.events if e.ok}
        durations = [
            ok_steps[j].end - ok_steps[j].start if j in ok_steps else 0.0
            for j in range(len(plan.steps))
        ]
        bound = makespan_bound(plan, durations)
        within = all(
            v["position_m"] <= POSITION_TOL and v["rotation_deg"] <= ROTATION_TOL_DEG
            for v in errors.values()
        )
        success = (
            not interrupted
            and verdict is None
            and bool(last.finished and last.goals_hold() and upright and within)
        )
        t = time.perf_counter()
        from ikeabot.demo.outputs import write_gantt, write_gif, write_trace

        n_trace = write_trace(out / "trace.csv", world.trace, sim_t0)
        write_gantt(
            out / "gantt.png",
            events,
            list(plan.robots),
            {r: i.role for r, i in plan.robots.items()},
            makespan,
            bound.value,
            flip or "",
            f"{kit.name} assembly",
        )
        n_frames = write_gif(out / "assembly.gif", world.frames, opts.gif_fps)
        (out / "messages.jsonl").write_text(
            "".join(
                json.dumps(message_json(m, sim_t0)) + "\n"
                for sg in segments
                for m in sg.crew.bus.log
            ),
            encoding="utf-8",
        )
        wall["outputs_s"] = time.perf_counter() - t
        report = {
            "success": success,
            "interrupted": interrupted,  # stopped by Ctrl-C or SIGTERM: a partial report
            "makespan_s": round(makespan, 3),
            "lower_bound_s": round(bound.value, 3),
            "ratio": round(makespan / bound.value, 4) if bound.value else None,
            "bound": bound.as_json(),
            "upright": upright,
            "goals_hold": last.goals_hold(),
            "aborted": last.aborted,
            "verdict": verdict,
            "seed": opts.seed,
            "kit": str(opts.kit),
            "team_action": flip,
            "robots": {r: i.role for r, i in plan.robots.items()},
            "steps": [
                {
                    "plan": k,
                    "step": e.index + 1,
                    "action": e.action,
                    "text": e.text,
                    "robots": list(e.robots),
                    "start": round(e.start - sim_t0, 3),
                    "end": round(e.end - sim_t0, 3),
                    "duration": round(e.end - e.start, 3),
                    "ok": e.ok,
                    "attempt": e.attempt,
                    "message": e.message,
                    "phases": _phases(_by_index(sg.results), e),
                }
                for k, sg in enumerate(segments)
                for e in sg.crew.observer.events
            ],
            "faults": {
                "spec": opts.faults.text(),
                "injected": [f.as_json(sim_t0) for f in ex.injector.plan.injected]
                if ex.injector
                else [],
                "divergences": [
                    {
                        "kind": d.kind,
                        "robot": d.robot,
                        "t": round(d.t - sim_t0, 3),
                        "message": d.message,
                    }
                    for d in ex.divergences
                ],
                "local_recoveries": [r.as_json(sim_t0) for r in ex.recoveries],
                "replans": replans,
                "broken": sorted(ex.broken),
            },
            "final_pose_error": {
                p: {k: (round(v, 6) if isinstance(v, float) else v) for k, v in d.items()}
                for p, d in errors.items()
            },
            "tolerance": {"position_m": POSITION_TOL, "rotation_deg": ROTATION_TOL_DEG},
            "durations_by_action": _by_action(events, bp.kinds),
            "partial_order": plan.order.reduced().as_json(),
            "episodes": [
                {"robot": e.robot, "steps": [j + 1 for j in e.steps], "group": e.group}
                for e in plan.episodes
            ],
            "recipe": [s.text() for s in sol.steps],
            "trace": {"file": "trace.csv", "samples": n_trace, "hz": world.trace_hz},
            "gif": {"file": "assembly.gif", "frames": n_frames},
            "sim_time_s": round(world.time, 3),
            "wall_s": {
                k: round(v, 2) for k, v in {**wall, "total_s": time.perf_counter() - t_wall}.items()
            },
            "mismatches": [m for sg in segments for m in sg.crew.observer.mismatches],
            "robot_contacts_s": _contact_spans(world.robot_contacts, 1.0 / world.trace_hz),
        }
        (out / "report.json").write_text(json.dumps(report, indent=2) + "\n", encoding="utf-8")
        return DemoResult(success, report, out, verdict=verdict)
    finally:
        world.close()


def _check_faults(faults: FaultSpec, robots: Sequence[str], bp: Blueprint) -> None:
    """A breakdown must name a robot of the crew, an event a part of the kit and an action
    of the blueprint: exit 2 before simulation."""
    from ikeabot.faults import FaultSpecError
    from ikeabot.problems import EXIT_USAGE

    try:
        faults.check_robots(robots)
        faults.check_events(bp.parts, [*bp.kinds, *bp.kinds.values()])
    except FaultSpecError as err:
        raise BackendError(
            Problem(err.message, f"--faults: {err.where}", exit_code=EXIT_USAGE)
        ) from None


def _by_index(pairs) -> dict:
    """Skill results by step index, one per attempt, in the order they were recorded."""
    out: dict = {}
    for run, res in pairs:
        out.setdefault(run.index, []).append(res)
    return out


def _phases(results: dict, e) -> dict[str, float]:
    """The phases of the skill run event `e` reports: the one that started when it did (a
    held retry counts no attempt, so attempt numbers do not index the runs)."""
    run = next((r for r in results.get(e.index, []) if abs(r.start - e.start) < 1e-9), None)
    return {} if run is None else {p.name: round(p.duration, 2) for p in run.phases}


def _contact_spans(contacts, period: float) -> list[dict]:
    """Robot-robot contacts as time spans (they should not happen)."""
    spans: dict[tuple[str, str], list[list[float]]] = {}
    for t, a, b in contacts:
        s = spans.setdefault((a, b), [])
        if s and t - s[-1][1] <= period * 1.5:
            s[-1][1] = t
        else:
            s.append([t, t])
    return [
        {"robots": [a, b], "from": round(s0, 2), "to": round(s1, 2)}
        for (a, b), ss in sorted(spans.items())
        for s0, s1 in ss
    ]


def _by_action(events, kinds: Mapping[str, str]) -> dict:
    """Simulated durations per action beside the planned ones (the actions' costs, the
    paper's durations: `ikeabot/blueprint/durations.py`)."""
    groups: dict[str, list[float]] = {}
    for e in events:
        if e.ok:
            groups.setdefault(e.action, []).append(e.end - e.start)
    out = {}
    for a, d in sorted(groups.items()):
        out[a] = {
            "n": len(d),
            "mean_s": round(sum(d) / len(d), 2),
            "min_s": round(min(d), 2),
            "max_s": round(max(d), 2),
            "planned_s": seconds_of_kind(kinds.get(a, a)),
        }
    return out


def _loop(
    world, crew, ex: SimExecutor, opts: DemoOptions, n_steps: int, t_end: float
) -> tuple[bool, str]:
    """Tick the agents, drive the skills, step the world, until done, aborted, out of time
    or the world has moved away from the recipe (then the reason is returned: re-plan).

    Returns (True, ...) when Ctrl-C (or SIGTERM, which the CLI turns into it) stopped the
    run: the crew is aborted and the caller still writes what happened so far."""
    progress = _Progress(n_steps, opts.progress)
    try:
        return False, _run_until_over(world, crew, ex, opts, t_end, progress)
    except KeyboardInterrupt:
        from ikeabot.dispatch import Abort

        crew.bus.publish(Abort("demo", world.time, "interrupted (Ctrl-C or SIGTERM)"))
        crew.tick(world.time)
        return True, "interrupted"
    finally:
        progress.close(crew)


def _run_until_over(world, crew, ex: SimExecutor, opts: DemoOptions, t_end, progress) -> str:
    """The simulation loop proper; the reason it stopped when the recipe is not done."""
    b = crew.observer
    seen_events, seen_broken = len(b.events), set(ex.broken)
    why = ""
    while not crew.over and world.time < t_end:
        crew.tick(world.time)
        if crew.over:
            break
        why = _replan_reason(crew, ex, seen_events, seen_broken)
        if why:
            return why
        seen_events = len(b.events)
        idle = [r for r in b.plan.robots if b.idle(r) and r not in b.robot_claim]
        ex.park_idle(idle, [r for r in idle if not b.robot_eps[r]])
        ex.tick()
        world.step()
        if not ex.active and crew.check_stuck(world.time):
            break
        progress.update(world.time, crew, ex)
    if b.finished:
        return ""
    down = sorted((ex.broken - seen_broken) & set(b.plan.robots))
    if down:  # its step failed all its attempts at once (refused): the breakdown is why
        return f"{', '.join(down)} broke down"
    if b.aborted is not None:
        return b.aborted
    if world.time >= t_end:
        from ikeabot.dispatch import Abort

        crew.bus.publish(Abort("demo", world.time, f"out of time ({opts.max_time:.0f} s)"))
        crew.tick(world.time)
        return f"out of time ({opts.max_time:.0f} s)"
    return b.aborted or "no step can start"


def _replan_reason(crew, ex: SimExecutor, seen_events: int, seen_broken: set[str]) -> str:
    """Why the recipe no longer fits the world: a robot of the crew broke down, or a failed
    step whose preconditions the observed world no longer meets (a retry cannot help)."""
    b = crew.observer
    down = sorted((ex.broken - seen_broken) & set(b.plan.robots))
    if down:
        return f"{', '.join(down)} broke down"
    for e in b.events[seen_events:]:
        if e.ok or b.status[e.index] != "pending":
            continue
        mapping = {sl.robot: r for sl, r in zip(b.plan.slots[e.index], e.robots)}
        if b.failing(e.index, mapping):
            return f"step {e.index + 1} `{e.text}` failed ({e.message}) and cannot be retried"
    return ""


class _Progress:
    """A rich progress bar over recipe steps (simulated time and running steps beside it)."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.bar = None
        self.last = 0.0
        if not enabled:
            return
        from rich.console import Console
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn

        self.bar = Progress(
            TextColumn("[bold]assembling"),
            BarColumn(),
            MofNCompleteColumn(),
            TextColumn("{task.description}"),
            console=Console(stderr=True),
            transient=False,
        )
        self.task = self.bar.add_task("", total=total)
        self.bar.start()

    def update(self, now: float, crew, ex: SimExecutor) -> None:
        if self.bar is None or time.perf_counter() - self.last < 0.25:
            return
        self.last = time.perf_counter()
        done = sum(1 for s in crew.observer.status if s == "done")
        running = ", ".join(f"{r.action}({'+'.join(r.robots)})" for r, _ in ex.running())
        self.bar.update(self.task, completed=done, description=f"sim {now:6.1f} s  {running}")

    def close(self, crew) -> None:
        if self.bar is None:
            return
        done = sum(1 for s in crew.observer.status if s == "done")
        self.bar.update(self.task, completed=done)
        self.bar.stop()
