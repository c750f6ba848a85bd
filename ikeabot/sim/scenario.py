"""A scripted Lack assembly in simulation: the robot back end without the planners.

A fixture for the skills' tests and `bench/bench_sim.py` only: its Lack numbers are the
Listing 1 kit's, written out. The demo does not use it; its cell is laid out from the
blueprint (`ikeabot/demo/cell.py`).

Robot ``r0`` (delivery) picks each leg off the floor and hands it to ``r1`` (assembly), which
places it in its hole and screws it in with its Torq tool, while ``r0`` fetches the next leg;
then both flip the table upright about a virtual hinge. The table top starts inverted on a
platform 0.18 m high that is narrower than the top, so its rims overhang for the grippers
(the paper also flipped on a platform). Part masses are the kit's times ``mass_scale``: the
real table exceeds the two youBots' combined 1 kg payload (see docs/robots.md).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ikeabot.blueprint.durations import seconds_of_kind
from ikeabot.sim.bar import BarGeometry
from ikeabot.sim.robot import add_robot
from ikeabot.sim.skills import HandOff, Navigate, PickUp, Place, Screw, SkillResult, run_skills
from ikeabot.sim.skills.flip import Flip, flip_turns
from ikeabot.sim.thread import ThreadState
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, inv, trans

PLATFORM_HEIGHT = 0.18
TOP_SIZE = 0.551
TOP_THICK = 0.050
LEG_HALF = (0.200, 0.025, 0.025)
TOP_MASS, LEG_MASS = 2.3, 0.45
#: Hole centres on the top (part frame, from the kit), in the order of its hole group.
HOLES = ((0.026, 0.026), (0.525, 0.026), (0.026, 0.525), (0.525, 0.525))

#: The skills the paper timed on the real robots.
TIMED_SKILLS = ("pick_up", "place", "hand_off", "screw", "flip")


def paper_seconds() -> dict[str, float]:
    """The paper's task times (s) per skill, as the standard library's action costs give
    them (`ikeabot/blueprint/durations.py`; the flip is the blueprint's team action)."""
    return {
        skill: float(seconds_of_kind("team" if skill == "flip" else skill))
        for skill in TIMED_SKILLS
    }


def leg_in_top(hole: tuple[float, float]) -> np.ndarray:
    """Blueprint pose of a leg in the top's frame: leg x along the top's z, hole end in the hole."""
    T = np.eye(4)
    T[:3, :3] = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])
    T[:3, 3] = (hole[0] - 0.025, hole[1] - 0.025, TOP_THICK)
    return T


@dataclass(frozen=True)
class LackLayout:
    top_pose: np.ndarray
    leg_poses: tuple[np.ndarray, ...]
    leg_targets: tuple[np.ndarray, ...]
    r0_start: tuple[float, float, float] = (0.9, -1.6, 0.0)
    r1_start: tuple[float, float, float] = (0.2, -1.0, math.pi / 2)
    handoff_base: tuple[float, float, float] = (1.75, -1.0, math.pi)


def lack_layout() -> LackLayout:
    top = trans(0.0, -TOP_SIZE / 2, PLATFORM_HEIGHT)
    legs = tuple(trans(1.5, -1.9 - 0.6 * i, 0.0) for i in range(4))
    return LackLayout(top, legs, tuple(leg_in_top(h) for h in HOLES))


def add_platform(world: World, top_size: float, margin: float = 0.04) -> None:
    """The flip platform: narrower than the top under it (rims and near legs overhang for
    the grippers), wider than it where the table ends up standing on its legs."""
    x0, xm, x1 = -1.05, -0.44, top_size + 0.02
    world.add_static_box(
        "platform",
        ((xm + x1) / 2, 0.0, PLATFORM_HEIGHT / 2),
        ((x1 - xm) / 2, top_size / 2 - margin, PLATFORM_HEIGHT / 2),
    )
    world.add_static_box(
        "platform_end",
        ((x0 + xm) / 2, 0.0, PLATFORM_HEIGHT / 2),
        ((xm - x0) / 2, top_size / 2 + 0.03, PLATFORM_HEIGHT / 2),
    )


def build_lack_world(
    world: World, mass_scale: float = 0.1, preassembled: bool = False
) -> LackLayout:
    """Floor, platform, the five parts (top inverted) and two robots."""
    lay = lack_layout()
    world.add_floor()
    add_platform(world, TOP_SIZE)
    half_top = (TOP_SIZE / 2, TOP_SIZE / 2, TOP_THICK / 2)
    world.add_part(PartSpec("table_top", "TableTop", lay.top_pose, half_top, TOP_MASS * mass_scale))
    for i in range(4):
        pose = lay.top_pose @ lay.leg_targets[i] if preassembled else lay.leg_poses[i]
        world.add_part(PartSpec(f"leg{i}", "Leg", pose, LEG_HALF, LEG_MASS * mass_scale))
    if preassembled:  # each leg screwed home: its thread seated (`Seat.seat`)
        axis = np.array([0.0, *BarGeometry().axis_offset])
        for i in range(4):
            st = ThreadState(f"leg{i}", "table_top", lay.leg_targets[i], axis, 0.001, 0.0, -1)
            st.seat(world)
            world.threads[f"leg{i}"] = st
    add_robot(world, "r0", lay.r0_start)
    add_robot(world, "r1", lay.r1_start)
    return lay


@dataclass
class ScenarioReport:
    results: list[SkillResult] = field(default_factory=list)
    pose_errors: dict[str, tuple[float, float]] = field(default_factory=dict)
    upright: bool = False
    makespan: float = 0.0
    wall: float = 0.0

    def durations(self) -> dict[str, list[float]]:
        out: dict[str, list[float]] = {}
        for r in self.results:
            if r.ok and r.skill in TIMED_SKILLS:
                out.setdefault(r.skill, []).append(r.duration)
        return out

    @property
    def ok(self) -> bool:
        return (
            all(r.ok for r in self.results)
            and self.upright
            and all(pe <= 0.005 and re <= 3.0 for pe, re in self.pose_errors.values())
        )


def pose_errors(world: World, lay: LackLayout) -> dict[str, tuple[float, float]]:
    """Each leg's error against its blueprint pose relative to the table top (m, deg)."""
    T_top = world.part_pose("table_top")
    out = {}
    for i in range(4):
        T = inv(T_top) @ world.part_pose(f"leg{i}")
        tgt = lay.leg_targets[i]
        out[f"leg{i}"] = (
            float(np.linalg.norm(T[:3, 3] - tgt[:3, 3])),
            math.degrees(angle_between(T[:3, :3], tgt[:3, :3])),
        )
    return out


def run_lack_scenario(
    world: World,
    legs: tuple[int, ...] = (1, 3, 2, 0),
    flip: bool = True,
    mass_scale: float = 0.1,
    preassembled: bool = False,
    max_time: float = 900.0,
    log: bool = False,
) -> ScenarioReport:
    """Build the Lack world and run pick -> hand off -> place -> screw per leg, then the flip."""
    t_wall = time.perf_counter()
    lay = build_lack_world(world, mass_scale, preassembled)
    r0, r1 = world.robot("r0"), world.robot("r1")
    rep = ScenarioReport()

    def go(*skills) -> bool:
        res = run_skills(world, skills, max_time)
        rep.results.extend(res)
        if log:
            for r in res:
                print(
                    f"{world.time:7.1f}s {r.skill:9s} {'ok' if r.ok else 'FAILED'} {r.duration:6.1f}s {r.message}"
                )
        return all(r.ok for r in res)

    ok = True
    seq = () if preassembled else legs
    for n, i in enumerate(seq):
        leg = f"leg{i}"
        if n == 0:
            ok = ok and go(PickUp(r0, leg))
        ok = ok and go(Navigate(r0, lay.handoff_base))
        ok = ok and go(HandOff(r0, r1, leg))
        if not ok:
            break
        hint = np.array([0.0, 1.0, 0.0]) if HOLES[i][1] < 0.3 else np.array([0.0, -1.0, 0.0])
        place = Place(r1, leg, "table_top", lay.leg_targets[i], hint)
        nxt = seq[n + 1] if n + 1 < len(seq) else None
        ok = ok and go(place, *(PickUp(r0, f"leg{nxt}"),) if nxt is not None else ())
        ok = ok and go(Screw(r1, leg))
        if not ok:
            break
    if ok and flip:
        # Near legs: the ones on the hinge side (hole x small), robot 0 at the y = 0 side.
        near = ("leg0", "leg2")
        robots = (r1, r0) if r1.base_pose()[1] < 0.0 else (r0, r1)
        size = (TOP_SIZE, TOP_SIZE, TOP_THICK)
        turns = flip_turns("table_top", size, 2 * LEG_HALF[0], near, BarGeometry())
        ok = go(Flip(robots, "table_top", turns))
    world.step(60)
    rep.pose_errors = pose_errors(world, lay)
    z_top = world.part_pose("table_top")[:3, 2]
    rep.upright = bool(z_top[2] < -0.99) if flip else bool(z_top[2] > 0.99)
    rep.makespan = world.time
    rep.wall = time.perf_counter() - t_wall
    return rep
