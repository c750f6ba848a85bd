"""The fasteners of the shipped panel kits, from their hole geometry (no simulation): the
bench's wood screws are driven through the seat, whose top face lies on the platform as the
bench is built (refused, naming that, by the capability check and by the choice of build
orientation); the cube shelf's cam bolts are turned from a panel's face (accepted by the
part checks and by the layout: their rings, above the tool's reach from above, are within
the band a level hand with its wrist rolled a quarter turn holds)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from ikeabot.blueprint.upright import work_frames
from ikeabot.demo.blueprint import make_blueprint
from ikeabot.demo.capability import box_of, check_part, fastened_panels
from ikeabot.demo.orientation import choose_orientation
from ikeabot.demo.panel_fasteners import panel_fasteners, reach_problem
from ikeabot.kit import load_kit
from ikeabot.problems import EXIT_CANNOT_BUILD, BackendError

KITS = Path(__file__).resolve().parents[3] / "examples" / "kits"
CREW = ("deliverer", "assembler", "assembler_2")


def _bp(kit: str):
    return make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), CREW)


def _joined_face_up(bp) -> np.ndarray:
    """The base part's first work frame: its joined face up."""
    return work_frames(bp.assembly, box_of(bp, bp.root)[1])[0].frame


def test_the_bench_screws_go_through_the_seat_from_its_face_on_the_platform() -> None:
    bp = _bp("bench")
    work = _joined_face_up(bp)
    fasteners = panel_fasteners(bp, "leg_panel[0]", work)
    assert not isinstance(fasteners, str)
    assert [f.head_part for f in fasteners] == ["seat", "seat"]
    assert all(f.kind == "screw" and f.free == pytest.approx(0.05) for f in fasteners)
    assert "driven upwards from the face of `seat`" in (reach_problem(bp, fasteners, work) or "")
    with pytest.raises(BackendError) as err:
        check_part(bp, "leg_panel[0]")
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    assert "part `leg_panel[0]`" in err.value.render()
    assert "no robot reaches its head until the assembly is turned" in err.value.render()


def test_the_bench_is_not_built_the_way_its_screws_point_up() -> None:
    """The choice of build orientation refuses the way up in which the seat's screw heads
    face the platform, naming the part and the screw; the bench's team action (the flip)
    leaves it no other way."""
    bp = _bp("bench")
    assert fastened_panels(bp) == ("leg_panel[0]", "leg_panel[1]", "stretcher")
    with pytest.raises(BackendError) as err:
        choose_orientation(bp, 0.18)
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    assert "part `leg_panel[0]`" in text and "driven upwards from the face of `seat`" in text
    assert "its joined bottom face up" in text
    assert "the team action turns the assembly over" in text
    # standing on the floor, the seat's screws would be held (their rings 0.49 m up, the
    # tool level) and the stretcher's upper ones too, 0.165 m up and driven level: above
    # the tool from above (about 0.15 m at most), within the quarter-turned level hand's band
    assert "built standing on the floor, `seat` carried on last" in text
    assert "every screw head would be within the arm's reach" in text


def test_standing_on_the_floor_the_seat_and_stretcher_screws_are_reached() -> None:
    from ikeabot.demo.panel_fasteners import unreachable_ring
    from ikeabot.transforms import trans

    bp = _bp("bench")
    on_legs = trans(0.0, 0.0, 0.42)  # the seat's kit frame, on the 0.42 m legs
    work = np.eye(4)  # its joined (bottom) face down
    assert unreachable_ring(bp, ("leg_panel[0]", "leg_panel[1]"), on_legs, work) is None
    # 0.165 m up, driven level: held level with the wrist rolled (`reach.side_band`)
    assert unreachable_ring(bp, ("stretcher",), on_legs, work) is None
    # lifted 0.5 m, the stretcher's upper rings (0.665 m) are above that band: refused
    stuck = unreachable_ring(bp, ("stretcher",), trans(0.0, 0.0, 0.92), work)
    assert stuck is not None and stuck[0] == "stretcher"
    assert "0.635 m above the floor (driven level)" in stuck[1]
    assert "the wrist rolled a quarter turn, 0.0" in stuck[1]


@pytest.mark.parametrize("down", ["+y", "-y"])
def test_lying_on_a_long_edge_the_bench_screws_are_all_driven_level(down: str) -> None:
    """Lying on a long edge (a quarter turn, not its own inverse) the seat's top face and the
    leg panels' outer faces are upright: every screw is driven level, none upwards."""
    from ikeabot.blueprint.upright import base_to_work, lying_frame

    bp = _bp("bench")
    work = lying_frame("bottom", down, box_of(bp, bp.root)[1])  # type: ignore[arg-type]
    for part in fastened_panels(bp):
        fasteners = panel_fasteners(bp, part, work)
        assert not isinstance(fasteners, str) and reach_problem(bp, fasteners, work) is None
        for f in fasteners:
            d = (base_to_work(work) @ bp.parts[f.head_part][1])[:3, :3] @ np.asarray(f.axis)
            assert abs(float(d[2])) < 1e-9


def test_the_cube_shelf_cams_are_turned_from_a_panel_face() -> None:
    bp = _bp("cube_shelf")
    work = _joined_face_up(bp)
    for panel in ("panel[0]", "panel[1]"):
        fasteners = panel_fasteners(bp, panel, work)
        assert not isinstance(fasteners, str)
        (cam,) = fasteners  # the dowel beside it is pressed, not driven
        assert cam.kind == "cam" and cam.head_part == panel
        assert abs(sum(cam.axis)) == 1.0 and cam.axis[2] != 0.0  # across the panel's 18 mm
        assert reach_problem(bp, fasteners, work) is None
        check_part(bp, panel, work)  # no longer refused


@pytest.mark.parametrize(
    ("z", "drive", "held"),
    [
        (0.40, (0.0, 0.0, -1.0), True),  # driven down: the ring level, 0.36 m up
        (0.22, (0.0, 0.0, -1.0), False),  # too low for the level hand
        (0.10, (-1.0, 0.0, 0.0), True),  # driven level: the tool from above, low down
        (0.26, (-1.0, 0.0, 0.0), True),  # the cube shelf's cams: level, the wrist rolled
        (0.60, (-1.0, 0.0, 0.0), False),  # above what the rolled level hand holds
    ],
)
def test_the_ring_is_held_only_where_the_arm_reaches(
    z: float, drive: tuple[float, float, float], held: bool
) -> None:
    from ikeabot.demo.panel_fasteners import ring_reachable
    from ikeabot.kinematics.model import YoubotModel
    from ikeabot.sim.skills.fasten import Fastener

    f = Fastener("screw", "p", "p", (0.0, 0.0, 0.0), drive)
    head, u = np.array([0.0, 0.0, z]), np.asarray(drive)
    assert ring_reachable(YoubotModel.build(), f, head, u) is held


def test_the_cube_shelf_cams_are_held_level_with_the_wrist_rolled() -> None:
    """Built on its back, the shelf's panels (carried and slid on by two robots) have their
    cams driven level, the rings 0.26 m up: above what the tool coming from above holds, but
    within the band of a level hand with its wrist rolled a quarter turn, so the layout
    passes them (`unreachable_ring`), and the choice of orientation keeps that way up."""
    from ikeabot.demo.cell import plan_layout
    from ikeabot.demo.orientation import ring_problem
    from ikeabot.sim.skills.reach import side_band_of

    bp = _bp("cube_shelf")
    assert {"panel[0]", "panel[1]"} <= set(bp.carried)
    crew = {
        "deliverer": "DeliveryRobot",
        "assembler": "AssemblyRobot",
        "assembler_2": "AssemblyRobot",
    }
    low, high = side_band_of()
    assert low < 0.26 < high
    plan_layout(bp, crew)  # no longer refused
    o = choose_orientation(bp, 0.18)
    assert o.stuck is None and ring_problem(bp, o.frame, 0.18) is None
    # on a platform 0.4 m higher the rings (0.66 m) are beyond it: refused, naming the band
    stuck = ring_problem(bp, o.frame, 0.58)
    assert stuck is not None and stuck[0] == "panel[0]"
    assert "cam head would be 0.660 m above the floor" in stuck[1]
    assert "the wrist rolled a quarter turn" in stuck[1]


def test_built_on_its_back_the_cube_shelf_cams_are_turned_from_the_outer_faces() -> None:
    """Neither broad face of a panel is up when the shelf lies on its back: the cam is turned
    from the one facing away from the assembly (driven inwards), not from inside the box."""
    from ikeabot.blueprint.upright import base_to_work

    bp = _bp("cube_shelf")
    work = choose_orientation(bp, 0.18).work

    def centre(p: str) -> np.ndarray:
        lo, hi = bp.part_type(p).bounds()
        return (bp.parts[p][1] @ np.array([*((lo + hi) / 2), 1.0]))[:3]

    middle = np.mean([centre(p) for p in bp.parts], axis=0)
    for part in fastened_panels(bp):
        fasteners = panel_fasteners(bp, part, work)
        assert not isinstance(fasteners, str) and fasteners
        for f in fasteners:
            T = bp.parts[f.head_part][1]
            d = T[:3, :3] @ np.asarray(f.axis, float)
            assert abs(float((base_to_work(work)[:3, :3] @ d)[2])) < 1e-9  # driven level
            head = (T @ np.array([*f.head, 1.0]))[:3]
            c = centre(f.head_part)
            assert float(np.dot(head - c, d)) < 0.0, part  # in the face it is driven in from
            assert float(np.dot(d, c - middle)) < 0.0, part  # driven inwards: the outer face
