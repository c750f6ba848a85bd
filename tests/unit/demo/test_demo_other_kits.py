"""Kits written by someone else, through `ikeabot demo` (slow: minutes each).

- `round_leg_table`: a box top on four round legs (KinBody cylinders), screwed: the world
  builds the legs as cylinders, the skills take them as bars about their axis.
- `mesh_stool`: a three-legged stool whose seat and legs are STL meshes, dowelled (run end
  to end with `three_leg_stool` in `test_demo_stools.py`).
- `dowel_shelf`: a two-board shelf, the back board dowelled onto the bottom by two dowels.

The shelf's back board is beyond one youBot's wrist held at its edge (the hand's own torque
counted, `ikeabot.blueprint.lift`): two robots carry it standing, each by one upright edge,
onto its dowels (`carry_back_on_bottom`), which are seated as it is set down.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from demo_runs import built_report

KITS = Path(__file__).resolve().parent / "kits"


def _assembled(kit: str, out: Path) -> dict:
    return built_report(KITS / kit / f"{kit}.yaml", out)


@pytest.mark.slow
@pytest.mark.parametrize(
    "kit",
    [
        "round_leg_table",
        # mesh_stool: tests/unit/demo/test_demo_stools.py
        "dowel_shelf",
    ],
)
def test_a_kit_written_elsewhere_is_built_end_to_end(kit: str, tmp_path: Path) -> None:
    report = _assembled(kit, tmp_path)
    if kit == "dowel_shelf":  # the back board is carried standing by two robots
        carries = [s for s in report["steps"] if s["action"] == "carry_back_on_bottom"]
        assert carries and carries[-1]["ok"] and len(carries[-1]["robots"]) == 2


def test_the_mesh_stool_is_meshes_and_the_shelf_dowels() -> None:
    from ikeabot.kit import load_kit
    from ikeabot.sim.bodies import mass_properties

    stool = load_kit(KITS / "mesh_stool" / "mesh_stool.yaml")
    for name in ("seat", "leg"):
        part = stool.part(name)
        assert part.file.suffix == ".stl" and {s.kind for s in part.shapes} == {"mesh"}
    leg = mass_properties(stool.part("leg").shapes)
    assert leg.volume == pytest.approx(3.14159 * 0.017**2 * 0.40, rel=0.02)
    assert leg.com == pytest.approx([0.0, 0.0, 0.20], abs=1e-4)
    shelf = load_kit(KITS / "dowel_shelf" / "dowel_shelf.yaml")
    assert [f.name for f in shelf.fasteners] == ["dowel"]
