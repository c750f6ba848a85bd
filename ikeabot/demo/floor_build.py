"""The floor build: the assembly standing on the parts joined to the base part, the base
part carried on last with its joined face down (a bench on its legs, its seat on top).

The cell builds on the base part laid on its platform first (`ikeabot.demo.orientation`);
this is the way it would weigh when no way up on the platform fits. `floor_build` lays it
out from the blueprint: the base part's pose over the floor, the placing order
(`ikeabot.blueprint.base_last`: the blueprint's, the base part last, a part's far partners
after a part that goes between them), the jigs that hold the parts that would hang
(`ikeabot.blueprint.jig.layout_jigs`), the first Torq ring no arm pose holds there
(`unreachable_ring`), and its recipe: the generator's base-last blueprint (`generate(...,
base_last=True)`: the parts joined to nothing before them stood on the floor, the base part
carried on last), its actions no skill executes (`unskilled`) and the parts it places that
the capability checks refuse in the floor build's frame (`refused`: the bench's stretcher,
a bar placed through several holes). Its fixed frame on the cell's floor is
`ikeabot.demo.build_frame`; the cell does not build it yet (docs/demo.md, "Jigs").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ikeabot.blueprint.base_last import base_last_order
from ikeabot.blueprint.generate import RecipeStep, generate
from ikeabot.blueprint.jig import JigLayout, layout_jigs
from ikeabot.blueprint.support import first_unsupported, part_boxes
from ikeabot.blueprint.upright import OPPOSITE, face_up, joined_face
from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.capability import SKILL_KINDS, box_of, check_part, fastened_panels
from ikeabot.demo.panel_fasteners import unreachable_ring
from ikeabot.problems import BackendError
from ikeabot.transforms import inv, trans

#: What an action kind no skill has yet does, for messages.
KIND_SAYS = {"stand": "a part stood on the floor at its pose"}


@dataclass(frozen=True)
class FloorBuild:
    """`work`: the base part's work frame (its joined face down) in its own frame;
    `root_pose`: the base part's frame over the floor (z up, the floor at 0, the lowest part
    on it); `order`: the placing order, the base part last; `jigs`: the jigs and what still
    has nothing to rest on; `hangs`: the first part with nothing under it but a jig (None
    when every part rests without one); `stuck`: the first part whose screw's ring no arm
    pose holds, and why (None when every one is held); `recipe`: the base-last blueprint's
    witness recipe, or why there is none (a str); `unskilled`: its actions no skill executes,
    each with its kind; `refused`: the parts it places onto others (not the base part) that
    `check_part` refuses in the floor build's frame, each with why."""

    root: str
    work: np.ndarray
    root_pose: np.ndarray
    order: tuple[str, ...]
    jigs: JigLayout
    hangs: str | None
    stuck: tuple[str, str] | None
    recipe: tuple[RecipeStep, ...] | str = ()
    unskilled: tuple[tuple[str, str], ...] = ()
    refused: tuple[tuple[str, str], ...] = ()

    @property
    def buildable(self) -> bool:
        """Whether every ring is held and every part rests (on the floor, a part or a jig)."""
        return self.stuck is None and self.jigs.left is None

    def describe(self) -> str:
        """For a refusal's notes."""
        where = (
            f"built standing on the floor, `{self.root}` carried on last with its joined face down"
        )
        rest = ""
        if self.hangs is not None:
            rest = f", but {self.hangs}"
            if self.jigs.jigs:
                rest += f"; {' and '.join(j.describe() for j in self.jigs.jigs)} would hold it"
                if self.jigs.left is not None:
                    rest += f", yet {self.jigs.why}"
        if self.stuck is None:
            return (
                f"{where}, every screw head would be within the arm's reach{rest}; {self.missing()}"
            )
        return f"{where}, `{self.stuck[0]}`: {self.stuck[1]}{rest}"

    def missing(self) -> str:
        """What the cell lacks to build it: the recipe's actions without a skill, the build
        frame."""
        if isinstance(self.recipe, str):
            return f"no base-last recipe ({self.recipe})"
        out = f"its base-last recipe has {len(self.recipe)} steps"
        if self.unskilled:
            named = ", ".join(
                f"`{name}` ({KIND_SAYS.get(kind, kind)})" for name, kind in self.unskilled
            )
            out += f", and no skill executes {named}"
        for part, why in self.refused:
            out += f"; `{part}` is refused: {why}"
        return (
            f"{out}; the cell lays the base part first and lays out no jigs (every target is "
            "in the base part's frame: no build frame on the floor)"
        )


def floor_build(bp: Blueprint) -> FloorBuild:
    """The floor build of `bp` (its base part has one joined face: `joined_face`)."""
    joined = joined_face(bp.assembly)
    if joined is None:
        raise ValueError(f"`{bp.root}` has parts joined on several faces: no floor build")
    _, centre = box_of(bp, bp.root)
    work = face_up(OPPOSITE[joined], centre)
    to_work = inv(work)
    low = min(float(b[:, 2].min()) for b in part_boxes(bp.assembly, to_work).values())
    root_pose = trans(0.0, 0.0, -low) @ to_work
    order = base_last_order(bp.assembly).order
    hangs = first_unsupported(bp.assembly, order, root_pose)
    jigs = layout_jigs(bp.assembly, order, root_pose)
    stuck = unreachable_ring(bp, fastened_panels(bp), root_pose, work)
    recipe, unskilled = _recipe(bp)
    refused = _refused(bp, work)
    return FloorBuild(
        bp.root,
        work,
        root_pose,
        order,
        jigs,
        None if hangs is None else hangs.describe(),
        stuck,
        recipe,
        unskilled,
        refused,
    )


def _refused(bp: Blueprint, work: np.ndarray) -> tuple[tuple[str, str], ...]:
    """The parts whose mating is onto parts other than the base part (placed onto them in
    the base-last order, through some or all of those joins) that `check_part` refuses with
    the base part's work frame `work`."""
    out = []
    for mating in bp.assembly.matings[1:]:
        joins = (bp.assembly.joins[k] for k in mating.joins)
        if any(j.a.part == bp.root for j in joins):
            continue  # stood on the floor, or placed onto a part that is, not its mating
        try:
            check_part(bp, mating.part, work)
        except BackendError as err:
            out.append((mating.part, err.problem.message))
    return tuple(out)


def _recipe(bp: Blueprint) -> tuple[tuple[RecipeStep, ...] | str, tuple[tuple[str, str], ...]]:
    """The base-last blueprint's witness recipe (or why there is none) and its actions no
    skill executes (`capability.SKILL_KINDS`), in recipe order, each with its kind."""
    try:
        gen = generate(bp.assembly, robots=bp.robots, base_last=True)
    except ValueError as err:
        return str(err), ()
    kinds = {step.action: gen.kinds[step.action] for step in gen.witness}
    return gen.witness, tuple((a, k) for a, k in kinds.items() if k not in SKILL_KINDS)
