"""From a validated scenario config to the objects of a run: robot, scene, sensors, controller.

One schema (:class:`ScenarioConfig`), one builder and one :class:`Scenario` for every robot:
the paper's, read from its bundled description (``robot.type: paper``), or any URDF
(``robot.type: urdf``); both are a :class:`~servoqp.robot.RobotModel`, and the same
:class:`~servoqp.sim.simulator.Simulator` runs them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.config.schema import (
    HQPConfig,
    Law15Config,
    Law16Config,
    Method1Config,
    Paper15QPConfig,
    Paper16QPConfig,
    PaperRobotConfig,
    ScenarioConfig,
    SolidConfig,
    URDFRobotConfig,
)
from servoqp.config.stack import BuildEnvironment, TaskStackConfig
from servoqp.constraints import FieldOfView
from servoqp.controllers.base import Controller
from servoqp.controllers.hqp import hqp
from servoqp.controllers.law15 import MixedTaskController
from servoqp.controllers.law16 import RedundancyController
from servoqp.controllers.method1 import PanPlatformController
from servoqp.controllers.qp_law16 import paper16_qp
from servoqp.controllers.qp_paper import paper15_qp
from servoqp.controllers.stack import build_stack_controller
from servoqp.exceptions import ConfigError, RobotDescriptionError, ServoqpError, did_you_mean
from servoqp.robot import AddedFrame, PaperShape, RobotModel, ShapeFrames, Wheels, load_robot
from servoqp.robot.collision import CollisionGeometry, surface_points
from servoqp.robot.paper_shape import laser_references
from servoqp.sensors.camera import Camera, CameraIntrinsics, PointTarget
from servoqp.sensors.fiducial import MarkerCamera, MarkerDetector, MarkerRenderer, MarkerSpec
from servoqp.sensors.laser import Obstacle
from servoqp.sensors.mounted import MountedLaser
from servoqp.sensors.suite import CameraSensor, SensorSuite
from servoqp.sensors.visual import InteractionMode, InteractionModel
from servoqp.sim.scene import Scene
from servoqp.sim.simulator import Bounds, SimulationParameters, Simulator
from servoqp.tasks import ControlContext, TaskValue


@dataclass
class Scenario:
    """Everything a run needs, for any robot.

    Attributes:
        config: The validated configuration.
        source: The YAML file it came from, if any.
        robot: The robot (:class:`~servoqp.robot.RobotModel`).
        scene: Obstacles and, for the paper's camera, the target.
        sensors: The robot's sensors in the scene.
        controller: The law or the task stack.
        params: Period, duration, bounds.
        q0: The initial configuration.
        interaction: ``s*``, ``Z*``, the interaction matrix choice and ``C`` of the target,
            where the scene has one.
        base_dir: The directory the scenario's relative paths are resolved against.
        package_dirs: Where the viewer looks for ``package://`` meshes.
        shape: The robot read as the paper's shape (:class:`~servoqp.robot.PaperShape`: what
            the paper's closed forms need), or ``None`` if it is not of it.
        links: The robot's collision geometry against the scene's obstacles, checked at each
            step (``simulation.link_collisions``), or ``None``.
    """

    config: ScenarioConfig
    source: Path | None
    robot: Any
    scene: Scene
    sensors: SensorSuite
    controller: Controller
    params: SimulationParameters
    q0: FloatArray
    interaction: InteractionModel | None = None
    base_dir: Path = field(default_factory=Path.cwd)
    package_dirs: list[Path] = field(default_factory=list)
    shape: PaperShape | None = None
    links: CollisionGeometry | None = None

    @property
    def name(self) -> str:
        """The scenario's name."""
        return self.config.name

    @property
    def task_labels(self) -> list[str]:
        """One unique label per task of a task stack (none for a closed-form law)."""
        return list(getattr(self.controller, "labels", []))

    def simulator(self) -> Simulator:
        """A simulator of this scenario."""
        return Simulator(
            self.robot, self.sensors, self.controller, self.params, self.interaction,
            links=self.links,
        )  # fmt: skip


def resolve_path(path: str, base: Path) -> Path:
    """``path``, relative to ``base`` unless it is absolute."""
    candidate = Path(path)
    return candidate if candidate.is_absolute() else base / candidate


def marker_renderer(
    config: ScenarioConfig, camera: Camera, corners: FloatArray, scene: Scene
) -> MarkerRenderer:
    """The camera's image of the target's marker, as ``sensors.camera`` sets it.

    The marker, the obstacles in front as silhouettes, the blur and the grey-level noise (seeded
    by ``simulation.seed``): the renderer the detector sees (``features: detection``), the
    frames ``servoqp run --frames`` writes and the viewer's image pane shows.

    Raises:
        ConfigError: a renderer that cannot be built, named by its key path.
    """
    c = config.sensors.camera
    assert c is not None  # the paper's robot carries its camera
    marker = MarkerSpec(c.marker.dictionary, c.marker.id, c.marker.border)
    try:
        return MarkerRenderer(
            marker, camera, corners, list(zip(scene.obstacles, scene.obstacle_heights,
                                              strict=True)),
            bodies=[surface_points(body) for body in scene.bodies],
            blur_sigma_px=c.image_blur_px, noise_std=c.image_grey_noise,
            seed=config.simulation.seed,
        )  # fmt: skip
    except ServoqpError as exc:
        raise ConfigError(f"sensors.camera: {exc}") from None


def _marker_camera(
    config: ScenarioConfig, camera: Camera, corners: FloatArray, scene: Scene
) -> MarkerCamera | None:
    """The camera from pixels (``camera.features: detection``), or ``None`` (the projection)."""
    c = config.sensors.camera
    if c is None or c.features != "detection":
        return None
    try:
        renderer = marker_renderer(config, camera, corners, scene)
        return MarkerCamera(renderer, MarkerDetector(renderer.marker), c.max_jump_px)
    except ServoqpError as exc:  # a key path in its message, or the camera's section named
        message = str(exc)
        where = "" if message.startswith("sensors.camera") else "sensors.camera: "
        raise ConfigError(f"{where}{message}") from None


def _fault_parameters(config: ScenarioConfig, robot: Any) -> dict[str, Any]:
    """The simulation's rate limits (by input, ``inf`` where none) and hold time constant.

    Raises:
        ConfigError: naming a key that is no input of the robot.
    """
    sim = config.simulation
    limits = None
    if sim.rate_limits:
        names = list(robot.input_names)
        for name in sim.rate_limits:
            if name not in names:
                raise ConfigError(
                    f"simulation.rate_limits.{name}: no input of this robot has that name."
                    f"{did_you_mean(name, names)} Inputs: {', '.join(names)}."
                )
        limits = np.array([sim.rate_limits.get(n, math.inf) for n in names])
    return {
        "rate_limits": limits, "hold_time_constant": sim.hold_time_constant_s,
        "stall_window": sim.stall_window_s, "stall_motion": sim.stall_motion,
        "stall_error": sim.stall_error,
    }  # fmt: skip


def input_bounds(config: ScenarioConfig, robot: Any) -> FloatArray:
    """``bounds`` over the robot's inputs, in order (``inf`` where none is given).

    Raises:
        ConfigError: naming a key that is no input of the robot.
    """
    names = list(robot.input_names)
    limits = np.full(len(names), math.inf)
    for name, value in config.bounds.items():
        if name not in names:
            raise ConfigError(
                f"bounds.{name}: no input '{name}'.{did_you_mean(name, names)} The robot's "
                f"inputs: {', '.join(names)}."
            )
        limits[names.index(name)] = value
    return limits


def build_controller(
    config: ScenarioConfig,
    robot: RobotModel,
    interaction: InteractionModel | None,
    env: BuildEnvironment,
    shape: PaperShape | ServoqpError,
) -> Controller:
    """The controller of a scenario's ``controller``: a task stack, or a closed-form law.

    The closed-form laws (method 1, law (15), the variant (16) and their QP forms, ``hqp``)
    need a robot of the paper's shape (:class:`~servoqp.robot.PaperShape`) and a target.

    Raises:
        ConfigError: a law the robot or the scene cannot take, saying what is missing.

    ``shape`` is the robot read as the paper's shape, or why it is not of it
    (:func:`read_shape`).
    """
    c = config.controller
    if isinstance(c, TaskStackConfig):
        return build_stack_controller(c, env)
    if interaction is None:
        raise ConfigError(f"controller.law: {c.law} servos the camera on scene.target; give one.")
    try:
        if isinstance(shape, ServoqpError):
            raise shape
        if not isinstance(c, Method1Config):
            shape.require_q5(c.law)
    except ServoqpError as exc:
        raise ConfigError(f"controller.law: {c.law}: {exc}") from None
    if isinstance(c, Method1Config):
        return PanPlatformController(shape, interaction, c)
    if isinstance(c, Paper15QPConfig):  # law (15) as a QP (before law (15): a subclass)
        return paper15_qp(shape, interaction, c)
    if isinstance(c, Law15Config):
        return MixedTaskController(shape, interaction, c)
    if isinstance(c, HQPConfig):
        field_of_view = None
        if c.field_of_view_margin_px is not None:
            intrinsics = CameraIntrinsics(**_camera(config).intrinsics.model_dump())
            field_of_view = FieldOfView(
                intrinsics, c.field_of_view_margin_px, c.field_of_view_gain
            )
        try:
            collision = None if c.collision is None else c.collision.damper(env)
        except ConfigError as exc:
            raise ConfigError(f"controller.collision: {exc}") from None
        return hqp(shape, interaction, c, input_bounds(config, robot), field_of_view, collision)
    if isinstance(c, Paper16QPConfig):  # the variant (16) as QPs
        return paper16_qp(shape, interaction, c)
    if isinstance(c, Law16Config):
        return RedundancyController(shape, interaction, c)
    raise ConfigError(f"controller.law: unknown law {c!r}.")  # pragma: no cover (schema)


def _camera(config: ScenarioConfig) -> Any:
    camera = config.sensors.camera
    assert camera is not None  # a scene's target is seen by a camera (the schema)
    return camera


def build_scenario(
    config: ScenarioConfig,
    base_dir: Path | None = None,
    source: Path | None = None,
    robot: RobotModel | None = None,
) -> Scenario:
    """Build the objects of a run: the robot, its sensors in the scene, the controller.

    Args:
        config: A validated scenario.
        base_dir: Directory relative paths are resolved against (default: the current one).
        source: The YAML file, for error messages.
        robot: The robot already loaded from the same ``robot`` section (saves loading it
            again).

    Raises:
        ConfigError: a value the schema accepts but the scene cannot use, with the file and
            the key path.
        RobotDescriptionError: the URDF cannot be read.
    """
    where = str(source) if source is not None else "scenario"
    base = base_dir if base_dir is not None else Path.cwd()
    if robot is None:
        robot = _load_model(config, base, where)
    try:
        return _build(config, base, source, robot)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    except ServoqpError as exc:
        raise type(exc)(f"{where}: {exc}") from None


def _build(config: ScenarioConfig, base: Path, source: Path | None, robot: RobotModel) -> Scenario:
    """:func:`build_scenario` on a loaded robot (errors without the file's name)."""
    try:
        q0 = _initial_configuration(config, robot)
    except ServoqpError as exc:
        raise ConfigError(f"initial: {exc}") from None
    _check_within_limits(config, robot, q0)
    sim = config.simulation
    c = config.sensors.camera
    camera = c.on(robot) if c is not None else None
    height = 0.0 if camera is None else float(robot.frame_pose(q0, camera[0])[2, 3])
    scene = _scene(config, height, _scan_height(config, robot, q0), base)
    if c is not None and c.features == "detection" and scene.target is None:
        raise ConfigError(
            "sensors.camera.features: detection renders the marker of scene.target, and this "
            "scenario has none (a camera task's points are no marker): give scene.target, or "
            "use projection"
        )
    obstacles = list(scene.obstacles)
    interaction = None
    seen = None
    marker = None
    if camera is not None and scene.target is not None:
        pinhole = Camera(camera[1])
        mode = InteractionMode(_camera(config).interaction)
        try:
            interaction = scene.interaction_model(pinhole, mode)
        except ServoqpError as exc:
            raise ConfigError(f"scene.target: {exc}") from None
        seen = CameraSensor(
            robot, camera[0], pinhole, scene.target.points,
            image_noise_px=sim.image_noise_px, seed=sim.seed + 1, axes=camera[2],
        )  # fmt: skip
        marker = _marker_camera(config, pinhole, scene.target.points, scene)
    shape = read_shape(robot, camera)
    laser = _laser_on(config, robot, q0, shape)
    sensors = SensorSuite(
        robot, obstacles, above=scene.above, camera=seen, laser=laser,
        joint_noise_std=sim.joint_noise_std,
        noisy_coordinates=[robot.configuration_index(n) for n in robot.joint_names],
        seed=sim.seed, marker=marker, latency_steps=sim.latency_steps,
        **({} if c is None else c.suite_arguments(sim.dt)),
    )  # fmt: skip
    if seen is not None and scene.target is not None:
        _check_target_in_front(sensors, scene.target.points, q0)
    reference = None
    if laser is not None:
        distance_from = getattr(config.controller, "distance_from", None)
        reference = laser.references[laser.reference_name(distance_from)]
    env = BuildEnvironment(
        robot=robot, q0=q0, obstacles=obstacles, solids=scene.solids(), dt=sim.dt,
        laser=laser is not None, laser_frame=None if laser is None else laser.frame,
        laser_reference=(0.0, 0.0) if reference is None else tuple(reference.tolist()),
        camera=camera, interaction=interaction,
        intrinsics=None if camera is None else camera[1],
        target_points=None if scene.target is None else scene.target.points,
        desired_camera_pose=None if interaction is None else scene.desired_camera_pose(),
        target_camera=None if interaction is None else (camera[0], camera[2]),  # type: ignore[index]
        velocity_limits=input_bounds(config, robot),
    )  # fmt: skip
    controller = build_controller(config, robot, interaction, env, shape)
    if isinstance(controller, PanPlatformController) and controller.shape.q5(q0) != 0.0:
        raise ConfigError("initial.joints_deg.q5 must be 0 for method 1 (q5 is locked).")
    _check_tasks(controller, robot, obstacles, seen, laser, q0)
    params = SimulationParameters(
        dt=sim.dt, duration=sim.duration, saturation=sim.saturation,
        bounds=Bounds(input_bounds(config, robot)) if config.bounds else None,
        integrator=sim.integrator, stop_on_failure=sim.stop_on_failure,
        stop_on_collision=sim.stop_on_collision, **_fault_parameters(config, robot),
    )  # fmt: skip
    packages = []
    if isinstance(config.robot, URDFRobotConfig):
        packages = [resolve_path(p, base) for p in config.robot.package_dirs]
    packages += list(Path(robot.source).parents)
    return Scenario(
        config, source, robot, scene, sensors, controller, params, q0, interaction, base,
        packages, None if isinstance(shape, ServoqpError) else shape,
        _link_check(config, robot, scene, packages),
    )  # fmt: skip


def _link_check(
    config: ScenarioConfig, robot: RobotModel, scene: Scene, packages: list[Path]
) -> CollisionGeometry | None:
    """The links against the scene's obstacles, as ``simulation.link_collisions`` asks.

    Raises:
        ConfigError: ``link_collisions: true`` on a robot without collision geometry.
    """
    wanted = config.simulation.link_collisions
    solids = scene.solids()
    if wanted is False or not solids or (wanted is None and not scene.bodies):
        return None
    try:
        geometry = CollisionGeometry.from_robot(robot, packages)
    except RobotDescriptionError as exc:
        if wanted:
            raise ConfigError(
                f"simulation.link_collisions: {exc} Set it false, or give the URDF "
                "<collision> elements."
            ) from None
        return None
    return geometry.with_obstacles(solids, self_collision=False)


def _laser_on(
    config: ScenarioConfig,
    robot: RobotModel,
    q0: FloatArray,
    shape: PaperShape | ServoqpError,
) -> MountedLaser | None:
    """``sensors.laser`` on the robot, or ``None`` (``shape``: :func:`read_shape`).

    On a frame it names, measuring from its ``reference_point`` (``P``) and, under a law of the
    paper (on a robot of its shape), from ``M`` and ``O0`` too, as the law asks. Where it names
    none: the laser the robot's description names, its measurements in the description's base
    frame ``F_M``, from ``M`` (the base frame's origin) and ``O0`` (the joint-1 axis); their
    ``J_d`` the closed form of eq. (13).

    Raises:
        ConfigError: a frame the robot has not, one that is not level, or (under a law of the
            paper) one that is not on the base.
    """
    mounted = config.sensors.laser
    if mounted is None:
        return None
    scanner = mounted.scanner(config.simulation.seed)
    try:
        if mounted.frame is not None:
            point = mounted.reference_point or (0.0, 0.0)
            references = {"P": point}
            if not isinstance(config.controller, TaskStackConfig):  # a law of the paper
                law = str(config.controller.law)
                references.update(_base_points(robot, mounted.frame, shape, law))
            laser = MountedLaser(
                robot, mounted.frame, scanner, mounted.window, references=references,
                min_echoes=mounted.min_echoes,
            )  # fmt: skip
        else:
            named = robot.named_frames
            if "laser" not in named or "base" not in named:
                raise ConfigError(
                    "sensors.laser.frame: the robot's description names no laser on its base; "
                    "give it."
                )
            if isinstance(shape, ServoqpError):
                raise shape
            laser = MountedLaser(
                robot, named["base"], scanner, mounted.window,
                mount=shape.parameters.laser_mount, references=laser_references(shape),
                jacobians=False, min_echoes=mounted.min_echoes,
            )  # fmt: skip
        laser.check_upright(q0)
    except ConfigError:
        raise
    except ServoqpError as exc:
        raise ConfigError(f"sensors.laser: {exc}") from None
    return laser


def read_shape(
    robot: RobotModel, camera: tuple[str, CameraIntrinsics, str] | None
) -> PaperShape | ServoqpError:
    """The robot read as the paper's shape, with its camera (frame, axes); else why it is not.

    Read once per scenario: the laser, the controller and the figures share it.
    """
    try:
        return PaperShape(robot, ShapeFrames.of(robot, *(camera[0::2] if camera else ())))
    except ServoqpError as exc:
        return exc


def _base_points(
    robot: RobotModel, frame: str, shape: PaperShape | ServoqpError, law: str
) -> dict[str, tuple[float, float]]:
    """``M`` and ``O0`` in a laser frame on the base, for a law of the paper (by those names).

    Raises:
        ConfigError: a robot not of the paper's shape, or a laser not fixed to its base, or
            turned from its axes (the laws read the obstacle's direction in ``F_M``).
    """
    if isinstance(shape, ServoqpError):
        raise ConfigError(f"controller.law: {law}: {shape}") from None
    model = robot.model
    if model.frames[robot.frame_id(frame)].parentJoint != 1:
        raise ConfigError(
            f"sensors.laser.frame: '{frame}' moves with joint "
            f"'{model.names[model.frames[robot.frame_id(frame)].parentJoint]}'; the paper's laws "
            "measure d with a laser fixed to the base."
        )
    base = robot.frame_placement(robot.neutral(), shape.frames.base)
    laser = base.actInv(robot.frame_placement(robot.neutral(), frame))
    yaw = math.atan2(laser.rotation[1, 0], laser.rotation[0, 0])
    if abs(yaw) > 1e-9:
        raise ConfigError(
            f"sensors.laser.frame: '{frame}' is turned {math.degrees(yaw):.3g} deg from the "
            f"base's x axis; the paper's laws read the obstacle's direction in the base's axes "
            f"('{shape.frames.base}'): choose a frame aligned with them."
        )
    points = {"M": np.zeros(3), "O0": np.array([shape.parameters.Dx, 0.0, 0.0])}
    return {
        name: (float(p[0]), float(p[1]))
        for name, p in ((name, laser.actInv(point)) for name, point in points.items())
    }


def _check_tasks(
    controller: Controller,
    robot: RobotModel,
    obstacles: list[Obstacle],
    camera: CameraSensor | None,
    laser: MountedLaser | None,
    q0: FloatArray,
) -> None:
    """Evaluate a task stack's tasks at the start: every frame and joint name checked.

    Raises:
        ConfigError: a task that cannot be evaluated, or could do nothing from the start.
    """
    tasks = getattr(controller, "tasks", None)
    if tasks is None or not hasattr(controller, "distance_reference"):
        return
    context = ControlContext(
        robot,
        SensorSuite(robot, obstacles, camera=camera, laser=laser).measure(
            q0, 0.0, controller.distance_reference, all_obstacles=True
        ),
    )
    for index, task in enumerate(tasks):
        try:
            value = context.value_of(task)  # a task gated off (its during idle) is idle
            _check_value(value, robot.nu)
        except ServoqpError as exc:
            raise ConfigError(f"controller.tasks[{index}] ({task.type_name}): {exc}") from None
        except Exception as exc:  # a task of your own module: its error, named, at load
            if type(task).__module__.startswith("servoqp."):
                raise  # servoqp's own: an internal error, with its traceback
            raise ConfigError(
                f"controller.tasks[{index}] ({task.type_name}): its evaluate(context) raised "
                f"{type(exc).__name__}: {exc}"
            ) from None
        if value.reason:  # it could do nothing from the start: the run would mislead
            raise ConfigError(
                f"controller.tasks[{index}] ({task.type_name} '{task.name}'): at the initial "
                f"configuration {value.reason}; change initial or the task"
            )


def _check_target_in_front(sensors: SensorSuite, points: FloatArray, q0: FloatArray) -> None:
    """Refuse a target with a point behind the camera at the start: no visual task then.

    Raises:
        ConfigError: naming the point and its depth.
    """
    camera = sensors.camera
    assert camera is not None  # called with a camera
    depths = camera.camera.project(camera.pose(q0), points).depths
    behind = int(np.argmin(depths))
    if depths[behind] <= 0.0:
        raise ConfigError(
            f"scene.target: at the initial configuration its point {behind} "
            f"{np.round(points[behind], 4).tolist()} is behind the camera (depth "
            f"{depths[behind]:.3g} m): the visual task cannot be evaluated; turn the robot "
            "(initial.theta_deg, initial.joints_deg) or move the target"
        )


def _scene(config: ScenarioConfig, camera_height: float, scan_height: float, base: Path) -> Scene:
    """The obstacles and the target, if the scenario has one (at the camera's height).

    The plane obstacles as they are; each solid as a body, and its slice at ``scan_height`` (the
    laser's) among the plane ones where it crosses it.

    Raises:
        ConfigError: a mesh that cannot be read, by its key path.
    """
    every = list(enumerate(config.scene.obstacles))
    plane = [(i, o) for i, o in every if not isinstance(o, SolidConfig)]
    solid = [(i, o) for i, o in every if isinstance(o, SolidConfig)]
    bodies = []
    for key, o in solid:
        try:
            bodies.append(o.solid(f"scene.obstacles[{key}] ({o.type})", base))
        except ValueError as exc:
            raise ConfigError(f"scene.obstacles[{key}].file: {exc}.") from None
    slices = [
        (f"scene.obstacles[{key}]", cut)
        for (key, o), body in zip(solid, bodies, strict=True)
        if (cut := o.slice_of(body, scan_height)) is not None
    ]
    obstacles = [o.build() for _, o in plane] + [cut for _, cut in slices]
    heights = [o.height for _, o in plane] + [0.0] * len(slices)
    names = [f"scene.obstacles[{key}]" for key, _ in plane] + [name for name, _ in slices]
    laser = config.sensors.laser
    above = []
    if laser is not None and laser.band_m is not None:  # what the laser sees above its plane
        low, high = laser.band_m
        above = [
            cut
            for (_, o), body in zip(solid, bodies, strict=True)
            if (cut := o.band_of(body, low, high)) is not None
        ]
    t = config.scene.target
    if t is None:
        return Scene(obstacles=obstacles, obstacle_heights=heights, bodies=bodies,
                     obstacle_names=names, above=above)  # fmt: skip
    height = t.height if t.height is not None else camera_height
    facing = math.radians(t.facing_deg)
    target = PointTarget.square(np.array([t.center[0], t.center[1], height]), facing, t.side)
    return Scene(
        obstacles=obstacles, obstacle_heights=heights, target=target, target_facing=facing,
        desired_distance=t.desired_distance, bodies=bodies, obstacle_names=names, above=above,
    )  # fmt: skip


def _scan_height(config: ScenarioConfig, robot: RobotModel, q0: FloatArray) -> float:
    """The height of the laser's scan plane at ``q0``, m.

    0 without a laser, or where its frame is wrong (:func:`_laser_on` says what is).
    """
    laser = config.sensors.laser
    if laser is None:
        return 0.0
    frame = laser.frame if laser.frame is not None else robot.named_frames.get("laser")
    if frame is None or not robot.model.existFrame(frame):
        return 0.0
    return float(robot.frame_pose(q0, frame)[2, 3])


def _load_model(config: ScenarioConfig, base: Path, where: str) -> RobotModel:
    r = config.robot
    if isinstance(r, PaperRobotConfig):  # the bundled description, or a description of it
        try:
            return load_robot(
                urdf=None if r.urdf is None else resolve_path(r.urdf, base),
                planar_config=None
                if r.planar_config is None
                else resolve_path(r.planar_config, base),
            )
        except ServoqpError as exc:
            raise type(exc)(f"{where}: {exc}") from None
    wheels = None if r.wheels is None else Wheels(**r.wheels.model_dump())
    frames = [
        AddedFrame(
            f.name, f.parent,
            pin.SE3(pin.rpy.rpyToMatrix(*np.radians(f.rpy_deg)), np.array(f.position)),
        )
        for f in r.frames
    ]  # fmt: skip
    try:
        if r.example_robot_data is not None:
            return RobotModel.from_example_robot_data(
                r.example_robot_data,
                locked_joints=r.locked_joints,
                equal_limits=r.equal_limits,
                base=r.base,
                wheels=wheels,
                frames=frames,
                footprint=r.footprint,
            )
        assert r.urdf is not None  # the schema asks for one of the two
        return RobotModel.from_urdf(
            resolve_path(r.urdf, base),
            base=r.base or "fixed",
            locked_joints=r.locked_joints,
            srdf=resolve_path(r.srdf, base) if r.srdf is not None else None,
            equal_limits=r.equal_limits,
            wheels=wheels,
            frames=frames,
            footprint=r.footprint,
            package_dirs=[resolve_path(p, base) for p in r.package_dirs],
        )
    except ServoqpError as exc:
        raise type(exc)(f"{where}: robot: {exc}") from None


def _initial_configuration(config: ScenarioConfig, robot: RobotModel) -> FloatArray:
    initial = config.initial
    posture = initial.posture or robot.default_posture
    if posture not in robot.posture_names():
        known = ", ".join(robot.posture_names())
        raise ConfigError(f"posture: no posture '{posture}'; known: {known}.")
    q = robot.reference_configuration(posture)
    q = np.array(q, dtype=np.float64)
    for joint, value in initial.joints.items():
        q[robot.configuration_index(joint)] = value
    for joint, value in initial.joints_deg.items():
        q[robot.configuration_index(joint)] = math.radians(value)
    pose = (initial.x, initial.y, initial.theta_deg)
    if any(value is not None for value in pose):
        if robot.base not in ("planar", "unicycle"):
            raise ConfigError(
                f"x, y, theta_deg: only a planar or unicycle base has a pose; this robot's base "
                f"is {robot.base} (robot.base)."
            )
        x, y, theta_deg = (0.0 if value is None else value for value in pose)
        theta = math.radians(theta_deg)
        q[0:4] = x, y, math.cos(theta), math.sin(theta)
    return robot.prepare(q)


def _check_value(value: TaskValue, nu: int) -> None:
    """A task's value has the shapes of a task of ``nu`` inputs, and finite numbers.

    Raises:
        ConfigError: naming what is wrong (a task of your own module may return anything).
    """
    e, J = np.asarray(value.e), np.asarray(value.J)
    if e.ndim != 1 or J.shape != (len(e), nu):
        raise ConfigError(
            f"evaluate(context) gave e of shape {e.shape} and J of shape {J.shape}; a task of k "
            f"rows gives e (k,) and J (k, {nu}) over the robot's {nu} inputs."
        )
    rate = value.rate()
    if not (np.all(np.isfinite(e)) and np.all(np.isfinite(J)) and np.all(np.isfinite(rate))):
        raise ConfigError("evaluate(context) gave a NaN or an infinity in e, J or de/dt.")
    if len(rate) != len(e):
        raise ConfigError(f"evaluate(context) gave de/dt of {len(rate)} rows for {len(e)} errors.")


def _check_within_limits(config: ScenarioConfig, robot: RobotModel, q: FloatArray) -> None:
    """Refuse an initial configuration outside the URDF's position limits (every robot).

    The message names the key that set the joint (``joints`` in rad or m, ``joints_deg`` in
    degrees) and, for a value in ``joints`` that would be within the limits read as degrees,
    says so: ``joints: {q1: 90.0}`` is 90 rad, not 90 deg.

    Raises:
        ConfigError: the first joint outside its limits.
    """
    limits = robot.position_limits()
    positions = q[limits.configuration_indices]
    outside = np.flatnonzero((positions < limits.lower) | (positions > limits.upper))
    if not outside.size:
        return
    i = int(outside[0])
    name = limits.names[i] if limits.names else f"q[{limits.configuration_indices[i]}]"
    lower, upper, value = float(limits.lower[i]), float(limits.upper[i]), float(positions[i])
    initial = config.initial
    keys = {robot.configuration_index(key): key for key in initial.joints}
    keys_deg = {robot.configuration_index(key): key for key in initial.joints_deg}
    index = int(limits.configuration_indices[i])
    span = (
        f"[{lower:.4g}, {upper:.4g}] rad or m "
        f"([{math.degrees(lower):.4g}, {math.degrees(upper):.4g}] deg)"
    )
    if index in keys_deg:
        raise ConfigError(
            f"initial.joints_deg.{keys_deg[index]} = {math.degrees(value):.4g} deg "
            f"({value:.4g} rad) is outside the limits of joint '{name}', {span}."
        )
    key = f"initial.joints.{keys[index]}" if index in keys else f"initial: joint '{name}'"
    hint = ""
    if index in keys and lower <= math.radians(value) <= upper:
        hint = (
            f" initial.joints takes rad (or m); for {value:.4g} deg write "
            f"joints_deg: {{{keys[index]}: {value:.4g}}}."
        )
    raise ConfigError(
        f"{key} = {value:.4g} is outside the limits of joint '{name}', {span}.{hint}"
    )
