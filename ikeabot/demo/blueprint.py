"""The demo's first phase, in memory: a kit through the geometric preplanner to a blueprint.

`make_blueprint(kit, robots)` runs the preplanner and the blueprint generator and returns a
`Blueprint`: every part's pose in the base part's frame, the joins, the ABPL program (text and
model), the team action by name and the library skill each action stands for. Nothing is
written or read back; `Blueprint.write` saves poses.json, blueprint.abpl and blueprint.png as
outputs. Spots are joined by name: the join at `table_top.hole[2]` says which pose a leg placed
there must reach (parts of one type are interchangeable).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from ikeabot.blueprint.abpl_ir import Blueprint as AbplModel
from ikeabot.blueprint.abpl_ir import format_blueprint
from ikeabot.blueprint.robots import RobotDecl, parse_robots, robot_problem
from ikeabot.blueprint.structure import part_symbols, spot_path
from ikeabot.kit.model import Kit
from ikeabot.preplan.model import Assembly, Join
from ikeabot.problems import EXIT_CANNOT_BUILD, EXIT_USAGE, BackendError, Problem

if TYPE_CHECKING:
    from ikeabot.blueprint.generate import Generated


@dataclass(frozen=True)
class JoinSpots:
    """One join as ABPL spots: `a` on the part placed earlier, `b` on the part placed."""

    a_part: str
    a_spot: str
    b_part: str
    b_spot: str
    fastener: str
    join: Join


@dataclass(frozen=True, eq=False)
class Blueprint:
    """The preplanner's answer and the ABPL blueprint made from it, as values."""

    kit: Kit
    assembly: Assembly
    robots: tuple[RobotDecl, ...]
    model: AbplModel
    abpl_text: str
    team_action: str
    kinds: Mapping[str, str]  # action name -> library skill (`pick_up`, ..., `team`)
    root: str  # the frame part (`table_top`)
    parts: Mapping[str, tuple[str, np.ndarray]]  # name -> (kit part type, pose in root frame)
    joins: tuple[JoinSpots, ...]
    spots: Mapping[str, str]  # root spot (`table_top.hole[0]`) -> part joined there (`leg[0]`)
    holes: Mapping[str, int]  # root spot -> the root part's hole index
    carried: frozenset[str] = frozenset()  # parts two robots carry together (team carry)
    slid: frozenset[str] = frozenset()  # carried part types one robot slides instead

    def target(self, spot: str) -> np.ndarray:
        """Pose (in the root's frame) of the part that a step puts at `spot`."""
        return self.parts[self.spots[spot]][1]

    def part_type(self, part: str):
        """The kit's part type of the part `part`."""
        return self.kit.part(self.parts[part][0])

    def write(self, directory: Path) -> list[Path]:
        """poses.json, blueprint.abpl and blueprint.png into `directory` (outputs only)."""
        from ikeabot.blueprint.poses import poses_json
        from ikeabot.blueprint.render import render_assembly

        directory.mkdir(parents=True, exist_ok=True)
        written = [directory / "poses.json", directory / "blueprint.abpl"]
        written[0].write_text(poses_json(self.assembly), encoding="utf-8")
        written[1].write_text(self.abpl_text, encoding="utf-8")
        render_assembly(self.assembly, directory / "blueprint.png")
        return [*written, directory / "blueprint.png"]


def robot_decls(robots: Sequence[str | RobotDecl]) -> tuple[RobotDecl, ...]:
    """Robot declarations from names (`deliverer`, `assembler_2`, `name:Type`) or decls."""
    out: list[RobotDecl] = []
    for robot in robots:
        if isinstance(robot, RobotDecl):
            out.append(robot)
            continue
        try:
            out.extend(parse_robots(robot))
        except ValueError as err:
            raise BackendError(Problem(str(err), "--robots", exit_code=EXIT_USAGE)) from None
    return tuple(out)


def make_blueprint(
    kit: Kit,
    robots: Sequence[str | RobotDecl],
    *,
    work: Callable[[Blueprint], np.ndarray] | None = None,
) -> Blueprint:
    """Preplan `kit` and generate its blueprint for `robots`, all in memory. `work`: the
    base part's work frame the cell builds a blueprint in (`ikeabot.demo.cell.cell_work_frame`);
    given, the heavy panels it slides along the platform are one robot's steps
    (`ikeabot.blueprint.sliding`), else every heavy part is a team carry."""
    from ikeabot.blueprint.generate import generate
    from ikeabot.blueprint.sliding import slid_types
    from ikeabot.preplan import preplan

    decls = robot_decls(robots)
    problem = robot_problem(decls, (p.name for p in kit.parts))
    if problem is not None:
        raise BackendError(Problem(problem, "--robots", exit_code=EXIT_USAGE))
    result = preplan(kit)
    if result.assembly is None:
        raise BackendError(
            Problem(
                f"the preplanner found no plausible assembly: {result.failure}",
                str(kit.path),
                exit_code=EXIT_CANNOT_BUILD,
            )
        )
    assembly = result.assembly
    gen = generate(assembly, robots=decls)
    bp = _blueprint(kit, assembly, decls, gen)
    if work is None or not gen.carried:
        return bp
    heavy = {bp.parts[p][0] for p in gen.carried}
    slid = slid_types(assembly, heavy, work(bp))
    if not slid:
        return bp
    return _blueprint(kit, assembly, decls, generate(assembly, robots=decls, slid=slid))


def _blueprint(
    kit: Kit, assembly: Assembly, decls: tuple[RobotDecl, ...], gen: Generated
) -> Blueprint:
    """The blueprint of the generator's answer `gen` for `assembly`."""
    symbols = part_symbols(assembly)
    root = assembly.frame
    parts = {
        placed.name: (placed.type, np.array(placed.transform, float)) for placed in assembly.parts
    }
    joins = tuple(
        JoinSpots(
            j.a.part,
            spot_path(symbols, assembly, j.a),
            j.b.part,
            spot_path(symbols, assembly, j.b),
            j.fastener,
            j,
        )
        for j in assembly.joins
    )
    spots: dict[str, str] = {}
    holes: dict[str, int] = {}
    for j in joins:
        if j.a_part == root:
            spots[j.a_spot], holes[j.a_spot] = j.b_part, j.join.a.hole
        elif j.b_part == root:
            spots[j.b_spot], holes[j.b_spot] = j.a_part, j.join.b.hole
    return Blueprint(
        kit,
        assembly,
        decls,
        gen.model,
        format_blueprint(gen.model),
        gen.team_action,
        dict(gen.kinds),
        root,
        parts,
        joins,
        spots,
        holes,
        gen.carried,
        gen.slid,
    )
