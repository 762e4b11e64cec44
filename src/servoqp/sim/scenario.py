"""From a validated scenario config to the objects of a run: robot, scene, sensors, controller.

One schema (:class:`ScenarioConfig`) and one :class:`Scenario` for every robot: the paper's
(``robot.type: paper``) or any URDF (``robot.type: urdf``). Both give the same pieces to the
same :class:`~servoqp.sim.simulator.Simulator`.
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
    CircleConfig,
    HQPConfig,
    Law15Config,
    Law16Config,
    Method1Config,
    ObstacleConfig,
    Paper15QPConfig,
    Paper16QPConfig,
    PaperRobotConfig,
    ScenarioConfig,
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
from servoqp.exceptions import ConfigError, ServoqpError, did_you_mean
from servoqp.robot import AddedFrame, MobileManipulator, RobotModel, Wheels, load_robot
from servoqp.sensors.camera import Camera, CameraIntrinsics, PointTarget
from servoqp.sensors.fiducial import MarkerCamera, MarkerDetector, MarkerRenderer, MarkerSpec
from servoqp.sensors.laser import Circle, ConvexPolygon, LaserScanner, Obstacle
from servoqp.sensors.mounted import MountedLaser
from servoqp.sensors.visual import InteractionMode, InteractionModel
from servoqp.sim.scene import Scene
from servoqp.sim.simulator import (
    Bounds,
    CameraSensor,
    SensorSuite,
    SimulationParameters,
    Simulator,
)
from servoqp.tasks import ControlContext, TaskValue


@dataclass
class Scenario:
    """Everything a run needs, for any robot.

    Attributes:
        config: The validated configuration.
        source: The YAML file it came from, if any.
        robot: The robot (:class:`~servoqp.robot.MobileManipulator` for the paper's,
            :class:`~servoqp.robot.RobotModel` for any URDF).
        scene: Obstacles and, for the paper's camera, the target.
        sensors: The robot's sensors in the scene.
        controller: The law or the task stack.
        params: Period, duration, bounds.
        q0: The initial configuration.
        interaction: ``s*``, ``Z*``, the interaction matrix choice and ``C`` of the target,
            where the scene has one.
        base_dir: The directory the scenario's relative paths are resolved against.
        package_dirs: Where the viewer looks for ``package://`` meshes.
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
        return Simulator(self.robot, self.sensors, self.controller, self.params, self.interaction)


def resolve_path(path: str, base: Path) -> Path:
    """``path``, relative to ``base`` unless it is absolute."""
    candidate = Path(path)
    return candidate if candidate.is_absolute() else base / candidate


def _obstacles(configs: list[ObstacleConfig]) -> list[Obstacle]:
    return [
        Circle(np.array(o.center), o.radius)
        if isinstance(o, CircleConfig)
        else ConvexPolygon(np.array(o.vertices))
        for o in configs
    ]


def _scanner(c: Any, seed: int) -> LaserScanner:
    """The scanner of a ``laser`` section."""
    return LaserScanner(
        fov=math.radians(c.fov_deg), resolution=math.radians(c.resolution_deg),
        max_range=c.max_range, min_range=c.min_range, noise_std=c.noise_std, seed=seed,
        dropout=c.dropout, spurious=c.spurious,
    )  # fmt: skip


def _camera_faults(config: ScenarioConfig) -> dict[str, Any]:
    """The sensor suite's faults and filter.

    The camera's lost frames, the simulation's latency, the features' low-pass.
    """
    camera = config.sensors.camera
    return {
        "camera_dropout": camera.dropout if camera is not None else 0.0,
        "lose_points_outside": camera.lose_points_outside if camera is not None else False,
        "latency_steps": config.simulation.latency_steps,
        "feature_filter_hz": camera.feature_filter_hz if camera is not None else None,
    }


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


def frame_period(config: ScenarioConfig, default_hz: float | None = None) -> int:
    """Control steps between two camera frames, at ``camera.frame_rate_hz``.

    Without one: at ``default_hz``, or every step.
    """
    c = config.sensors.camera
    rate = c.frame_rate_hz if c is not None and c.frame_rate_hz is not None else default_hz
    if rate is None:
        return 1
    return max(1, round(1.0 / (rate * config.simulation.dt)))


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
    robot: MobileManipulator,
    interaction: InteractionModel,
    scene: Scene | None = None,
    q0: FloatArray | None = None,
) -> Controller:
    """The controller of a paper scenario's ``controller`` (``scene`` and ``q0`` for ``qp``)."""
    c = config.controller
    if isinstance(c, TaskStackConfig):
        if scene is None or q0 is None or scene.target is None:
            raise ConfigError("controller: law qp needs the scene and the initial state.")
        intrinsics = CameraIntrinsics(**_camera(config).intrinsics.model_dump())
        env = BuildEnvironment(
            robot=robot,
            q0=q0,
            obstacles=list(scene.obstacles),
            interaction=interaction,
            intrinsics=intrinsics,
            target_points=scene.target.points,
            desired_camera_pose=scene.desired_camera_pose(),
            velocity_limits=input_bounds(config, robot),
            dt=config.simulation.dt,
            laser=True,
            laser_frame=robot.config.base_frame,  # the obstacles' points are in F_M
            laser_reference=(robot.parameters.Dx, 0.0),  # O0
            target_camera=(robot.config.camera_frame, "paper"),
        )
        return build_stack_controller(c, env)
    if isinstance(c, Method1Config):
        return PanPlatformController(robot, interaction, c)
    if isinstance(c, Paper15QPConfig):  # law (15) as a QP (before law (15): a subclass)
        return paper15_qp(robot, interaction, c)
    if isinstance(c, Law15Config):
        return MixedTaskController(robot, interaction, c)
    if isinstance(c, HQPConfig):
        field_of_view = None
        if c.field_of_view_margin_px is not None:
            intrinsics = CameraIntrinsics(**_camera(config).intrinsics.model_dump())
            field_of_view = FieldOfView(
                intrinsics, c.field_of_view_margin_px, c.field_of_view_gain
            )
        return hqp(robot, interaction, c, input_bounds(config, robot), field_of_view)
    if isinstance(c, Paper16QPConfig):  # the variant (16) as QPs
        return paper16_qp(robot, interaction, c)
    if isinstance(c, Law16Config):
        return RedundancyController(robot, interaction, c)
    raise ConfigError(f"controller.law: unknown law {c!r}.")  # pragma: no cover (schema)


def _camera(config: ScenarioConfig) -> Any:
    camera = config.sensors.camera
    assert camera is not None  # the schema gives the paper's robot its camera
    return camera


def build_scenario(
    config: ScenarioConfig,
    base_dir: Path | None = None,
    source: Path | None = None,
    robot: MobileManipulator | None = None,
) -> Scenario:
    """Build the objects of a run, of the paper's robot or of any robot.

    Args:
        config: A validated scenario.
        base_dir: Directory relative paths are resolved against (default: the current one).
        source: The YAML file, for error messages.
        robot: The paper's robot already loaded from the same description (saves loading it
            again).

    Raises:
        ConfigError: a value the schema accepts but the scene cannot use, with the file and
            the key path.
        RobotDescriptionError: the URDF cannot be read.
    """
    where = str(source) if source is not None else "scenario"
    base = base_dir if base_dir is not None else Path.cwd()
    if isinstance(config.robot, URDFRobotConfig):
        camera = config.sensors.camera
        if camera is not None and camera.features == "detection":
            raise ConfigError(
                f"{where}: sensors.camera.features: detection renders the paper robot's target "
                "square as a marker; on any robot, use projection."
            )
        return _robot_scenario(config, base, source, where)
    return _paper_scenario(config, base, source, where, robot)


def _paper_scenario(
    config: ScenarioConfig,
    base: Path,
    source: Path | None,
    where: str,
    robot: MobileManipulator | None,
) -> Scenario:
    """The paper's robot, its camera on the target, its laser on the base."""
    try:
        if robot is None:
            r = config.robot
            assert isinstance(r, PaperRobotConfig)
            robot = load_robot(
                urdf=None if r.urdf is None else resolve_path(r.urdf, base),
                planar_config=None
                if r.planar_config is None
                else resolve_path(r.planar_config, base),
            )
        camera = Camera(CameraIntrinsics(**_camera(config).intrinsics.model_dump()))
        scene = _scene(config, robot.parameters.camera_height)
        obstacles = list(scene.obstacles)
        target = scene.target
        assert target is not None  # the schema asks the paper's robot for one
        interaction = scene.interaction_model(camera, InteractionMode(_camera(config).interaction))
        sim = config.simulation
        sensed = config.sensors.laser
        assert sensed is not None  # the schema gives the paper's robot its laser
        laser = MountedLaser(
            robot, robot.config.base_frame, _scanner(sensed, sim.seed), sensed.window,
            mount=robot.parameters.laser_mount,
            references={"M": (0.0, 0.0), "O0": (robot.parameters.Dx, 0.0)},
            jacobians=False,  # eq. (13) gives J_d in closed form
            min_echoes=sensed.min_echoes,
        )  # fmt: skip
        sensors = SensorSuite(
            robot,
            obstacles,
            camera=CameraSensor(
                robot,
                robot.config.camera_frame,
                camera,
                target.points,
                image_noise_px=sim.image_noise_px,
                seed=sim.seed + 1,
            ),
            laser=laser,
            seed=sim.seed,
            marker=_marker_camera(config, camera, target.points, scene),
            frame_period=frame_period(config),
            **_camera_faults(config),
        )
        q0 = _paper_initial_state(config, robot)
        _check_target_in_front(sensors, target.points, q0)
        controller = build_controller(config, robot, interaction, scene, q0)
        params = SimulationParameters(
            dt=sim.dt,
            duration=sim.duration,
            bounds=Bounds(input_bounds(config, robot)),
            saturation=sim.saturation,
            integrator=sim.integrator,
            stop_on_collision=sim.stop_on_collision,
            stop_on_failure=sim.stop_on_failure,
            **_fault_parameters(config, robot),
        )
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    except ServoqpError as exc:
        raise type(exc)(f"{where}: {exc}") from None
    if isinstance(controller, PanPlatformController) and q0[4] != 0.0:
        raise ConfigError(f"{where}: initial.joints_deg.q5 must be 0 for method 1 (q5 is locked).")
    return Scenario(
        config, source, robot, scene, sensors, controller, params, q0, interaction, base
    )


def _check_target_in_front(sensors: SensorSuite, points: FloatArray, q0: FloatArray) -> None:
    """Refuse a target with a point behind the camera at the start: no visual task then.

    Raises:
        ConfigError: naming the point and its depth.
    """
    camera = sensors.camera
    assert camera is not None  # the paper's robot carries its camera
    depths = camera.camera.project(camera.pose(q0), points).depths
    behind = int(np.argmin(depths))
    if depths[behind] <= 0.0:
        raise ConfigError(
            f"scene.target: at the initial configuration its point {behind} "
            f"{np.round(points[behind], 4).tolist()} is behind the camera (depth "
            f"{depths[behind]:.3g} m): the visual task cannot be evaluated; turn the robot "
            "(initial.theta_deg, initial.joints_deg) or move the target"
        )


def _scene(config: ScenarioConfig, camera_height: float) -> Scene:
    """The obstacles and the target, if the scenario has one (at the camera's height)."""
    obstacles = _obstacles(list(config.scene.obstacles))
    heights = [o.height for o in config.scene.obstacles]
    t = config.scene.target
    if t is None:
        return Scene(obstacles=obstacles, obstacle_heights=heights)
    height = t.height if t.height is not None else camera_height
    facing = math.radians(t.facing_deg)
    target = PointTarget.square(np.array([t.center[0], t.center[1], height]), facing, t.side)
    return Scene(
        obstacles=obstacles, obstacle_heights=heights, target=target, target_facing=facing,
        desired_distance=t.desired_distance,
    )  # fmt: skip


def _paper_initial_state(config: ScenarioConfig, robot: MobileManipulator) -> FloatArray:
    """``[x, y, theta, q1, q5]`` from ``initial``: the robot's home, and what it changes.

    Raises:
        ConfigError: naming ``initial`` and the key that is wrong.
    """
    initial = config.initial
    if initial.posture not in (None, "home"):
        raise ConfigError(
            f"initial.posture: the paper's robot has one posture, home (q1 = 90 deg); got "
            f"'{initial.posture}'."
        )
    q0 = robot.home_configuration()
    q0[0] = 0.0 if initial.x is None else initial.x
    q0[1] = 0.0 if initial.y is None else initial.y
    q0[2] = 0.0 if initial.theta_deg is None else math.radians(initial.theta_deg)
    try:
        for joint, value in initial.joints.items():
            q0[robot.configuration_index(joint)] = value
        for joint, value in initial.joints_deg.items():
            q0[robot.configuration_index(joint)] = math.radians(value)
    except ServoqpError as exc:
        raise ConfigError(f"initial: {exc}") from None
    _check_within_limits(config, robot, q0)
    return q0


def _robot_scenario(
    config: ScenarioConfig, base: Path, source: Path | None, where: str
) -> Scenario:
    """Any URDF: its base, its laser (if any), the task stack."""
    robot = _load_model(config, base, where)
    try:
        q0 = _initial_configuration(config, robot)
    except ServoqpError as exc:
        raise ConfigError(f"{where}: initial: {exc}") from None
    try:
        _check_within_limits(config, robot, q0)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    sim = config.simulation
    camera = None
    if config.sensors.camera is not None:
        c = config.sensors.camera
        assert c.frame is not None  # the schema asks any robot's camera for its frame
        try:
            robot.frame_id(c.frame)
        except ServoqpError as exc:
            raise ConfigError(f"{where}: sensors.camera: {exc}") from None
        camera = (c.frame, CameraIntrinsics(**c.intrinsics.model_dump()), c.axes or "opencv")
    height = 0.0 if camera is None else float(robot.frame_pose(q0, camera[0])[2, 3])
    scene = _scene(config, height)
    obstacles = list(scene.obstacles)
    interaction = None
    seen = None
    if camera is not None and scene.target is not None:
        pinhole = Camera(camera[1])
        mode = InteractionMode(_camera(config).interaction)
        try:
            interaction = scene.interaction_model(pinhole, mode)
        except ServoqpError as exc:
            raise ConfigError(f"{where}: scene.target: {exc}") from None
        seen = CameraSensor(
            robot, camera[0], pinhole, scene.target.points,
            image_noise_px=sim.image_noise_px, seed=sim.seed + 1, axes=camera[2],
        )  # fmt: skip
    laser = None
    if config.sensors.laser is not None:
        mounted = config.sensors.laser
        assert mounted.frame is not None  # the schema asks any robot's laser for its frame
        try:
            laser = MountedLaser(
                robot, mounted.frame, _scanner(mounted, sim.seed), mounted.window,
                mounted.reference_point or (0.0, 0.0), min_echoes=mounted.min_echoes,
            )  # fmt: skip
            laser.check_upright(q0)
        except ServoqpError as exc:
            raise ConfigError(f"{where}: sensors.laser: {exc}") from None
    sensors = SensorSuite(
        robot, obstacles, camera=seen, laser=laser, joint_noise_std=sim.joint_noise_std,
        noisy_coordinates=[robot.configuration_index(n) for n in robot.joint_names],
        seed=sim.seed, **_camera_faults(config),
    )  # fmt: skip
    env = BuildEnvironment(
        robot=robot, q0=q0, obstacles=obstacles, dt=sim.dt,
        laser=laser is not None, laser_frame=None if laser is None else laser.frame,
        laser_reference=(0.0, 0.0) if laser is None
        else tuple(laser.references[laser.default_reference].tolist()),
        camera=camera, interaction=interaction,
        intrinsics=None if camera is None else camera[1],
        target_points=None if scene.target is None else scene.target.points,
        desired_camera_pose=None if interaction is None else scene.desired_camera_pose(),
        target_camera=None if interaction is None else (camera[0], camera[2]),  # type: ignore[index]
    )  # fmt: skip
    try:
        assert isinstance(config.controller, TaskStackConfig)  # the schema: law qp
        controller = build_stack_controller(config.controller, env)
        context = ControlContext(
            robot,
            SensorSuite(robot, obstacles, camera=seen, laser=laser).measure(
                q0, 0.0, controller.distance_reference, all_obstacles=True
            ),
        )
        for index, task in enumerate(controller.tasks):  # every frame and joint name checked
            try:
                value = task.evaluate(context)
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
    except ServoqpError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    try:
        limits = input_bounds(config, robot)
    except ConfigError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    params = SimulationParameters(
        dt=sim.dt, duration=sim.duration, saturation=sim.saturation,
        bounds=Bounds(limits) if config.bounds else None,
        stop_on_failure=sim.stop_on_failure, stop_on_collision=sim.stop_on_collision,
        **_fault_parameters(config, robot),
    )  # fmt: skip
    assert isinstance(config.robot, URDFRobotConfig)
    packages = [resolve_path(p, base) for p in config.robot.package_dirs]
    packages += list(Path(robot.source).parents)
    return Scenario(
        config, source, robot, scene, sensors, controller, params, q0, interaction, base,
        packages,
    )  # fmt: skip


def _load_model(config: ScenarioConfig, base: Path, where: str) -> RobotModel:
    r = config.robot
    assert isinstance(r, URDFRobotConfig)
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
        )
    except ServoqpError as exc:
        raise type(exc)(f"{where}: robot: {exc}") from None


def _initial_configuration(config: ScenarioConfig, robot: RobotModel) -> FloatArray:
    initial = config.initial
    posture = initial.posture or "neutral"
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


def _check_within_limits(
    config: ScenarioConfig, robot: RobotModel | MobileManipulator, q: FloatArray
) -> None:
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
