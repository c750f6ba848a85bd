"""Re-planning from the observed state through the compiler's pipeline.

The blueprint is generated again for the robots still working (the same generator as the
first plan), checked by `abpl.api.check_text`, its model's initial values replaced by what
the world shows (`ikeabot.monitor.world_state`), then lowered, solved, lifted and replayed
by `abpl.pipeline.solve_checked` -- the path of the first plan, with the same goals.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING

from ikeabot.problems import BackendError

if TYPE_CHECKING:
    import numpy as np

    from abpl.pipeline import Solution
    from abpl.sema.model import Model
    from ikeabot.demo.blueprint import Blueprint
    from ikeabot.dispatch.effects import Fluent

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
        gen = generate(bp.assembly, robots=decls)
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
