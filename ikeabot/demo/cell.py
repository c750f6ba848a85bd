"""The work cell of the Lack demo: where the parts and robots start, where hand-offs happen.

The table top lies inverted on a platform narrower than it (its rims overhang, as in the
paper's flip); the legs lie on the floor in a row beside it, their screw ends facing the lane the delivery
robot drives along (it picks and hands over facing the table, never turning round); it
hands legs over at a station at the head of the row. Holes near the platform's end are worked
from the table's sides, the others from its free end, so that one robot can place a leg
while another screws the previous one; robots with nothing to do drive back to their start. `seed` moves the legs and robots a little.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ikeabot.demo.blueprint import Blueprint, DemoError
from ikeabot.sim.geometry import rot4, trans
from ikeabot.sim.robot import SimRobot
from ikeabot.sim.scenario import LEG_MASS, PLATFORM_HEIGHT, TOP_MASS, add_platform
from ikeabot.sim.skills.manipulation import CARRY_REACH, BarGeometry
from ikeabot.sim.world import PartSpec, World

#: Robot starts by role, in order of declaration (x, y, yaw).
#: Where the delivery robot stands to hand a leg over (it faces -x; the taker faces it).
STATION = (2.2, -1.1, math.pi)
#: Robot starts by role, in order of declaration (x, y, yaw): the first delivery robot at the
#: station, the first assembly robot facing it (where legs are handed over).
STARTS = {
    "DeliveryRobot": [STATION, (2.2, 1.1, math.pi)],
    "AssemblyRobot": [(1.2, -1.1, 0.0), (-0.75, 1.05, 0.0), (-0.3, 1.6, 0.0)],
}
#: Where assembly robots wait when they are not the one at the hand-off spot (off the lanes).
HOMES = [(-0.75, -1.05, 0.0), (-0.75, 1.05, 0.0), (-0.3, 1.6, 0.0)]


@dataclass
class Cell:
    world: World
    blueprint: Blueprint
    root: str
    top_size: tuple[float, float, float]
    bars: dict[str, BarGeometry]
    robots: dict[str, SimRobot]
    roles: dict[str, str]
    station: tuple[float, float, float] = STATION
    start_poses: dict[str, np.ndarray] = field(default_factory=dict)
    homes: dict[str, tuple[float, float, float]] = field(default_factory=dict)

    def taker_spot(self) -> tuple[float, float, float]:
        """Where an assembly robot stands to take a leg at the station (face to face)."""
        x, y, yaw = self.station
        d = 2 * CARRY_REACH
        return (x + d * math.cos(yaw), y + d * math.sin(yaw), yaw + math.pi)

    def park_spot(self, robot: str, at_rest: list[str]) -> tuple[float, float, float]:
        """Where a robot with nothing to do waits: the first assembly robot at rest (empty
        handed) at the hand-off spot, where the next leg comes; every other robot at its home
        (where it started, or for the first assembly robot a spot off the lanes)."""
        taker = next(
            (r for r, t in self.roles.items() if t == "AssemblyRobot" and r in at_rest), None
        )
        if robot == taker:
            return self.taker_spot()
        return self.homes[robot]

    def target_in_root(self, spot: str) -> np.ndarray:
        return self.blueprint.target(spot)

    def hole_in_root(self, spot: str) -> np.ndarray:
        """The hole's centre on the root part (its frame), from the blueprint pose."""
        part = self.blueprint.spots[spot]
        bar = self.bars[part]
        T = self.blueprint.parts[part][1]
        return (T @ np.array([0.0, bar.axis_offset[0], bar.axis_offset[1], 1.0]))[:3]

    def approach(self, spot: str, tool: bool = False) -> np.ndarray:
        """World direction a gripper (or with `tool` the Torq tool) comes in along at `spot`.

        Legs are placed from the nearer side of the table, or from its free end (away from
        the platform) for the holes there; they are screwed from the sides, so the robot
        that screws one leg is never where the next one is being placed."""
        sx, sy, _ = self.top_size
        h = self.hole_in_root(spot)
        R = self.world.part_pose(self.root)[:3, :3]
        if h[0] > sx / 2 and not tool:
            a = np.array([-1.0, 0.0, 0.0])
        else:
            a = np.array([0.0, 1.0 if h[1] < sy / 2 else -1.0, 0.0])
        out = R @ a
        out[2] = 0.0
        return out / np.linalg.norm(out)

    def near_hinge(self) -> tuple[str, str]:
        """The two parts at the root's x = 0 edge (the flip's first hinge), y = 0 side first."""
        near = sorted(
            (self.hole_in_root(s)[1], p)
            for s, p in self.blueprint.spots.items()
            if self.hole_in_root(s)[0] < self.top_size[0] / 2
        )
        if len(near) != 2:
            raise DemoError("the flip needs two legs on the hinge edge of the top")
        return near[0][1], near[1][1]


def _box(blueprint: Blueprint, kit, part: str) -> tuple[tuple[float, float, float], np.ndarray]:
    ptype = kit.part(blueprint.parts[part][0])
    boxes = [s for s in ptype.shapes if s.kind == "box"]
    if len(boxes) != 1 or len(ptype.shapes) != 1:
        raise DemoError(f"`{part}`: the Lack demo needs parts made of one box each")
    b = boxes[0]
    return tuple(float(h) for h in b.half_extents), np.asarray(b.transform[:3, 3], float)


def bar_geometry(blueprint: Blueprint, kit, part: str) -> BarGeometry:
    """A leg-like bar: long along its x, its screw hole at x = 0 pointing along +x."""
    half, centre = _box(blueprint, kit, part)
    ptype = kit.part(blueprint.parts[part][0])
    if len(ptype.holes) != 1:
        raise DemoError(f"`{part}`: the Lack demo needs bars with one screw hole at an end")
    hole = ptype.holes[0]
    ok = (
        abs(hole.position[0]) < 1e-6
        and abs(hole.position[1] - centre[1]) < 1e-6
        and abs(hole.position[2] - centre[2]) < 1e-6
        and hole.direction[0] > 0.999
        and half[0] > 2 * max(half[1], half[2])
    )
    if not ok:
        raise DemoError(f"`{part}`: its hole must be at the centre of its x = 0 end, along +x")
    return BarGeometry(2 * half[0], (float(centre[1]), float(centre[2])), 2 * half[1])


def build_cell(
    world: World,
    blueprint: Blueprint,
    kit,
    robot_types: dict[str, str],
    seed: int = 0,
    mass_scale: float = 0.1,
) -> Cell:
    """Floor, platform, the kit's parts (root inverted on the platform), the robots."""
    rng = np.random.default_rng(seed)
    root = blueprint.root
    top_half, top_centre = _box(blueprint, kit, root)
    size = tuple(2 * h for h in top_half)
    world.add_floor()
    add_platform(world, size[0])
    jitter = seed != 0
    top_pose = trans(0.0, -size[1] / 2, PLATFORM_HEIGHT)
    if jitter:
        top_pose = trans(*rng.uniform(-0.003, 0.003, 2), 0.0) @ top_pose
    world.add_part(
        PartSpec(
            root,
            "root",
            top_pose,
            top_half,
            TOP_MASS * mass_scale,
            center_in_part=tuple(top_centre),
        )
    )
    bars: dict[str, BarGeometry] = {}
    starts = {root: top_pose}
    legs = sorted(p for p in blueprint.parts if p != root)
    if set(legs) != set(blueprint.spots.values()):
        raise DemoError("every part but the root must join the root (the Lack demo)")
    for i, name in enumerate(legs):
        bar = bar_geometry(blueprint, kit, name)
        bars[name] = bar
        half, centre = _box(blueprint, kit, name)
        # Hole end towards +x: the delivery robot picks facing -x, as it hands over.
        pose = trans(1.85, -1.75 - 0.45 * i, 0.0) @ rot4((0, 0, 1), math.pi)
        if jitter:
            dx, dy = rng.uniform(-0.015, 0.015, 2)
            pose = (
                trans(dx, dy, 0.0) @ rot4((0, 0, 1), rng.uniform(-0.035, 0.035), pose[:3, 3]) @ pose
            )
        starts[name] = pose
        world.add_part(
            PartSpec(name, "bar", pose, half, LEG_MASS * mass_scale, center_in_part=tuple(centre))
        )
    robots: dict[str, SimRobot] = {}
    used = {k: 0 for k in STARTS}
    for name, rtype in robot_types.items():
        if rtype not in STARTS or used[rtype] >= len(STARTS[rtype]):
            raise DemoError(
                f"robot `{name}`: the Lack cell has room for "
                f"{len(STARTS.get(rtype, []))} robots of type {rtype}"
            )
        x, y, yaw = STARTS[rtype][used[rtype]]
        used[rtype] += 1
        if jitter:
            x, y = x + rng.uniform(-0.03, 0.03), y + rng.uniform(-0.03, 0.03)
        robots[name] = world.add_robot(name, (x, y, yaw))
    homes = {n: rb.base_pose() for n, rb in robots.items()}
    assemblers = [n for n, t in robot_types.items() if t == "AssemblyRobot"]
    for k, n in enumerate(assemblers):
        homes[n] = HOMES[k]
    return Cell(
        world,
        blueprint,
        root,
        size,
        bars,
        robots,
        dict(robot_types),
        start_poses=starts,
        homes=homes,
    )
