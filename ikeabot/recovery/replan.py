"""Re-planning from the observed state through the compiler's pipeline.

The blueprint is generated again for the robots still working (the same generator as the
first plan), checked by `abpl.api.check_text`, its model's initial values replaced by what
the world shows (`ikeabot.monitor.world_state`), then lowered, solved, lifted and replayed
by `abpl.pipeline.solve_checked` -- the path of the first plan, with the same goals.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from ikeabot.problems import BackendError

if TYPE_CHECKING:
    import numpy as np

    from abpl.pipeline import Solution
    from abpl.sema.model import Model
    from ikeabot.demo.blueprint import Blueprint
    from ikeabot.demo.cell import Cell
    from ikeabot.dispatch.effects import Fluent
    from ikeabot.recovery.local import LocalRecovery

#: `ikeabot demo` exit code when the robots still working cannot finish the assembly.
EXIT_CREW_CANNOT_FINISH = 4


class CrewCannotFinish(Exception):
    """The verdict: no recipe for the robots still working from the state the world is in."""

    def __init__(self, message: str) -> None:
        super().__init__(message)
        self.message = message


@dataclass(frozen=True)
class Replan:
    """A new blueprint (robots still working) and its solved recipe."""

    blueprint: Blueprint
    solution: Solution
    text: str
    initial: tuple[tuple[str, str, str], ...]  # (path, property, value) set from the world


#: Two re-plan starts are the same when nothing moved further than this (m, rad).
SAME_POSE, SAME_YAW = 0.005, 0.05


@dataclass(frozen=True)
class ReplanStart:
    """What a re-plan starts from: the failure that asked for it, the state the world shows
    (fluents) and where the parts and robots are. A re-plan from the same start as the
    last one would repeat the step that failed, unchanged (the simulation is deterministic):
    `repeats` says so, and the run stops with that as its verdict instead of re-planning."""

    why: str
    observed: tuple[tuple[str, str, str], ...]
    parts: tuple[tuple[str, float, float, float], ...]
    robots: tuple[tuple[str, float, float, float], ...]

    @staticmethod
    def of(why: str, observed: Mapping[Fluent, object], cell: Cell) -> ReplanStart:
        w = cell.world
        parts = tuple((n, *(float(v) for v in w.part_pose(n)[:3, 3])) for n in sorted(w.parts))
        robots = tuple(
            (n, *(float(v) for v in cell.robots[n].base_pose())) for n in sorted(cell.robots)
        )
        obs = tuple(sorted((p, k, str(getattr(v, "path", v))) for (p, k), v in observed.items()))
        return ReplanStart(why, obs, parts, robots)  # type: ignore[arg-type]

    def repeats(self, earlier: ReplanStart | None) -> bool:
        """The same failure, the same observed state, nothing moved since `earlier`."""
        if earlier is None or self.why != earlier.why or self.observed != earlier.observed:
            return False
        if [p[0] for p in self.parts] != [p[0] for p in earlier.parts]:
            return False
        if [r[0] for r in self.robots] != [r[0] for r in earlier.robots]:
            return False
        moved = any(math.dist(a[1:], b[1:]) > SAME_POSE for a, b in zip(self.parts, earlier.parts))
        moved = moved or any(
            math.dist(a[1:3], b[1:3]) > SAME_POSE
            or abs(math.remainder(a[3] - b[3], math.tau)) > SAME_YAW
            for a, b in zip(self.robots, earlier.robots)
        )
        return not moved


def set_initial(model: Model, observed: Mapping[Fluent, object]) -> list[tuple[str, str, str]]:
    """Replace the model's initial values by the observed ones (object values by path)."""
    changed = []
    for (path, prop), value in sorted(observed.items(), key=lambda kv: kv[0]):
        inst = model.lookup(path)
        if inst is None or prop not in inst.values:
            continue
        if isinstance(value, str):
            target = model.lookup(value)
            if target is None:
                raise CrewCannotFinish(f"the world shows `{path}.{prop}` = `{value}`, no object")
            value = target
        old = inst.values[prop]
        if getattr(old, "path", old) != getattr(value, "path", value):
            changed.append((path, prop, str(getattr(value, "path", value))))
        inst.values[prop] = value  # type: ignore[assignment]
    return changed


def replan(
    bp: Blueprint,
    working: Sequence[str],
    observed: Mapping[Fluent, object],
    timeout: float = 60.0,
    work: np.ndarray | None = None,
) -> Replan:
    """A recipe for `working` robots from the `observed` state, or CrewCannotFinish.
    `work`: the base part's work frame the first plan was checked with (`cell_work_frame`):
    the new recipe is checked against the same way up."""
    from abpl.api import check_text
    from abpl.pipeline import solve_checked
    from ikeabot.blueprint.abpl_ir import format_blueprint
    from ikeabot.blueprint.generate import generate
    from ikeabot.demo.capability import check_buildable

    decls = tuple(d for d in bp.robots if d.name in working)
    try:
        gen = generate(bp.assembly, robots=decls, slid=bp.slid)
    except (ValueError, BackendError) as err:
        why = err.problem.message if isinstance(err, BackendError) else str(err)
        raise CrewCannotFinish(
            f"the robots still working ({', '.join(working) or 'none'}) cannot staff the "
            f"blueprint: {why}"
        ) from None
    text = format_blueprint(gen.model)
    checked = check_text(text, "replan.abpl")
    if not checked.ok or checked.model is None:
        diags = checked.sink.sorted()
        raise CrewCannotFinish(
            "the blueprint for the robots still working does not check: "
            + (diags[0].message if diags else "errors")
        )
    initial = set_initial(checked.model, observed)
    sol = solve_checked(checked, timeout=timeout)
    if sol.status not in ("solved", "solved-optimally"):
        raise CrewCannotFinish(
            f"no recipe for {', '.join(working)} from the observed state "
            f"({sol.status}{': ' + sol.detail if sol.detail else ''})"
        )
    new_bp = replace(
        bp,
        robots=decls,
        model=gen.model,
        abpl_text=text,
        team_action=gen.team_action,
        kinds=dict(gen.kinds),
    )
    try:
        check_buildable(new_bp, sol.steps, work)
    except BackendError as err:
        raise CrewCannotFinish(err.problem.message) from None
    return Replan(new_bp, sol, text, tuple(initial))


def start_state(
    cell: Cell, model: Model, belief: Mapping[Fluent, object] | None = None
) -> dict[Fluent, object]:
    """What a re-plan starts from: every fluent the world shows (`world_state`), and for the
    ones it cannot see what the steps done so far made them (`belief`, the dispatcher's
    state; object values as paths). Without the belief an unseen fluent would go back to its
    first initial value: the stool's carried lower top, joined to the upper legs by spots
    the world does not read, read as not joined, and no recipe was found."""
    from ikeabot.monitor import world_state

    start: dict[Fluent, object] = {}
    for k, v in (belief or {}).items():
        v = getattr(v, "path", v)
        if (
            v is None
            or isinstance(v, (bool, int, float))
            or (isinstance(v, str) and model.lookup(v) is not None)
        ):
            start[k] = v
    start.update(world_state(cell, model))
    return start


def replan_freeing_hands(
    bp: Blueprint,
    working: Sequence[str],
    cell: Cell,
    model: Model,
    settle: Callable[[], None],
    work: np.ndarray | None = None,
    belief: Mapping[Fluent, object] | None = None,
) -> tuple[Replan, tuple[LocalRecovery, list[str]] | None]:
    """`replan` from `start_state`; when it finds no recipe while robots still working hold
    parts, they let go (`let_go_of_held`), the parts come to rest (`settle`) and it re-plans
    once more from there. The re-plan and the let-go (the recovery and its robots), if any;
    CrewCannotFinish as `replan`."""
    from ikeabot.recovery.local import let_go_of_held

    try:
        return replan(bp, working, start_state(cell, model, belief), work=work), None
    except CrewCannotFinish:
        freed = let_go_of_held(cell, working)
        if freed is None:
            raise
    settle()
    return replan(bp, working, start_state(cell, model, belief), work=work), freed
