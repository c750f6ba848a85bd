"""The pybullet world: floor, platform, parts, robots, constraints, trace and frames.

A ``World`` owns its pybullet client (DIRECT unless ``gui``); nothing is global. Robots move
only through joint motor commands; parts move only through contact or through constraints
that a skill creates when a gripper really holds them (or a screw really engages).
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np
import pybullet as p

from ikeabot.kinematics.model import YoubotModel
from ikeabot.kit.model import Shape
from ikeabot.sim.bodies import box_shape, create_body, mass_properties
from ikeabot.transforms import inv, pose_to_pq, pq_to_pose, trans


class RobotLike(Protocol):
    """What the world needs of a robot (`ikeabot.sim.robot.SimRobot`, which builds on the
    world: the world does not import it)."""

    name: str
    body: int
    tool_body: int

    def apply(self) -> None: ...

    def retime(self, timestep: float) -> None: ...

    def base_pose(self) -> tuple[float, float, float]: ...


@dataclass(frozen=True)
class PartSpec:
    """A part: world pose of its part frame, its geometry, mass.

    ``shapes`` is the kit's geometry in the part frame (boxes, cylinders, spheres, meshes);
    without it the part is one box of ``half_extents``. ``center_in_part`` is the centre of
    mass in the part frame: by default the shapes' (for the box, its centre; by default the
    box spans [0, 2*half] as in the kit files, so the centre is ``half_extents``).
    """

    name: str
    kind: str
    pose: np.ndarray
    half_extents: tuple[float, float, float]
    mass: float
    center_in_part: tuple[float, float, float] | None = None
    color: tuple[float, float, float, float] = (0.93, 0.93, 0.9, 1.0)
    friction: float = 0.8
    shapes: tuple[Shape, ...] = ()

    @property
    def center(self) -> np.ndarray:
        if self.center_in_part is not None:
            return np.asarray(self.center_in_part, float)
        if self.shapes:
            return mass_properties(self.shapes).com
        return np.asarray(self.half_extents, float)

    def geometry(self) -> tuple[Shape, ...]:
        """The part's shapes (one box centred on ``center`` when none were given)."""
        return self.shapes or (box_shape(self.half_extents, self.center),)


@dataclass(frozen=True)
class TraceSample:
    """Poses at one instant: parts as 4x4 part-frame poses, robot bases as (x, y, yaw)."""

    t: float
    parts: dict[str, np.ndarray]
    bases: dict[str, tuple[float, float, float]]


@dataclass(frozen=True)
class Camera:
    target: tuple[float, float, float] = (0.0, 0.0, 0.2)
    distance: float = 3.2
    yaw: float = 35.0
    pitch: float = -40.0
    width: int = 320
    height: int = 240
    fov: float = 55.0


@dataclass
class _Part:
    spec: PartSpec
    body: int
    center_in_part: np.ndarray
    #: The part frame in the COM frame (``trans(*(-center_in_part))``), made once.
    frame_in_com: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self.frame_in_com = trans(*(-self.center_in_part))


@dataclass
class Attachment:
    """A constraint the skills created, with what it means (grasp, screw, hinge, dock...)."""

    cid: int
    kind: str
    parent: str
    child: str
    #: Fixed constraints: the pivot (the child's COM when made) in the parent's COM frame.
    pivot: np.ndarray | None = None
    #: The constrained bodies (-1: the world), woken when the constraint changes.
    parent_body: int = -1
    child_body: int = -1
    #: The most force (N) it exerts. pybullet turns it into an impulse per physics step
    #: when it is set, so the world sets it again when its step changes (`World._choose_step`).
    max_force: float | None = None


@dataclass(frozen=True)
class Stepping:
    """How the world advances: physics timestep, physics substeps per control period (one
    ``step()``, when the robots get new motor commands and the skills tick), and the
    constraint solver's iterations per physics step."""

    timestep: float
    substeps: int
    solver_iterations: int
    #: Let bodies at rest sleep (Bullet's deactivation): a sleeping island costs no solver
    #: work; contact with a moving body, a motor command or a constraint change wakes it.
    sleep: bool = False
    #: Substeps per control period (a finer physics step, the same control period) while a
    #: press fit seats (an attachment of a kind in `FINE_KINDS`); 0: never finer.
    fine_substeps: int = 0
    #: Attachment kinds that take the fine step while one exists (`FINE_KINDS`).
    fine_kinds: frozenset[str] = frozenset({"fit"})

    @property
    def control_period(self) -> float:
        return self.timestep * self.substeps


#: The stepping before bench/bench_sim.py measured it (240 Hz physics, 60 Hz control, 80
#: solver iterations); kept so the bench can run it beside the default in one run.
BASELINE_STEPPING = Stepping(1.0 / 240.0, 4, 80)
#: The default: 240 Hz physics, 4 substeps (60 Hz control), 80 solver iterations, sleeping
#: bodies. See docs/faults.md ("Speed of the simulation") for the measurements.
DEFAULT_STEPPING = Stepping(1.0 / 240.0, 4, 80, sleep=True)
#: Attachments that need the fine step while they exist: a press fit's slip model
#: (`ikeabot/sim/skills/press.py`, `ikeabot/sim/joins.py`) reads the fit constraint's force
#: every substep against the fit's holding force (at 120 Hz a bookend's upright stopped
#: 3.2 mm short of seated at the end of its push, measured; at 240 Hz it seats); a flip's
#: hinge (`ikeabot/sim/skills/flip.py`) turns a whole assembly held by two robots (at
#: 120 Hz the three_leg_stool's turn lagged 2-5 deg and the stool tipped over as it was set
#: down, measured; at 240 Hz it stands).
FINE_KINDS = frozenset({"fit", "hinge"})
#: 120 Hz physics x2 (the same 60 Hz control), 240 Hz while a press fit seats or a flip
#: turns (`FINE_KINDS`); the robots' motor gains follow the step (`motor_gains`). See
#: docs/faults.md ("Speed") for what builds with it and how fast.
FAST_STEPPING = Stepping(1.0 / 120.0, 2, 80, sleep=True, fine_substeps=4, fine_kinds=FINE_KINDS)
#: What `run_demo` (`ikeabot demo`, `ikeabot trials`) steps with unless told otherwise:
#: `DEFAULT_STEPPING`. `FAST_STEPPING` built every regression kit on its own branch, but
#: merged with the flip platform sized from the landing (session 8) carried_top fails with
#: it (place(upper_leg[3]): "screw tip 3.0 mm off the hole", three times, then a verdict)
#: while it builds at 240 Hz (docs/faults.md, "Speed"); `DemoOptions(stepping=FAST_STEPPING)`
#: and `bench/bench_sim.py --fast` use it.
DEMO_STEPPING = DEFAULT_STEPPING


@dataclass
class World:
    """One pybullet simulation. Use as a context manager or call ``close()``."""

    gui: bool = False
    timestep: float = DEFAULT_STEPPING.timestep
    substeps: int = DEFAULT_STEPPING.substeps
    solver_iterations: int = DEFAULT_STEPPING.solver_iterations
    sleep: bool = DEFAULT_STEPPING.sleep
    fine_substeps: int = DEFAULT_STEPPING.fine_substeps
    fine_kinds: frozenset[str] = DEFAULT_STEPPING.fine_kinds
    trace_hz: float = 20.0
    frame_period: float | None = None
    camera: Camera = field(default_factory=Camera)
    client: int = field(init=False, default=-1)
    time: float = field(init=False, default=0.0)
    trace: list[TraceSample] = field(init=False, default_factory=list)
    frames: list[np.ndarray] = field(init=False, default_factory=list)
    parts: dict[str, _Part] = field(init=False, default_factory=dict)
    robots: dict[str, RobotLike] = field(init=False, default_factory=dict)
    attachments: dict[int, Attachment] = field(init=False, default_factory=dict)
    statics: dict[str, int] = field(init=False, default_factory=dict)
    #: Screws engaged in holes, by part name (state owned by the Screw skill's thread model).
    threads: dict[str, object] = field(init=False, default_factory=dict)
    #: Robot-robot contacts seen at trace times: (time, robot, robot).
    robot_contacts: list[tuple[float, str, str]] = field(init=False, default_factory=list)
    #: Called before every physics substep with its length; a hook returning False is dropped
    #: (a screw turning in its thread moves in small steps this way).
    substep_hooks: list = field(init=False, default_factory=list)
    #: The fault injector acting on this world (ikeabot/faults/), None without faults.
    faults: object | None = field(init=False, default=None)
    kinematics: YoubotModel = field(init=False)
    _tmpdir: tempfile.TemporaryDirectory | None = field(init=False, default=None)
    _next_trace: float = field(init=False, default=0.0)
    _next_frame: float = field(init=False, default=0.0)
    #: Substeps run at the coarse and at the fine step (the time is their sum of steps,
    #: counted, not accumulated, as before the fine step existed).
    _steps: int = field(init=False, default=0)
    _fine_steps: int = field(init=False, default=0)
    #: The control period and the coarse substeps (``timestep``/``substeps`` are the
    #: current ones: finer while a press fit seats).
    _period: float = field(init=False, default=0.0)
    _coarse_substeps: int = field(init=False, default=0)
    _coarse_dt: float = field(init=False, default=0.0)
    #: Physics substeps run, coarse and fine (bench/ reports them).
    substep_counts: dict[str, int] = field(init=False, default_factory=dict)
    #: Physics steps taken so far: what was read from pybullet at one count holds until the
    #: next (`SimRobot` reads its joints once per step).
    physics_steps: int = field(init=False, default=0)

    def __post_init__(self) -> None:
        self._period = self.timestep * self.substeps
        self._coarse_substeps = self.substeps
        self._coarse_dt = self.timestep
        self.substep_counts = {"coarse": 0, "fine": 0}
        self.client = p.connect(p.GUI if self.gui else p.DIRECT)
        p.setGravity(0, 0, -9.81, physicsClientId=self.client)
        p.setTimeStep(self.timestep, physicsClientId=self.client)
        p.setPhysicsEngineParameter(
            numSolverIterations=self.solver_iterations, physicsClientId=self.client
        )
        self.kinematics = YoubotModel.build()
        self._tmpdir = tempfile.TemporaryDirectory(prefix="ikeabot_")
        self._urdf_path = Path(self._tmpdir.name) / "youbot.urdf"
        self._urdf_path.write_text(self.kinematics.urdf)

    # -- lifetime -------------------------------------------------------------------------
    def close(self) -> None:
        if self.client >= 0:
            p.disconnect(physicsClientId=self.client)
            self.client = -1
        if self._tmpdir is not None:
            self._tmpdir.cleanup()
            self._tmpdir = None

    def __enter__(self) -> World:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @classmethod
    def with_stepping(cls, stepping: Stepping, **kw) -> World:
        """A world advancing as ``stepping`` says (other fields as keywords)."""
        return cls(
            timestep=stepping.timestep,
            substeps=stepping.substeps,
            solver_iterations=stepping.solver_iterations,
            sleep=stepping.sleep,
            fine_substeps=stepping.fine_substeps,
            fine_kinds=stepping.fine_kinds,
            **kw,
        )

    @property
    def dt(self) -> float:
        """Control period: one ``step()`` (the same whether the physics step is fine)."""
        return self._period

    # -- building -------------------------------------------------------------------------
    def add_floor(self, friction: float = 0.8) -> int:
        cs = p.createCollisionShape(p.GEOM_PLANE, physicsClientId=self.client)
        vs = p.createVisualShape(
            p.GEOM_BOX,
            halfExtents=[5, 5, 0.001],
            rgbaColor=[0.55, 0.6, 0.65, 1],
            physicsClientId=self.client,
        )
        body = p.createMultiBody(0, cs, vs, [0, 0, 0], physicsClientId=self.client)
        p.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=self.client)
        self.statics["floor"] = body
        return body

    def add_static_box(
        self,
        name: str,
        center: tuple[float, float, float],
        half_extents: tuple[float, float, float],
        color: tuple[float, float, float, float] = (0.45, 0.3, 0.2, 1.0),
    ) -> int:
        """A fixed box (e.g. the platform the paper flips the table on)."""
        cs = p.createCollisionShape(
            p.GEOM_BOX, halfExtents=half_extents, physicsClientId=self.client
        )
        vs = p.createVisualShape(
            p.GEOM_BOX, halfExtents=half_extents, rgbaColor=color, physicsClientId=self.client
        )
        body = p.createMultiBody(0, cs, vs, center, physicsClientId=self.client)
        p.changeDynamics(body, -1, lateralFriction=0.8, physicsClientId=self.client)
        self.statics[name] = body
        return body

    def add_parts(self, parts: Mapping[str, PartSpec | tuple]) -> None:
        """Add parts from ``{name: PartSpec}`` or ``{name: (kind, pose4x4, half_extents, mass)}``."""
        for name, v in parts.items():
            spec = (
                v
                if isinstance(v, PartSpec)
                else PartSpec(name, v[0], np.asarray(v[1], float), tuple(v[2]), float(v[3]))
            )
            self.add_part(spec)

    def add_part(self, spec: PartSpec) -> int:
        """A dynamic part built from its geometry (`ikeabot.sim.bodies`)."""
        center = spec.center
        Tc = np.asarray(spec.pose, float) @ trans(*center)
        assert self._tmpdir is not None
        scratch = Path(self._tmpdir.name) / "parts" / spec.name.replace("/", "_")
        body = create_body(
            self.client, spec.geometry(), spec.mass, Tc, spec.color, scratch, com=center
        )
        p.changeDynamics(
            body,
            -1,
            lateralFriction=spec.friction,
            spinningFriction=0.001,
            rollingFriction=0.0,
            physicsClientId=self.client,
        )
        self.allow_sleep(body)
        self.parts[spec.name] = _Part(spec, body, center)
        for r in self.robots.values():
            p.setCollisionFilterPair(body, r.tool_body, -1, -1, 0, physicsClientId=self.client)
        return body

    def load_robot_body(self) -> int:
        """A youBot body (URDF) at the origin; `ikeabot.sim.robot.add_robot` drives it."""
        body = p.loadURDF(
            str(self._urdf_path),
            [0, 0, 0],
            useFixedBase=True,
            flags=p.URDF_USE_INERTIA_FROM_FILE,
            physicsClientId=self.client,
        )
        self.allow_sleep(body)
        return body

    # -- sleeping -------------------------------------------------------------------------
    def allow_sleep(self, body: int) -> None:
        """Let ``body`` sleep when at rest (if this world's stepping lets bodies sleep)."""
        if self.sleep:
            p.changeDynamics(
                body,
                -1,
                activationState=p.ACTIVATION_STATE_ENABLE_SLEEPING,
                physicsClientId=self.client,
            )

    def wake(self, *bodies: int) -> None:
        """Wake sleeping bodies (their island) before something moves them: a new motor
        target, a constraint made, moved or removed, a velocity set from outside."""
        if self.sleep:
            for b in bodies:
                if b >= 0:
                    p.changeDynamics(
                        b,
                        -1,
                        activationState=p.ACTIVATION_STATE_WAKE_UP,
                        physicsClientId=self.client,
                    )

    def register_robot(self, robot: RobotLike) -> None:
        self.robots[robot.name] = robot

    # -- queries --------------------------------------------------------------------------
    def part_body(self, name: str) -> int:
        return self.parts[name].body

    def part_name(self, body: int) -> str | None:
        for n, pt in self.parts.items():
            if pt.body == body:
                return n
        return None

    def body_com_pose(self, body: int) -> np.ndarray:
        pos, quat = p.getBasePositionAndOrientation(body, physicsClientId=self.client)
        return pq_to_pose(pos, quat)

    def part_pose(self, name: str) -> np.ndarray:
        """World pose (4x4) of a part's own frame (not its centre of mass)."""
        pt = self.parts[name]
        return self.body_com_pose(pt.body) @ pt.frame_in_com

    def part_velocity(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        v, w = p.getBaseVelocity(self.parts[name].body, physicsClientId=self.client)
        return np.asarray(v), np.asarray(w)

    def robot(self, name: str) -> RobotLike:
        return self.robots[name]

    # -- constraints ----------------------------------------------------------------------
    def create_fixed(
        self,
        kind: str,
        parent: tuple[int, int],
        child: tuple[int, int],
        T_parent_child: np.ndarray,
        max_force: float = 500.0,
        parent_name: str = "",
        child_name: str = "",
    ) -> int:
        """Fixed constraint holding ``child``'s COM frame at ``T_parent_child`` in the parent's
        COM frame (pybullet constraint frames are inertial frames; ours coincide with links).
        The relative pose can be changed later with ``move_fixed`` (a screw's thread).

        The pivot is the child's COM, with the parent's axes: pybullet's fixed constraint
        corrects position errors at its pivot only, so a pivot far from the child (at the
        parent's COM, say) lets a loaded child creep millimetres a second about it."""
        pivot = np.asarray(T_parent_child, float)[:3, 3].copy()
        cid = p.createConstraint(
            parent[0],
            parent[1],
            child[0],
            child[1],
            p.JOINT_FIXED,
            [0, 0, 0],
            parentFramePosition=list(pivot),
            childFramePosition=[0, 0, 0],
            parentFrameOrientation=[0, 0, 0, 1],
            childFrameOrientation=[0, 0, 0, 1],
            physicsClientId=self.client,
        )
        self.attachments[cid] = Attachment(
            cid, kind, parent_name, child_name, pivot, parent[0], child[0], max_force
        )
        self.move_fixed(cid, T_parent_child, max_force)
        return cid

    def move_fixed(
        self, cid: int, T_parent_child: np.ndarray, max_force: float | None = None
    ) -> None:
        att = self.attachments[cid]
        self.wake(att.parent_body, att.child_body)
        pos, quat = pose_to_pq(inv(T_parent_child) @ trans(*att.pivot))
        kw = {}
        if max_force is not None:
            kw["maxForce"] = att.max_force = max_force
        p.changeConstraint(
            cid,
            jointChildPivot=pos,
            jointChildFrameOrientation=quat,
            physicsClientId=self.client,
            **kw,
        )

    def create_point(
        self,
        kind: str,
        body: int,
        point_in_com: np.ndarray,
        world_point: np.ndarray,
        max_force: float = 500.0,
        name: str = "",
    ) -> int:
        """Point-to-point constraint pinning a body point to a world point (hinge pins)."""
        cid = p.createConstraint(
            body,
            -1,
            -1,
            -1,
            p.JOINT_POINT2POINT,
            [0, 0, 0],
            parentFramePosition=list(point_in_com),
            childFramePosition=list(world_point),
            physicsClientId=self.client,
        )
        p.changeConstraint(cid, maxForce=max_force, physicsClientId=self.client)
        self.attachments[cid] = Attachment(cid, kind, name, "world", None, body, -1, max_force)
        self.wake(body)
        return cid

    def remove(self, cid: int) -> None:
        att = self.attachments.pop(cid, None)
        if att is not None:
            self.wake(att.parent_body, att.child_body)
        p.removeConstraint(cid, physicsClientId=self.client)

    def set_collision(
        self, body_a: int, body_b: int, enable: bool, link_a: int = -1, link_b: int = -1
    ) -> None:
        p.setCollisionFilterPair(
            body_a, body_b, link_a, link_b, int(enable), physicsClientId=self.client
        )

    def contacts(self, body_a: int, body_b: int, link_a: int | None = None) -> list:
        kw = {} if link_a is None else {"linkIndexA": link_a}
        return list(
            p.getContactPoints(bodyA=body_a, bodyB=body_b, physicsClientId=self.client, **kw)
        )

    # -- stepping -------------------------------------------------------------------------
    def needs_fine_steps(self) -> bool:
        """Whether this period needs the fine physics step (a press fit is seating)."""
        kinds = self.fine_kinds
        return any(a.kind in kinds for a in self.attachments.values())

    def _choose_step(self) -> None:
        """The fine or the coarse physics step for this control period; on a change the
        robots' motor gains follow (`SimRobot.retime`), so they track the same, and every
        constraint's force limit is set again: pybullet stores it as an impulse per step
        (force x the step when it was set), so a 15 N press fit made at 1/120 s would
        push with 30 N at 1/240 s, and a 300 N grasp made at 1/240 s hold with 150 N at
        1/120 s."""
        fine = self.fine_substeps > 0 and self.needs_fine_steps()
        sub = self.fine_substeps if fine else self._coarse_substeps
        if sub == self.substeps:
            return
        self.substeps = sub
        self.timestep = self._period / sub
        p.setTimeStep(self.timestep, physicsClientId=self.client)
        for att in self.attachments.values():
            if att.max_force is not None:
                p.changeConstraint(att.cid, maxForce=att.max_force, physicsClientId=self.client)
        for r in self.robots.values():
            r.retime(self.timestep)

    def step(self, n: int = 1) -> None:
        """Advance ``n`` control periods: robots send motor commands, physics runs."""
        for _ in range(n):
            if self.fine_substeps:
                self._choose_step()
            for r in self.robots.values():
                r.apply()
            for _ in range(self.substeps):
                if self.substep_hooks:
                    self.substep_hooks = [f for f in self.substep_hooks if f(self.timestep)]
                p.stepSimulation(physicsClientId=self.client)
                self.physics_steps += 1
            if self.substeps == self._coarse_substeps:
                self._steps += self.substeps
                self.substep_counts["coarse"] += self.substeps
            else:
                self._fine_steps += self.substeps
                self.substep_counts["fine"] += self.substeps
            self.time = self._steps * self._coarse_dt
            if self._fine_steps:
                self.time += self._fine_steps * (self._period / self.fine_substeps)
            if self.time + 1e-9 >= self._next_trace:
                self.record()
                self._next_trace += 1.0 / self.trace_hz
            if self.frame_period is not None and self.time + 1e-9 >= self._next_frame:
                self.frames.append(self.capture_frame())
                self._next_frame += self.frame_period

    def record(self) -> TraceSample:
        names = list(self.robots)
        for i, a in enumerate(names):
            for b in names[i + 1 :]:
                if p.getContactPoints(
                    self.robots[a].body, self.robots[b].body, physicsClientId=self.client
                ):
                    self.robot_contacts.append((self.time, a, b))
        s = TraceSample(
            self.time,
            {n: self.part_pose(n) for n in self.parts},
            {n: r.base_pose() for n, r in self.robots.items()},
        )  # type: ignore[attr-defined]
        self.trace.append(s)
        return s

    def capture_frame(self, camera: Camera | None = None) -> np.ndarray:
        """An RGB frame (H x W x 3 uint8) from the TinyRenderer (no GPU, no display)."""
        c = camera or self.camera
        view = p.computeViewMatrixFromYawPitchRoll(
            c.target, c.distance, c.yaw, c.pitch, 0, 2, physicsClientId=self.client
        )
        proj = p.computeProjectionMatrixFOV(
            c.fov, c.width / c.height, 0.05, 20.0, physicsClientId=self.client
        )
        img = p.getCameraImage(
            c.width, c.height, view, proj, renderer=p.ER_TINY_RENDERER, physicsClientId=self.client
        )
        rgba = np.reshape(np.asarray(img[2], dtype=np.uint8), (c.height, c.width, 4))
        return rgba[:, :, :3].copy()
