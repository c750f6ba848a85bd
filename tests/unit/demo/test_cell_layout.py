"""The cell is laid out from the blueprint and kit; what the robots cannot build stops early.

No simulation here: `make_blueprint` (preplanner + generator in memory), `check_buildable`
and `plan_layout` on the shipped kits and on small kits written for the test.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import pytest

from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import GRIPPER_OPENING, check_buildable, part_model
from ikeabot.demo.cell import plan_layout
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

ROOT = Path(__file__).resolve().parents[3]
KITS = ROOT / "examples" / "kits"
CREW = {"deliverer": "DeliveryRobot", "assembler": "AssemblyRobot"}


def _lack_variant(tmp_path: Path, extents: tuple[float, float, float], hole_end: str) -> Path:
    """The Lack kit with legs of other half extents; the hole at the x = 0 or x = max end."""
    kit = tmp_path / "variant"
    kit.mkdir()
    shutil.copy(KITS / "lack" / "table_top.xml", kit / "table_top.xml")
    hx, hy, hz = extents
    (kit / "leg.xml").write_text(
        f"""<KinBody name="leg"><Body name="leg" type="dynamic"><Geom type="box">
<Extents>{hx} {hy} {hz}</Extents><Translation>{hx} {hy} {hz}</Translation>
</Geom></Body></KinBody>""",
        encoding="utf-8",
    )
    x, d = ("0.0", "1") if hole_end == "low" else (str(2 * hx), "-1")
    text = (KITS / "lack" / "lack.yaml").read_text(encoding="utf-8")
    text = text.replace(
        "{ diameter: double_screw, position: [0.0, 0.025, 0.025], direction: [1, 0, 0] }",
        f"{{ diameter: double_screw, position: [{x}, {hy}, {hz}], direction: [{d}, 0, 0] }}",
    ).replace("center: [0.200, 0.025, 0.025]", f"center: [{hx}, {hy}, {hz}]")
    (kit / "variant.yaml").write_text(text, encoding="utf-8")
    return kit / "variant.yaml"


def test_the_lack_cell_comes_from_the_kit_geometry() -> None:
    bp = make_blueprint(load_kit(KITS / "lack" / "lack.yaml"), tuple(CREW))
    lay = plan_layout(bp, CREW)
    assert lay.root == "table_top" and set(lay.parts) == set(bp.spots.values())
    # the top lies with its x = 0 edge on the hinge line, centred on y = 0, on the platform
    assert np.allclose(lay.root_pose[:3, 3], [0.0, -0.2755, 0.18])
    # the legs stand 0.4 m off the top: the far end of the platform is sized from that
    assert lay.stand_off == pytest.approx(0.4)
    (_, c, h), (_, c_end, h_end) = lay.platform
    assert c[0] - h[0] == pytest.approx(-0.44) and c_end[0] - h_end[0] == pytest.approx(-1.051)
    assert h[1] == pytest.approx(0.2755 - 0.04)  # the rims overhang the platform
    # legs staged in a row beside the lane, hole end towards the station, a base width apart
    ys = sorted(float(T[1, 3]) for T in lay.parts.values())
    assert np.allclose(np.diff(ys), 0.45)
    assert all(T[0, 3] < lay.station[0] for T in lay.parts.values())
    assert set(lay.robots) == set(CREW)


def test_a_bar_with_its_hole_at_the_far_end_is_turned_round(tmp_path: Path) -> None:
    kit = load_kit(_lack_variant(tmp_path, (0.2, 0.025, 0.025), "high"))
    bp = make_blueprint(kit, tuple(CREW))
    leg = next(p for p in bp.parts if p != bp.root)
    m = part_model(bp, leg)
    assert m.bar_in_part is not None
    # the bar frame's origin is at the hole (x = 0.4), its x axis pointing back along the leg
    assert np.allclose(m.bar_in_part[:3, 0], [-1, 0, 0])
    hole = m.bar_in_part @ np.array([0.0, m.width / 2, m.depth / 2, 1.0])
    assert np.allclose(hole[:3], [0.4, 0.025, 0.025])
    check_buildable(bp, [])


def test_a_leg_wider_than_the_gripper_is_refused_naming_the_limit(tmp_path: Path) -> None:
    kit = load_kit(_lack_variant(tmp_path, (0.2, 0.045, 0.045), "low"))
    bp = make_blueprint(kit, tuple(CREW))
    with pytest.raises(BackendError) as err:
        check_buildable(bp, [])
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    text = err.value.render()
    assert "part `leg[" in text and "90 mm across" in text
    assert f"{GRIPPER_OPENING * 1000:.0f} mm opening" in text


@pytest.mark.parametrize(
    ("kit", "part", "says"),
    [
        ("bookshelf", "side_panel[1]", "through 6 holes"),
        ("three_leg_stool", "leg[0]", "no skill press-fits a `dowel`"),
    ],
)
def test_kits_beyond_the_skills_name_the_part(kit: str, part: str, says: str) -> None:
    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), tuple(CREW))
    with pytest.raises(BackendError) as err:
        check_buildable(bp, [])
        plan_layout(bp, CREW)
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    assert f"part `{part}`" in err.value.render() and says in err.value.render()
