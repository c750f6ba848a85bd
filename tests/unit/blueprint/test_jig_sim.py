"""The bench stood on the floor in pybullet, its parts as their boxes at their blueprint poses
(`ikeabot.blueprint.support.part_boxes`): each leg panel stands on its own edge, the stretcher
stays on its jig (`ikeabot.sim.jigs.add_jigs`) and the seat on the leg panels' top edges;
without the jig the stretcher falls to the floor."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ikeabot.blueprint.jig import layout_jigs
from ikeabot.blueprint.support import part_boxes
from ikeabot.kit import load_kit
from ikeabot.preplan import preplan
from ikeabot.sim.jigs import add_jigs
from ikeabot.sim.world import PartSpec, World
from ikeabot.transforms import angle_between, rot4, trans

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
ORDER = ["leg_panel[0]", "leg_panel[1]", "stretcher", "seat"]
#: Wood, for the boxes' masses (kg/m^3).
DENSITY = 500.0
#: Where the bench stands in the world (a quarter turn and a shift, as a cell would put it).
PLACE = trans(0.4, -0.7, 0.0) @ rot4((0, 0, 1), np.pi / 2)


def _bench():
    result = preplan(load_kit(KITS / "bench" / "bench.yaml"))
    assert result.assembly is not None, result.failure
    bench = result.assembly
    low = min(float(b[:, 2].min()) for b in part_boxes(bench, np.eye(4)).values())
    return bench, trans(0.0, 0.0, -low)


def _settle(with_jig: bool) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each part's world pose at the start and after 2 s of simulated time."""
    bench, pose = _bench()
    boxes = part_boxes(bench, PLACE @ pose)
    with World() as w:
        w.add_floor()
        if with_jig:
            layout = layout_jigs(bench, ORDER, pose)
            assert layout.left is None and len(layout.jigs) == 1
            add_jigs(w, layout.jigs, PLACE)
        for name in ORDER:
            lo, hi = boxes[name].min(axis=0), boxes[name].max(axis=0)
            half = tuple(float(v) for v in (hi - lo) / 2)
            mass = DENSITY * float(np.prod(hi - lo))
            w.add_part(PartSpec(name, name, trans(*lo), half, mass))
        start = {name: w.part_pose(name) for name in ORDER}
        w.step(round(2.0 / w.dt))
        return {name: (start[name], w.part_pose(name)) for name in ORDER}


def _moved(poses: tuple[np.ndarray, np.ndarray]) -> tuple[float, float]:
    """How far (mm) and how much (deg) a part moved."""
    a, b = poses
    tilt = float(np.degrees(angle_between(a[:3, :3], b[:3, :3])))
    return float(np.linalg.norm(a[:3, 3] - b[:3, 3])) * 1000, tilt


def test_the_bench_stands_on_the_floor_with_its_stretcher_on_a_jig() -> None:
    settled = _settle(with_jig=True)
    for name in ORDER:
        mm, deg = _moved(settled[name])
        assert mm < 1.0 and deg < 0.5, (name, mm, deg)
    fallen = _settle(with_jig=False)
    drop = fallen["stretcher"][0][2, 3] - fallen["stretcher"][1][2, 3]
    assert drop > 0.1  # 0.12 m up with nothing under it: it falls to the floor
    for name in ("leg_panel[0]", "leg_panel[1]"):  # the leg panels stand on their own
        assert _moved(fallen[name])[1] < 0.5
