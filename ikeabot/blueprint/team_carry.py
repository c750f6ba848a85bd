"""The team carry in a blueprint: two robots carry a heavy part onto its holes together.

A part one arm cannot lift (`ikeabot.blueprint.lift`) is neither picked up nor handed over;
the blueprint places it with `carry_<part>_on_<partners>`, made from the single-robot place
action of its mating: two robots with empty hands, the parts it goes onto fastened (it rests
on them), its own spots that later parts join still free (they are joined once it is in
place), then what the place makes true, both hands empty again. When its joins are dowels the
team pushes them home as it sets the part down (`seated`). Its spots, once joined, keep it
from being carried twice; `heavy` keeps it from being picked up alone.
"""

from __future__ import annotations

from collections.abc import Sequence

from ikeabot.blueprint.abpl_ir import Action, Assignment, Condition, Param
from ikeabot.blueprint.lift import TEAM_ARMS

ROBOT = "Robot"
HOLDING = "robot.arm.holding"


def moved_ref(place: Action) -> str:
    """The symbol of the part a place action moves (what its robot holds)."""
    return next(c.right for c in place.pre if c.left == HOLDING)


def carry_name(place: Action) -> str:
    """`carry_<part>_on_<partners>` for `place_<part>_on_<partners>`."""
    stem = place.name[len("place_") :] if place.name.startswith("place_") else place.name
    return f"carry_{stem}"


def carry_action(
    name: str,
    place: Action,
    ready: Sequence[Condition],
    free: Sequence[str],
    seated: str | None,
) -> Action:
    """The team carry of the part `place` moves (see the module's docstring)."""
    part = moved_ref(place)
    params = (Param("robot", ROBOT, TEAM_ARMS), *place.params[1:])
    pre = [Condition(f"robot[{k}].arm.holding", "None") for k in range(TEAM_ARMS)]
    pre.extend(c for c in place.pre if c.left != HOLDING)
    pre.extend(ready)
    pre.extend(Condition(f"{spot}.attached_to", "None") for spot in free)
    post = [a for a in place.post if a.target != HOLDING]
    if seated is not None:
        post.append(Assignment(f"{part}.{seated}", "True"))
    return Action(name, params, tuple(pre), tuple(post))


def slide_name(place: Action) -> str:
    """`slide_<part>_on_<partners>` for `place_<part>_on_<partners>`."""
    return "slide_" + carry_name(place)[len("carry_") :]


def slide_action(
    name: str,
    place: Action,
    ready: Sequence[Condition],
    free: Sequence[str],
    seated: str | None,
) -> Action:
    """The one-robot slide of the part `place` moves: the team carry's conditions and effects
    with a single robot, its hand empty."""
    team = carry_action(name, place, ready, free, seated)
    pre = [Condition("robot.arm.holding", "None")]
    pre.extend(c for c in team.pre if not c.left.startswith("robot["))
    return Action(name, (Param("robot", ROBOT), *place.params[1:]), tuple(pre), team.post)


def team_bindings(team: Sequence[str]) -> tuple[tuple[str, str], ...]:
    """`robot[0] = deliverer, robot[1] = assembler` in a recipe step."""
    return tuple((f"robot[{k}]", robot) for k, robot in enumerate(team[:TEAM_ARMS]))
