"""Scenarios of any robot: a URDF, a task stack, the configuration integrated at the command.

The robot is velocity-controlled and perfect: ``q <- integrate(q, qdot dt)`` on Pinocchio's Lie
group, the controller reading the configuration (with optional Gaussian noise). Outputs, like a
paper run's, are written atomically: ``config.resolved.yaml``, ``log.csv`` (time, configuration,
command, each task's ``||e||``), ``summary.json`` and ``figures/``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.config.schema import CircleConfig, RobotScenarioConfig
from servoqp.config.stack import BuildEnvironment
from servoqp.controllers.stack import TaskStackController, build_stack_controller
from servoqp.exceptions import ConfigError, ServoqpError
from servoqp.robot import AddedFrame, RobotModel, Wheels
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon, LaserScanner
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.mounted import MountedLaser
from servoqp.tasks import ControlContext


@dataclass
class RobotScenario:
    """Everything a run of any robot needs, built from a :class:`RobotScenarioConfig`.

    Attributes:
        config: The validated configuration.
        source: The YAML file, if any.
        robot: The robot model.
        controller: The task stack.
        q0: The initial configuration.
        obstacles: The scene's obstacles (world, m).
        obstacle_heights: Their heights, m (drawing only).
        package_dirs: Where the viewer looks for ``package://`` meshes.
        base_dir: The directory the scenario's relative paths are resolved against.
        laser: The laser on a frame of the robot, if the scenario has one.
    """

    config: RobotScenarioConfig
    source: Path | None
    robot: RobotModel
    controller: TaskStackController
    q0: FloatArray
    obstacles: list[Circle | ConvexPolygon]
    obstacle_heights: list[float]
    package_dirs: list[Path]
    base_dir: Path
    laser: MountedLaser | None = None

    @property
    def task_labels(self) -> list[str]:
        """One unique label per task, for logs and plots."""
        return unique_labels([task.name for task in self.controller.tasks])

    def simulator(self) -> KinematicSimulator:
        """A simulator of this scenario."""
        sim = self.config.simulation
        return KinematicSimulator(
            self.robot,
            self.controller,
            dt=sim.dt,
            duration=sim.duration,
            noise_std=sim.joint_noise_std,
            seed=sim.seed,
            stop_on_failure=sim.stop_on_failure,
            labels=self.task_labels,
            laser=self.laser,
            obstacles=self.obstacles,
        )


def unique_labels(names: list[str]) -> list[str]:
    """``["frame", "frame", "posture"]`` -> ``["frame", "frame_2", "posture"]``."""
    seen: dict[str, int] = {}
    labels = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        labels.append(name if seen[name] == 1 else f"{name}_{seen[name]}")
    return labels


def resolve_path(path: str, base: Path) -> Path:
    """``path``, relative to ``base`` unless it is absolute."""
    candidate = Path(path)
    return candidate if candidate.is_absolute() else base / candidate


def build_robot_scenario(
    config: RobotScenarioConfig, base_dir: Path | None = None, source: Path | None = None
) -> RobotScenario:
    """Load the robot, set the initial configuration, build the task stack.

    Raises:
        ConfigError: naming the file and the key path of what cannot be built.
        RobotDescriptionError: the URDF cannot be read.
    """
    where = str(source) if source is not None else "scenario"
    base = base_dir if base_dir is not None else Path.cwd()
    r = config.robot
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
            robot = RobotModel.from_example_robot_data(
                r.example_robot_data,
                locked_joints=r.locked_joints,
                equal_limits=r.equal_limits,
                base=r.base,
                wheels=wheels,
                frames=frames,
            )
        else:
            assert r.urdf is not None  # the schema asks for one of the two
            robot = RobotModel.from_urdf(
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
    try:
        q0 = _initial_configuration(config, robot)
    except ServoqpError as exc:
        raise ConfigError(f"{where}: initial: {exc}") from None
    obstacles: list[Circle | ConvexPolygon] = [
        Circle(np.array(o.center), o.radius)
        if isinstance(o, CircleConfig)
        else ConvexPolygon(np.array(o.vertices))
        for o in config.scene.obstacles
    ]
    laser = None
    if config.sensors.laser is not None:
        laser = _mounted_laser(config, robot, q0)
    camera = None
    if config.sensors.camera is not None:
        c = config.sensors.camera
        try:
            robot.frame_id(c.frame)
        except ServoqpError as exc:
            raise ConfigError(f"{where}: sensors.camera: {exc}") from None
        camera = (c.frame, CameraIntrinsics(**c.intrinsics.model_dump()), c.axes)
    env = BuildEnvironment(
        robot=robot, q0=q0, obstacles=obstacles, dt=config.simulation.dt,
        laser=laser is not None, camera=camera,
    )  # fmt: skip
    try:
        controller = build_stack_controller(config.controller, env)
        context = sensed_context(robot, q0, 0.0, laser, obstacles)
        for index, task in enumerate(controller.tasks):  # every frame and joint name checked
            try:
                task.evaluate(context)
            except ServoqpError as exc:
                raise ConfigError(f"controller.tasks[{index}] ({task.type_name}): {exc}") from None
    except ServoqpError as exc:
        raise ConfigError(f"{where}: {exc}") from None
    urdf = Path(robot.source)
    packages = [resolve_path(p, base) for p in r.package_dirs] + list(urdf.parents)
    return RobotScenario(
        config, source, robot, controller, q0, obstacles,
        [o.height for o in config.scene.obstacles], packages, base, laser,
    )  # fmt: skip


def _mounted_laser(config: RobotScenarioConfig, robot: RobotModel, q0: FloatArray) -> MountedLaser:
    """The scenario's laser on its frame, checked level at ``q0``.

    Raises:
        ConfigError: naming ``sensors.laser`` and what is wrong.
    """
    c = config.sensors.laser
    assert c is not None
    try:
        scanner = LaserScanner(
            fov=math.radians(c.fov_deg), resolution=math.radians(c.resolution_deg),
            max_range=c.max_range, min_range=c.min_range, noise_std=c.noise_std,
            seed=config.simulation.seed,
        )  # fmt: skip
        laser = MountedLaser(robot, c.frame, scanner, c.window, c.reference_point)
        laser.check_upright(q0)
    except ServoqpError as exc:
        raise ConfigError(f"sensors.laser: {exc}") from None
    return laser


def sensed_context(
    robot: RobotModel,
    q: FloatArray,
    t: float,
    laser: MountedLaser | None,
    obstacles: list[Circle | ConvexPolygon],
) -> ControlContext:
    """A control step's context: the configuration, and the laser's obstacles if it has one."""
    if laser is None:
        return ControlContext.at(robot, q, t)
    q = robot.prepare(q)
    closest, seen = laser.measure(q, obstacles)
    empty = np.zeros(0)
    return ControlContext(robot, Measurements(t, q, empty, empty, False, closest, seen))


def _initial_configuration(config: RobotScenarioConfig, robot: RobotModel) -> FloatArray:
    initial = config.initial
    if initial.posture == "neutral":
        q = robot.neutral()
    else:
        if initial.posture not in robot.reference_configurations:
            known = ", ".join(["neutral", *sorted(robot.reference_configurations)])
            raise ConfigError(f"posture: no posture '{initial.posture}'; known: {known}.")
        q = robot.reference_configuration(initial.posture)
    q = np.array(q, dtype=np.float64)
    for joint, value in initial.joints.items():
        q[robot.configuration_index(joint)] = value
    if initial.base_pose is not None:
        if robot.base not in ("planar", "unicycle"):
            raise ConfigError(
                f"base_pose: only a planar or unicycle base has one; this robot's base is "
                f"{robot.base} (robot.base)."
            )
        x, y, theta = initial.base_pose
        q[0:4] = x, y, math.cos(theta), math.sin(theta)
    q = robot.prepare(q)
    limits = robot.position_limits()
    positions = q[limits.configuration_indices]
    outside = np.flatnonzero((positions < limits.lower) | (positions > limits.upper))
    if outside.size:
        i = int(outside[0])
        name = limits.names[i] if limits.names else f"q[{limits.configuration_indices[i]}]"
        raise ConfigError(
            f"joint '{name}' = {positions[i]:.4g} is outside its URDF limits "
            f"[{limits.lower[i]:.4g}, {limits.upper[i]:.4g}] (rad or m)."
        )
    return q


@dataclass(frozen=True)
class KinematicResult:
    """A run of any robot.

    Attributes:
        t: Times, s (steps,).
        q: Configurations (steps x nq), at the start of each step.
        qdot: Commands (steps x nu).
        errors: ``||e||`` of each task at each step, by label.
        status: ``completed`` or ``solver_failed``.
        message: Why the run stopped early.
        wall_time: Wall time of the loop, s.
        final_q: The configuration after the last step.
        laser_distance: The laser's ``d`` to the closest obstacle at each step, m (``inf``
            where it sees none); ``None`` without a laser.
    """

    t: FloatArray
    q: FloatArray
    qdot: FloatArray
    errors: dict[str, FloatArray]
    status: str
    message: str
    wall_time: float
    final_q: FloatArray
    laser_distance: FloatArray | None = None


class KinematicSimulator:
    """``q <- integrate(q, controller(q) dt)``.

    Args:
        robot: The robot.
        controller: The task stack.
        dt: Control period, s.
        duration: Simulated time, s.
        noise_std: Gaussian noise on the measured configuration (joints only), rad or m.
        seed: Seed of the noise.
        stop_on_failure: End the run at the first failed solve (else command zero).
        labels: One label per task (default: the tasks' names, made unique).
    """

    def __init__(
        self,
        robot: RobotModel,
        controller: TaskStackController,
        *,
        dt: float,
        duration: float,
        noise_std: float = 0.0,
        seed: int = 0,
        stop_on_failure: bool = True,
        labels: list[str] | None = None,
        laser: MountedLaser | None = None,
        obstacles: list[Circle | ConvexPolygon] | None = None,
    ) -> None:
        self.robot = robot
        self.laser = laser
        self.obstacles = list(obstacles or [])
        self.controller = controller
        self.dt = float(dt)
        self.steps = max(1, round(duration / dt))
        self.noise_std = float(noise_std)
        self.rng = np.random.default_rng(seed)
        self.stop_on_failure = stop_on_failure
        self.labels = labels or unique_labels([t.name for t in controller.tasks])
        self._joints = np.array([robot.configuration_index(n) for n in robot.joint_names], int)

    def _measured(self, q: FloatArray) -> FloatArray:
        if self.noise_std == 0.0:
            return q
        noisy: FloatArray = q.copy()
        noisy[self._joints] += self.rng.normal(0.0, self.noise_std, len(self._joints))
        return noisy

    def run(
        self,
        q0: FloatArray,
        progress: Callable[[int, int], None] | None = None,
        observer: Callable[[float, FloatArray], None] | None = None,
    ) -> KinematicResult:
        """Simulate from ``q0``.

        ``progress(step, steps)`` is called now and then, ``observer(t, q)`` at every step (a
        live viewer).
        """
        self.controller.reset()
        q = self.robot.prepare(np.array(q0, dtype=np.float64))
        ts, qs, qdots, distances = [], [], [], []
        errors: dict[str, list[float]] = {label: [] for label in self.labels}
        status, message = "completed", ""
        start = time.perf_counter()
        for step in range(self.steps):
            t = step * self.dt
            context = sensed_context(self.robot, self._measured(q), t, self.laser, self.obstacles)
            if self.laser is not None:
                distances.append(context.sensed.obstacle.d)
            qdot, solved = self.controller.solve(context)
            ts.append(t)
            qs.append(q)
            qdots.append(qdot)
            for label, task in zip(self.labels, self.controller.tasks, strict=True):
                errors[label].append(float(np.linalg.norm(context.value_of(task).e)))
            if solved != "optimal" and self.stop_on_failure:
                status, message = "solver_failed", f"at t = {t:.2f} s: {solved}"
                break
            q = self.robot.integrate(q, qdot, self.dt)
            if observer is not None:
                observer(t + self.dt, q)
            if progress is not None and step % 50 == 0:
                progress(step, self.steps)
        wall = time.perf_counter() - start
        if progress is not None:
            progress(self.steps, self.steps)
        return KinematicResult(
            np.array(ts), np.array(qs), np.array(qdots),
            {k: np.array(v) for k, v in errors.items()}, status, message, wall, q,
            np.array(distances) if self.laser is not None else None,
        )  # fmt: skip


def _max_or_none(values: FloatArray) -> float | None:
    return float(np.max(values)) if values.size else None


def summarise_robot_run(scenario: RobotScenario, result: KinematicResult) -> dict[str, Any]:
    """The content of ``summary.json`` of a run of any robot."""
    robot = scenario.robot
    limits = robot.position_limits()
    margin = None
    if len(limits.configuration_indices):
        positions = np.vstack([result.q, result.final_q])[:, limits.configuration_indices]
        margin = float(np.min(np.minimum(positions - limits.lower, limits.upper - positions)))
    velocity = robot.velocity_limits()
    finite = np.isfinite(velocity)
    ratio = (
        float(np.max(np.abs(result.qdot[:, finite]) / velocity[finite]))
        if finite.any() and len(result.qdot)
        else None
    )
    metrics = {
        "status": result.status,
        "message": result.message,
        "final_task_errors": {k: float(v[-1]) for k, v in result.errors.items() if v.size},
        "initial_task_errors": {k: float(v[0]) for k, v in result.errors.items() if v.size},
        "min_joint_limit_margin": margin,
        "max_velocity_ratio": ratio,
        "max_abs_qdot": _max_or_none(np.abs(result.qdot)),
        "min_laser_distance": (
            None
            if result.laser_distance is None or not len(result.laser_distance)
            else float(np.min(result.laser_distance))
        ),
        "steps": len(result.t),
        "simulated_time_s": float(len(result.t) * scenario.config.simulation.dt),
        "wall_time_s": result.wall_time,
    }
    parameters = {
        "robot": robot.name,
        "urdf": robot.source,
        "nq": robot.nq,
        "nu": robot.nu,
        "mode": scenario.controller.mode,
        "solver": scenario.config.controller.solver,
        "q0": scenario.q0.tolist(),
    }
    return {"scenario": scenario.config.name, "parameters": parameters, "metrics": metrics}


def log_columns(scenario: RobotScenario) -> list[str]:
    """The columns of ``log.csv``.

    ``t``; the configuration's and the inputs' by name (``RobotModel.configuration_names``,
    ``input_names``); ``e_<task>``; the laser's ``laser_d``, if there is one.
    """
    robot = scenario.robot
    return (
        ["t"]
        + robot.configuration_names
        + robot.input_names
        + [f"e_{label}" for label in scenario.task_labels]
        + (["laser_d"] if scenario.laser is not None else [])
    )
