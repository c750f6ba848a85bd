"""The cell is laid out from the blueprint and kit; what the robots cannot build stops early.

No simulation here: `make_blueprint` (preplanner + generator in memory), `check_buildable`
and `plan_layout` on the shipped kits and on small kits written for the test.
"""

from __future__ import annotations

import shutil
from dataclasses import replace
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
    assert "part `leg[" in text and "90 mm across at its thinnest" in text
    assert f"{GRIPPER_OPENING * 1000:.0f} mm opening" in text


@pytest.mark.parametrize(
    ("kit", "part", "says"),
    [
        ("bench", "leg_panel[0]", "no robot reaches its head until the assembly is turned"),
    ],
)
def test_kits_beyond_the_skills_name_the_part(kit: str, part: str, says: str) -> None:
    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), tuple(CREW))
    with pytest.raises(BackendError) as err:
        check_buildable(bp, [])
        plan_layout(bp, CREW)
    assert err.value.exit_code == EXIT_CANNOT_BUILD
    assert f"part `{part}`" in err.value.render() and says in err.value.render()


def test_the_grasp_comes_from_the_shape() -> None:
    """A bar is taken about its long axis, a panel at an edge, pads across its thickness."""
    from ikeabot.blueprint.lift import choose_grasp

    leg = choose_grasp(np.array([0.2, 0.025, 0.025]))
    assert leg.kind == "bar" and leg.width == pytest.approx(0.05) and leg.reach == 0.0
    shelf = choose_grasp(np.array([0.282, 0.14, 0.009]))
    assert shelf.kind == "panel_edge" and shelf.axis == 2
    assert shelf.width == pytest.approx(0.018) and shelf.reach == pytest.approx(0.14)
    stretcher = choose_grasp(np.array([0.385, 0.02, 0.03]))  # 40 x 60 mm: a bar
    assert stretcher.kind == "bar" and stretcher.width == pytest.approx(0.04)


def test_a_panel_too_heavy_for_its_wrist_is_refused(tmp_path: Path) -> None:
    """A 0.49 kg (simulated) 12 mm thick board, 1 x 0.9 m: within the payload, but held at its edge its
    weight pulls more than the wrist's 2 N m: the blueprint gives it a team carry (which the
    check accepts); one arm alone is refused."""
    from dataclasses import replace

    from ikeabot.blueprint.lift import WRIST_EFFORT

    kit = load_kit(_lack_variant(tmp_path, (0.5, 0.45, 0.006), "low"))
    bp = make_blueprint(kit, tuple(CREW))
    assert len(bp.carried) == 4
    check_buildable(bp, [])
    with pytest.raises(BackendError) as err:
        check_buildable(replace(bp, carried=frozenset()), [])
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `leg[" in text
    assert f"the youBot wrist's {WRIST_EFFORT:g} N m" in text


def _dowelled_lack(tmp_path: Path, extra: str = "") -> Path:
    path = _lack_variant(tmp_path, (0.2, 0.025, 0.025), "low")
    text = path.read_text(encoding="utf-8").replace("double_screw", "dowel")
    path.write_text(text + extra, encoding="utf-8")
    return path


def test_a_dowelled_leg_is_pressed_home(tmp_path: Path) -> None:
    """Legs joined by dowels get `press_fit` steps, which a skill executes (PressFit); told
    by the kit that the fastener is screwed, they are screwed."""
    from ikeabot.demo.capability import SKILL_KINDS

    bp = make_blueprint(load_kit(_dowelled_lack(tmp_path)), tuple(CREW))
    assert bp.kinds["press_fit"] == "press_fit" and "press_fit" in SKILL_KINDS
    assert len(check_buildable(bp, [])) == 4
    other = tmp_path / "screwed"
    other.mkdir()
    bp = make_blueprint(
        load_kit(_dowelled_lack(other, "attach_kinds: {dowel: screw}\n")), tuple(CREW)
    )
    assert len(check_buildable(bp, [])) == 4


@pytest.mark.parametrize(("kit", "turned"), [("lack", False), ("three_leg_stool", True)])
def test_a_base_part_joined_on_its_underside_starts_inverted(kit: str, turned: bool) -> None:
    """The seat's legs join its -z face: the cell lays it with that face up (its work frame a
    half turn about x), the joined parts standing off it above the platform."""
    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), tuple(CREW))
    layout = plan_layout(bp, CREW)
    W = layout.work
    assert np.allclose(W @ W, np.eye(4))  # its own inverse
    assert bool(W[2, 2] < 0) is turned
    assert (layout.root_pose @ W)[2, 2] == pytest.approx(1.0)  # the work frame's z is up
    assert layout.stand_off > 0.3  # the legs stand above the joined face
    for spot, index in bp.holes.items():
        hole = bp.part_type(bp.root).holes[index]
        world_dir = layout.root_pose[:3, :3] @ np.asarray(hole.direction)
        assert world_dir[2] == pytest.approx(-1.0), spot  # every hole opens upwards


#: The peg board's board (0.030 x 0.400 x 0.500 m, the pegs join its +x face) turned so that
#: its +x face becomes the named one.
FACE_TURNS = {
    "+x": np.eye(3),
    "-x": np.diag([-1.0, -1.0, 1.0]),
    "+y": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "-y": np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
    "top": np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]]),
    "bottom": np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]),
}


def _peg_board_on(face: str, tmp_path: Path) -> Path:
    """The peg board test kit with its board described so that the pegs join its `face`."""
    Q = FACE_TURNS[face]
    size = np.array([0.030, 0.400, 0.500])
    corners = np.array([[x, y, z] for x in (0, 1) for y in (0, 1) for z in (0, 1)]) * size
    shift = -(corners @ Q.T).min(axis=0)
    half = np.abs(Q) @ (size / 2)
    centre = Q @ (size / 2) + shift
    kit = tmp_path / face
    shutil.copytree(TEST_KITS / "peg_board", kit)
    (kit / "board.xml").write_text(
        f"""<KinBody name="board"><Body name="board" type="dynamic"><Geom type="box">
<Extents>{half[0]:.4f} {half[1]:.4f} {half[2]:.4f}</Extents>
<Translation>{centre[0]:.4f} {centre[1]:.4f} {centre[2]:.4f}</Translation>
</Geom></Body></KinBody>""",
        encoding="utf-8",
    )

    def vec(v: np.ndarray) -> str:
        return "[" + ", ".join(f"{float(x):.4f}" for x in v) + "]"

    holes = ",\n".join(
        f"    {{ diameter: double_screw, position: {vec(Q @ np.array([0.030, y, z]) + shift)}, "
        f"direction: {vec(Q @ np.array([-1.0, 0.0, 0.0]))} }}"
        for y in (0.040, 0.360)
        for z in (0.040, 0.460)
    )
    text = (kit / "peg_board.yaml").read_text(encoding="utf-8")
    start, end = text.index("board: {"), text.index("peg: {")
    board = (
        f"board: {{\n  file: board.xml,\n  center: {vec(centre)},\n  holes: [\n{holes}\n  ]\n}}\n"
    )
    (kit / "peg_board.yaml").write_text(text[:start] + board + text[end:], encoding="utf-8")
    return kit / "peg_board.yaml"


@pytest.mark.parametrize("face", list(FACE_TURNS))
def test_the_base_part_lies_with_the_face_its_parts_join_up(face: str, tmp_path: Path) -> None:
    """Whichever face of the board the pegs join, the cell lays the board on the opposite
    one (its work frame's z the joined face's normal, axis-aligned with the world): the same
    footprint on the platform, the pegs standing 0.30 m off it, every hole opening upwards
    at the face's height. Only a board joined on its top or underside is turned over at the
    end; joined on a side face it is finished as built (the poses are relative to it)."""
    from ikeabot.blueprint.upright import NORMALS, joined_face

    bp = make_blueprint(load_kit(_peg_board_on(face, tmp_path)), tuple(CREW))
    assert joined_face(bp.assembly) == face
    layout = plan_layout(bp, CREW)
    W = layout.work
    assert np.allclose(W[:3, :3] @ [0, 0, 1], NORMALS[face])
    assert np.allclose((layout.root_pose @ W)[:3, :3], np.eye(3))
    assert layout.root_half[2] == pytest.approx(0.015)  # lying on its back
    assert sorted(layout.root_half[:2]) == pytest.approx([0.2, 0.25])
    assert layout.stand_off == pytest.approx(0.3)
    _, c, h = layout.platform[0]
    assert h[1] == pytest.approx(layout.root_half[1] - 0.04)  # the rims overhang it
    assert c[0] + h[0] == pytest.approx(2 * layout.root_half[0] + 0.02)
    face_z = 0.18 + 0.03
    for spot, index in bp.holes.items():
        hole = bp.part_type(bp.root).holes[index]
        d = layout.root_pose[:3, :3] @ np.asarray(hole.direction)
        at = layout.root_pose @ np.array([*hole.position, 1.0])
        assert d[2] == pytest.approx(-1.0) and at[2] == pytest.approx(face_z), spot
        assert 0.0 < at[0] < 2 * layout.root_half[0] and abs(at[1]) < layout.root_half[1]
    assert bool(bp.team_action) is (face in ("top", "bottom"))


def test_a_bookshelf_side_panel_lies_flat() -> None:
    """The bookshelf's base side panel (0.018 x 0.28 x 1.0 m, its shelves join its +x face)
    lies flat, 1.0 m along the platform, the shelves standing 0.564 m off it."""
    from ikeabot.blueprint.upright import work_frame
    from ikeabot.demo.capability import box_of

    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), tuple(CREW))
    half, centre = box_of(bp, bp.root)
    W = work_frame(bp.assembly, centre)
    assert W is not None
    assert np.allclose(np.abs(W[:3, :3].T) @ half, [0.5, 0.14, 0.009])
    assert bp.team_action == ""
    assert bp.root not in bp.carried  # its type may be carried; the base part is not moved


@pytest.mark.parametrize(
    ("kit", "part", "n"),
    [("bench", "leg_panel[0]", 2), ("bookshelf", "side_panel[1]", 6), ("stool", "lower_top", 4)],
)
def test_the_hole_pairs_of_a_part_placed_on_several_holes(kit: str, part: str, n: int) -> None:
    """What PlaceJoins is given, from the blueprint alone: at the part's blueprint pose each
    of its holes sits on its partner's, and the partners' holes share one axis."""
    from ikeabot.demo.cell import hole_pairs
    from ikeabot.sim.joins import common_axis

    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), tuple(CREW))
    pairs = hole_pairs(bp, part)
    assert len(pairs) == n
    T = bp.parts[part][1]
    for pair in pairs:
        here = (T @ np.array([*pair.on_part, 1.0]))[:3]
        assert np.linalg.norm(here - np.asarray(pair.on_base)) < 1e-3
    axis = common_axis(pairs)
    assert axis is not None and all(np.dot(p.direction, axis) > 0.999 for p in pairs)


TEST_KITS = ROOT / "tests" / "unit" / "demo" / "kits"


def test_a_panel_beyond_the_wrist_held_at_its_edge_is_refused() -> None:
    """The shelf's back board (0.15 kg simulated) held level at its edge, 280 mm from its
    centre of mass: the hand alone loads the wrist pitch with 1.76 N m of its 2 N m."""
    from ikeabot.demo.capability import level_wrist_load

    hand, tcp = level_wrist_load()
    assert hand == pytest.approx(1.76, abs=0.01) and tcp == pytest.approx(0.201, abs=0.002)
    from dataclasses import replace

    bp = make_blueprint(load_kit(TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml"), tuple(CREW))
    with pytest.raises(BackendError) as err:  # without the team carry the blueprint gives it
        check_buildable(replace(bp, carried=frozenset()), [])
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `back`" in text
    assert "280 mm from its centre of mass" in text and "wrist pitch" in text


def test_a_panel_stands_in_a_rack_as_it_stands_built() -> None:
    """The bookend's upright: in its rack it stands as on the base (turned about the
    vertical), its pick edge towards +x, the pick grasp at the rack's grasp height above a
    pedestal, the walls below the pads; the station leaves room for the panel between the
    giver's and the taker's grasps."""
    from ikeabot.demo.panel import EDGE_DEPTH, PAD_CLEARANCE, RACK_GRASP_HEIGHT
    from ikeabot.sim.skills.manipulation import CARRY_REACH

    bp = make_blueprint(load_kit(TEST_KITS / "bookend" / "bookend.yaml"), tuple(CREW))
    models = check_buildable(bp, [])
    g = models["upright"].panel
    assert g is not None and g.thickness == pytest.approx(0.018)
    layout = plan_layout(bp, CREW)
    T = layout.parts["upright"]
    final = layout.root_pose[:3, :3] @ bp.parts["upright"][1][:3, :3]
    assert final @ g.up == pytest.approx([0.0, 0.0, 1.0])
    assert T[:3, :3] @ g.up == pytest.approx([0.0, 0.0, 1.0])
    assert (T[:3, :3] @ -g.pick_in) == pytest.approx([1.0, 0.0, 0.0], abs=1e-9)
    pick = T @ np.array([*g.pick, 1.0])
    assert pick[2] == pytest.approx(RACK_GRASP_HEIGHT)
    walls = [b for b in layout.racks if "wall" in b[0]]
    assert len(walls) == 2
    assert all(c[2] + h[2] <= pick[2] - PAD_CLEARANCE + 1e-9 for _, c, h in walls)
    assert layout.hand_off_gap == pytest.approx(2 * CARRY_REACH + g.width - 2 * EDGE_DEPTH)
    assert layout.station[0] - layout.robots["assembler"][0] == pytest.approx(layout.hand_off_gap)


def test_a_part_carried_higher_than_a_level_hand_reaches_is_refused() -> None:
    """Built with its joined face up (as an assembly the team action turns over must be),
    the bookshelf's second side panel goes on flat onto the shelves' upper ends, 0.77 m
    above the floor with its base side panel lying on the platform: beyond the 0.53 m a
    youBot's level hand reaches (pinocchio). The carried top of the test kit, 0.455 m up, is
    within it."""
    from ikeabot.demo.orientation import choose_orientation
    from ikeabot.demo.reach import level_reach_height

    reach = level_reach_height()
    assert 0.5 < reach < 0.56
    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), tuple(CREW))
    with pytest.raises(BackendError) as err:
        plan_layout(replace(bp, carried=frozenset({"side_panel[1]"}), team_action="flip"), CREW)
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `side_panel[1]`" in text
    assert "0.77 m above the floor" in text and f"reaches {reach:.2f} m up level" in text
    assert "its joined +x face up, on the cell's 0.18 m platform" in text
    top = make_blueprint(load_kit(TEST_KITS / "carried_top" / "carried_top.yaml"), tuple(CREW))
    plan_layout(top, CREW)
    needs = {n.part: n.height for n in choose_orientation(top, 0.18).needs}
    assert needs["lower_top"] == pytest.approx(0.455)


@pytest.mark.parametrize(
    "kit",
    [
        KITS / "lack" / "lack.yaml",
        KITS / "stool" / "stool.yaml",
        KITS / "three_leg_stool" / "three_leg_stool.yaml",
        TEST_KITS / "dowel_shelf" / "dowel_shelf.yaml",
        TEST_KITS / "carried_top" / "carried_top.yaml",
        TEST_KITS / "mesh_stool" / "mesh_stool.yaml",
        TEST_KITS / "two_board_shelf" / "two_board_shelf.yaml",
        TEST_KITS / "bookend" / "bookend.yaml",
    ],
    ids=lambda p: p.stem,
)
def test_a_kit_that_fits_joined_face_up_keeps_that_frame(kit: Path) -> None:
    """Every panel of these kits is held within the level reach with the base part's joined
    face up, so the cell keeps that frame (the one `upright.work_frame` gives, bit for bit)
    and the layout it has always had."""
    from ikeabot.blueprint.upright import work_frame
    from ikeabot.demo.capability import box_of
    from ikeabot.demo.orientation import choose_orientation

    bp = make_blueprint(load_kit(kit), tuple(CREW))
    chosen = choose_orientation(bp, 0.18)
    assert not chosen.frame.lying and not chosen.over()
    assert np.array_equal(chosen.work, work_frame(bp.assembly, box_of(bp, bp.root)[1]))
    assert np.array_equal(plan_layout(bp, CREW).work, chosen.work)


def test_the_bookshelf_is_built_on_its_back() -> None:
    """Joined face up, the second side panel would be carried flat 0.77 m up; lying on its
    back (its joined +x face level, resting on a long edge) every panel stands 0.28 m tall on
    the platform and is held at 0.32 m, within the reach: the cell takes that way. There the
    shelves go onto their dowels sideways, along their length: each waits standing on the
    platform in line with its dowels, between two walls, to be slid onto them
    (`ikeabot.sim.skills.slide`); the second side panel's stand is beyond the robot pushing
    a shelf."""
    from ikeabot.blueprint.upright import work_frames
    from ikeabot.demo.capability import box_of
    from ikeabot.demo.carry_stage import SLIDE_BACK, slide_direction
    from ikeabot.demo.orientation import choose_orientation, grasp_needs

    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), tuple(CREW))
    chosen = choose_orientation(bp, 0.18)
    assert chosen.frame.lying and chosen.frame.down in ("+y", "-y")
    assert chosen.frame.joined == "+x"
    assert {n.part for n in chosen.needs} == set(bp.parts) - {bp.root}
    assert all(n.height == pytest.approx(0.18 + 0.14) for n in chosen.needs)
    first = work_frames(bp.assembly, box_of(bp, bp.root)[1])[0]
    up = replace(chosen, frame=first, needs=grasp_needs(bp, first, 0.18))
    assert [(n.part, round(n.height, 2)) for n in up.over()] == [("side_panel[1]", 0.77)]
    W = chosen.work
    assert np.allclose(W[:3, :3] @ [1, 0, 0], [1, 0, 0])  # the shelves stand off along +x
    layout = plan_layout(bp, CREW)
    names = {b[0] for b in layout.platform}
    for k in range(3):
        shelf = f"shelf[{k}]"
        final = layout.root_pose @ bp.parts[shelf][1]
        d = slide_direction(bp, shelf, layout.models[shelf], final, layout.root_pose)
        assert d is not None and np.allclose(d, [-1, 0, 0])
        start = layout.parts[shelf]
        assert np.allclose(start[:3, :3], final[:3, :3])
        assert np.allclose(start[:3, 3] - final[:3, 3], [SLIDE_BACK, 0, 0.002])
        assert {f"stand_{shelf}_wall_0_0", f"stand_{shelf}_wall_1_0"} <= names
    side = layout.parts["side_panel[1]"]
    final = layout.root_pose @ bp.parts["side_panel[1]"][1]
    assert slide_direction(bp, "side_panel[1]", layout.models["side_panel[1]"], final, W) is None
    # beyond the pushing robot: its hand at the shelf's end, its base half a metre behind
    assert side[0, 3] > 0.582 + SLIDE_BACK + 0.5 + 0.29


def test_a_slid_panels_walls_end_short_of_every_other_part() -> None:
    """The walls a slid shelf waits between stand on the platform 1 mm clear of its faces and
    meet no other part at its blueprint pose (the base side panel, the second side panel
    across the shelves' far ends)."""
    from ikeabot.demo.capability import box_of
    from ikeabot.demo.carry_stage import WALL_CLEARANCE

    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), tuple(CREW))
    layout = plan_layout(bp, CREW)
    walls = [b for b in layout.platform if b[0].startswith("stand_shelf")]
    assert len(walls) == 6
    boxes = {bp.root: box_of(bp, bp.root)} | {
        p: (m.half_extents, m.centre) for p, m in layout.models.items()
    }
    for name, c, h in walls:
        assert c[2] - h[2] == pytest.approx(0.18)
        shelf = name[len("stand_") : name.index("_wall")]
        T = layout.parts[shelf]
        lo, hi = _box_bounds(T, *boxes[shelf])
        gap = min(abs(c[1] - h[1] - hi[1]), abs(lo[1] - (c[1] + h[1])))
        assert gap == pytest.approx(WALL_CLEARANCE, abs=1e-6)
        for part, (half, centre) in boxes.items():
            T = layout.root_pose @ (np.eye(4) if part == bp.root else bp.parts[part][1])
            lo, hi = _box_bounds(T, half, centre)
            apart = any(
                lo[k] >= c[k] + h[k] - 1e-9 or hi[k] <= c[k] - h[k] + 1e-9 for k in range(3)
            )
            assert apart, (part, name)


def _box_bounds(T, half, centre):
    pts = (
        np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * np.asarray(half)
        + np.asarray(centre)
    ) @ T[:3, :3].T + T[:3, 3]
    return pts.min(axis=0), pts.max(axis=0)


def test_the_cube_shelf_passes_its_cam_bolts_and_its_panels_slide() -> None:
    """Joined face up its second side would go on flat 0.57 m up; built on its back the
    height fits, the fasten skill's part checks pass its cam bolts, and its two panels going
    onto their dowel and cam bolt sideways, along their length, are slid on; the layout
    passes their cams' rings, 0.26 m up, driven level (the hand level, its wrist rolled)."""
    from ikeabot.demo.capability import box_of, check_part
    from ikeabot.demo.carry_stage import slide_direction
    from ikeabot.demo.cell import Fixture, cell_work_frame, root_pose_for
    from ikeabot.demo.orientation import choose_orientation

    bp = make_blueprint(load_kit(KITS / "cube_shelf" / "cube_shelf.yaml"), tuple(CREW))
    check_buildable(bp, [], cell_work_frame(bp))
    work = choose_orientation(bp, Fixture().platform_height).work
    half, centre = box_of(bp, bp.root)
    root_pose = root_pose_for(work, half, centre, Fixture().platform_height)
    for part in ("panel[0]", "panel[1]"):
        final = root_pose @ bp.parts[part][1]
        model = check_part(bp, part, work)
        assert slide_direction(bp, part, model, final, root_pose) is not None
    plan_layout(bp, CREW)


def test_a_base_part_joined_on_two_faces_is_refused_naming_them(tmp_path: Path) -> None:
    """Pegs into both faces of the board: no one face to lay up; exit 3 names two pegs and
    the faces they join."""
    path = _peg_board_on("+x", tmp_path)
    text = path.read_text(encoding="utf-8")
    first = "position: [0.0300, 0.0400, 0.0400], direction: [-1.0000, 0.0000, 0.0000]"
    assert first in text
    path.write_text(
        text.replace(
            first, "position: [0.0000, 0.0400, 0.0400], direction: [1.0000, 0.0000, 0.0000]"
        ),
        encoding="utf-8",
    )
    bp = make_blueprint(load_kit(path), tuple(CREW))
    with pytest.raises(BackendError) as err:
        plan_layout(bp, CREW)
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `board`" in text
    assert "on its -x face" in text and "on its +x face" in text and "`peg[" in text


def test_the_fence_holds_a_base_panel_on_edge_clear_of_its_parts() -> None:
    """The bookshelf built on its back: its side panel stands on a long edge; two walls on
    the platform hold it, 1 mm clear of its faces, below its lowest hole, the wall on the
    shelves' side cut where each shelf comes down to the platform (three cuts, four
    stretches); no wall meets a part at its blueprint pose, and the platform lies under the
    whole assembly."""
    from ikeabot.demo.capability import box_of
    from ikeabot.demo.cell import root_pose_for
    from ikeabot.demo.fence import (
        FENCE_CLEARANCE,
        FENCE_THICKNESS,
        assembly_box,
        fence,
        lying_platform,
    )
    from ikeabot.demo.orientation import choose_orientation

    bp = make_blueprint(load_kit(KITS / "bookshelf" / "bookshelf.yaml"), tuple(CREW))
    chosen = choose_orientation(bp, 0.18)
    half, centre = box_of(bp, bp.root)
    root_pose = root_pose_for(chosen.work, half, centre, 0.18)
    models = {p: part_model(bp, p) for p in bp.parts if p != bp.root}
    walls = fence(bp, root_pose, models, 0.18)
    base = [
        (root_pose @ np.array([x, y, z, 1.0]))[:3]
        for x in (0, 0.018)
        for y in (0, 0.28)
        for z in (0, 1)
    ]
    b_lo, b_hi = np.min(base, axis=0), np.max(base, axis=0)
    assert b_lo[2] == pytest.approx(0.18) and b_hi[2] == pytest.approx(0.46)  # on its edge
    outer = [w for w in walls if w[1][0] < b_lo[0]]
    inner = [w for w in walls if w[1][0] > b_hi[0]]
    assert len(outer) == 1 and len(inner) == 4
    for _, c, h in walls:
        near = b_lo[0] if c[0] < b_lo[0] else b_hi[0]
        assert abs(c[0] - near) - h[0] == pytest.approx(FENCE_CLEARANCE)
        assert 2 * h[0] == pytest.approx(FENCE_THICKNESS)
        assert c[2] - h[2] == pytest.approx(0.18)
        lowest_hole = min(
            (root_pose @ np.array([*hole.position, 1.0]))[2] for hole in bp.part_type(bp.root).holes
        )
        assert c[2] + h[2] < lowest_hole - 0.004
        for part, m in models.items():
            T = root_pose @ bp.parts[part][1]
            pts = (
                np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)])
                * np.asarray(m.half_extents)
                + m.centre
            ) @ T[:3, :3].T + T[:3, 3]
            lo, hi = pts.min(axis=0), pts.max(axis=0)
            apart = any(
                lo[k] >= c[k] + h[k] - 1e-9 or hi[k] <= c[k] - h[k] + 1e-9 for k in range(3)
            )
            assert apart, (part, c)
    _, c, h = lying_platform(bp, root_pose, models, 0.18)
    a_lo, a_hi = assembly_box(bp, root_pose, models)
    assert c[2] + h[2] == pytest.approx(0.18)
    assert c[0] - h[0] < a_lo[0] and c[0] + h[0] > a_hi[0]
    assert c[1] - h[1] < a_lo[1] and c[1] + h[1] > a_hi[1]


def test_an_assembly_too_tall_every_way_is_refused_naming_each_way(tmp_path: Path) -> None:
    """A bookshelf 0.78 m deep: joined face up the second side panel goes on flat 0.77 m up;
    on its back every part stands 0.78 m tall, held at its centre 0.57 m up; on an end 1.0 m
    tall. No way fits the 0.53 m level reach: exit 3 names the part and height joined face
    up, and a note for each other way."""
    src = KITS / "bookshelf"
    for name, old, new in (
        ("side_panel.xml", "0.009 0.14 0.5", "0.009 0.39 0.5"),
        ("shelf.xml", "0.282 0.14 0.009", "0.282 0.39 0.009"),
    ):
        text = (src / name).read_text(encoding="utf-8")
        assert text.count(old) == 2
        (tmp_path / name).write_text(text.replace(old, new), encoding="utf-8")
    text = (src / "bookshelf.yaml").read_text(encoding="utf-8")
    assert text.count("0.220,") == 5 and text.count("0.140,") == 2
    (tmp_path / "bookshelf.yaml").write_text(
        text.replace("0.220,", "0.720,").replace("0.140,", "0.390,"), encoding="utf-8"
    )
    bp = make_blueprint(load_kit(tmp_path / "bookshelf.yaml"), tuple(CREW))
    with pytest.raises(BackendError) as err:
        plan_layout(bp, CREW)
    text = err.value.render()
    assert err.value.exit_code == EXIT_CANNOT_BUILD and "part `side_panel[1]`" in text
    assert "0.77 m above the floor" in text
    assert text.count("= note: built on its +y face") == 1
    assert "`side_panel[1]` would be held 0.57 m up" in text
    assert text.count("= note:") == 4


def _feet(kit: str):
    from ikeabot.demo.cell import Fixture, landing_feet

    bp = make_blueprint(load_kit(KITS / kit / f"{kit}.yaml"), tuple(CREW))
    lay = plan_layout(bp, CREW)
    size = tuple(2 * h for h in lay.root_half)
    lo = lay.root_centre - np.asarray(lay.root_half)
    feet = landing_feet(bp, lay.models, lay.root_pose, lay.work, lo, size, lay.stand_off)
    return lay, feet, Fixture().platform_height


@pytest.mark.parametrize("kit", ["stool", "lack", "three_leg_stool"])
def test_the_flipped_assembly_lands_on_the_platform_end(kit: str) -> None:
    from ikeabot.demo.cell import check_landing

    lay, feet, height = _feet(kit)
    _, c, h = next(b for b in lay.platform if b[0] == "platform_end")
    assert c[2] + h[2] == pytest.approx(height)
    # every point it lands on is over the platform (its end and the part under the base
    # part are one level), clear of the far end and the sides
    assert np.all(feet[:, 0] >= c[0] - h[0] + 0.02)
    assert np.all(np.abs(feet[:, 1] - c[1]) <= h[1] - 0.02)
    assert np.allclose(feet[:, 2], feet[:, 2].min(), atol=0.005)
    check_landing(feet, lay.platform, height, lay.root)


def test_the_stools_lower_top_sizes_the_platform_end() -> None:
    from ikeabot.demo.cell import check_landing

    lay, feet, height = _feet("stool")
    # the lower legs land 0.651 m apart (the lower top's width), beyond the table top's
    # 0.551 m: a platform end sized from the table top alone would leave two on the floor
    assert float(np.ptp(feet[:, 0])) == pytest.approx(0.651, abs=0.003)
    name, c, h = next(b for b in lay.platform if b[0] == "platform_end")
    x_far = c[0] + h[0]
    short = -(0.05 + lay.stand_off + 0.551) - 0.05  # the table top's length alone
    cut = tuple(
        (n, ((x_far + short) / 2, c[1], c[2]), ((x_far - short) / 2, h[1], h[2]))
        if n == name
        else (n, cc, hh)
        for n, cc, hh in lay.platform
    )
    with pytest.raises(BackendError) as err:
        check_landing(feet, cut, height, lay.root)
    assert err.value.problem.exit_code == EXIT_CANNOT_BUILD
    assert "off the 0.18 m flip platform" in str(err.value.problem.message)
    assert "table_top" in str(err.value.problem.where)
