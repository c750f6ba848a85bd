"""The floor build's fixed build frame: where on the cell's floor the assembly stands as it
is built, every part's target there and the jigs (`ikeabot.demo.floor_build`).

The cell builds on the base part, so its targets are in the base part's live frame
(`Cell.target_in_root`). A floor build lays the base part on last: its targets are fixed
world poses instead. `build_frame` puts the floor build's frame (`FloorBuild.root_pose`: z
up, the floor at 0) where the platform would stand, the assembly's footprint centred on the
cell's origin, and takes every part's blueprint pose and every jig into the world by it. Only
a layout built for a floor build has one (`Layout.build`); no other kit's cell changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ikeabot.blueprint.jig import Jig
from ikeabot.blueprint.support import part_boxes
from ikeabot.demo.blueprint import Blueprint
from ikeabot.demo.floor_build import FloorBuild
from ikeabot.transforms import trans


@dataclass(frozen=True)
class BuildFrame:
    """`place`: the floor build's frame in the world (a shift over the floor); `targets`:
    every part's kit frame in the world as built; `jigs`: in the floor build's frame
    (`ikeabot.sim.jigs.add_jigs(world, jigs, place)` adds them)."""

    place: np.ndarray
    targets: dict[str, np.ndarray]
    jigs: tuple[Jig, ...]

    def target(self, part: str) -> np.ndarray:
        """`part`'s kit frame in the world where the built assembly has it."""
        if part not in self.targets:
            raise KeyError(f"`{part}` is not a part of the floor build")
        return self.targets[part]

    def lowest(self, part: str, corners: np.ndarray) -> float:
        """The height of `part`'s lowest point at its target, `corners` (n x 3) its box's
        corners in its kit frame."""
        T = self.target(part)
        return float((corners @ T[:3, :3].T + T[:3, 3])[:, 2].min())


def build_frame(bp: Blueprint, fb: FloorBuild) -> BuildFrame:
    """The build frame of `bp`'s floor build `fb`: its assembly's footprint centred on the
    world's origin, standing on the floor."""
    boxes = np.vstack(list(part_boxes(bp.assembly, fb.root_pose).values()))
    lo, hi = boxes.min(axis=0), boxes.max(axis=0)
    place = trans(-float(lo[0] + hi[0]) / 2, -float(lo[1] + hi[1]) / 2, 0.0)
    to_world = place @ fb.root_pose
    targets = {name: to_world @ pose for name, (_, pose) in bp.parts.items()}
    return BuildFrame(place, targets, fb.jigs.jigs)
