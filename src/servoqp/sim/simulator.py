"""Kinematic simulation with the sensors in the loop.

At each control period ``dt``: the camera projects the target from the robot's camera pose, the
laser scans the obstacles and the closest one is extracted from the scan (from the point the
controller asks for); the controller returns a command; each actuator saturates at its bound; the
state moves by the exact unicycle arc for ``dt`` (zero-order hold). One log row per step.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from servoqp._validation import FloatArray, all_finite, as_vector
from servoqp.controllers.base import Command, Controller
from servoqp.exceptions import ConfigError, ControlError
from servoqp.robot import MobileManipulator, integrate_unicycle
from servoqp.sensors.camera import Camera
from servoqp.sensors.laser import (
    LaserScanner,
    NoObstacle,
    ObstacleExtractor,
    ObstacleMeasurement,
    ObstacleReading,
)
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.sim.scene import Footprint, Scene

logger = logging.getLogger(__name__)

Saturation = Literal["clip", "scale"]
"""``clip``: each actuator at its own bound; ``scale``: the whole command shrunk uniformly."""

LOG_COLUMNS: tuple[str, ...] = (
    "t", "x", "y", "theta", "q1", "q5",
    "v", "omega", "q1dot", "q5dot",
    "v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd", "saturated",
    "d", "alpha", "chi", "side", "d_true_M", "d_true_O0", "clearance",
    "mu", "det_JT", "e0", "e1", "e2", "e_pan", "e_av", "feature_error",
    "s0", "s1", "s2", "s3", "s4", "s5", "s6", "s7",
    "Z0", "Z1", "Z2", "Z3", "visible", "phase",
)  # fmt: skip
"""Columns of ``log.csv``: applied and commanded inputs, laser and ground-truth distances,
``e = C (s - s*)``, the pan error ``e_pan`` (method 1), ``e_av = d - d0`` (law (15)), ``s``,
depths; NaN where a column does not apply. ``phase`` is an integer code (:data:`PHASES`)."""

PHASES: tuple[str, ...] = (
    "",
    "visual",
    "blend",
    "avoidance",
    "after_avoidance",
    "final",
    "stopped",
)
"""Codes of the ``phase`` column: its value is the index in this tuple (0 for other labels)."""

_PHASE_CODES = {label: float(code) for code, label in enumerate(PHASES)}


@dataclass(frozen=True)
class Bounds:
    """Actuator velocity bounds ``|v|, |omega|, |q1dot|, |q5dot|`` (m/s, rad/s, rad/s, rad/s).

    Attributes:
        limits: The four bounds, ``inf`` where an actuator has none.
    """

    limits: FloatArray = field(default_factory=lambda: np.full(4, math.inf))

    def __post_init__(self) -> None:
        limits = np.asarray(self.limits, dtype=np.float64).reshape(4)
        if np.any(np.isnan(limits)) or np.any(limits <= 0.0):
            raise ConfigError(f"velocity bounds must be > 0 (or inf), got {limits.tolist()}.")
        object.__setattr__(self, "limits", limits)

    def saturate(self, qdot: FloatArray, mode: Saturation) -> FloatArray:
        """The command each actuator can execute."""
        if mode == "clip":
            return np.minimum(np.maximum(qdot, -self.limits), self.limits)
        ratio = float(np.max(np.abs(qdot) / self.limits))
        return qdot / ratio if ratio > 1.0 else qdot


@dataclass(frozen=True)
class SimulationParameters:
    """How to run.

    Attributes:
        dt: Control period, s.
        duration: Simulated time, s.
        bounds: Actuator velocity bounds.
        saturation: How commands beyond the bounds are brought back.
        integrator: ``exact`` (the unicycle arc) or ``euler`` (first order, for comparison).
        stop_on_collision: End the run when the footprint touches an obstacle.
    """

    dt: float = 0.01
    duration: float = 60.0
    bounds: Bounds = field(default_factory=Bounds)
    saturation: Saturation = "clip"
    integrator: Literal["exact", "euler"] = "exact"
    stop_on_collision: bool = True

    def __post_init__(self) -> None:
        if not self.dt > 0.0 or not math.isfinite(self.dt):
            raise ConfigError(f"simulation.dt must be > 0 s, got {self.dt}.")
        if not self.duration > 0.0 or not math.isfinite(self.duration):
            raise ConfigError(f"simulation.duration must be > 0 s, got {self.duration}.")
        if self.saturation not in ("clip", "scale"):
            raise ConfigError(
                f"simulation.saturation must be 'clip' or 'scale', got {self.saturation!r}."
            )
        if self.integrator not in ("exact", "euler"):
            raise ConfigError(
                f"simulation.integrator must be 'exact' or 'euler', got {self.integrator!r}."
            )

    @property
    def steps(self) -> int:
        """Number of control steps."""
        return round(self.duration / self.dt)


@dataclass
class SimulationLog:
    """One row per control step; columns :data:`LOG_COLUMNS`.

    Attributes:
        data: ``(steps, len(LOG_COLUMNS))`` array.
    """

    data: FloatArray

    def __getitem__(self, column: str) -> FloatArray:
        """A column by name."""
        return np.asarray(self.data[:, LOG_COLUMNS.index(column)])

    def __len__(self) -> int:
        return int(self.data.shape[0])

    def phases(self) -> list[str]:
        """The ``phase`` column as labels."""
        return [PHASES[int(code)] for code in self["phase"]]


@dataclass(frozen=True)
class SimulationResult:
    """What a run produced.

    Attributes:
        log: The per-step log.
        status: ``completed``, ``collided`` or ``control_error``.
        message: Why the run ended, for the two last.
        wall_time: Wall time of the loop, s.
    """

    log: SimulationLog
    status: str
    message: str
    wall_time: float


class SensorSuite:
    """The camera and the laser on the robot, and what they measure.

    Args:
        robot: The robot carrying them.
        scene: What they look at.
        camera: The camera (intrinsics).
        scanner: The laser scanner.
        window: Radius of the local fit of the obstacle extraction, m.
        image_noise_px: Standard deviation of the Gaussian noise on each image coordinate, px.
        seed: Seed of the image noise.
    """

    def __init__(
        self,
        robot: MobileManipulator,
        scene: Scene,
        camera: Camera,
        scanner: LaserScanner,
        window: float = 0.25,
        image_noise_px: float = 0.0,
        seed: int = 0,
    ) -> None:
        if not image_noise_px >= 0.0:
            raise ConfigError(f"image noise must be >= 0 (px), got {image_noise_px}.")
        intrinsics = camera.intrinsics
        self._image_noise = (
            image_noise_px / np.array([intrinsics.fx, intrinsics.fy]) if image_noise_px else None
        )
        self._rng = np.random.default_rng(seed)
        self.robot = robot
        self.scene = scene
        self.camera = camera
        self.scanner = scanner
        self.extractor = ObstacleExtractor(laser_mount=robot.parameters.laser_mount, window=window)
        self._references = {"M": np.zeros(2), "O0": np.array([robot.parameters.Dx, 0.0])}

    def reference_point(self, name: str) -> FloatArray:
        """``M`` or ``O0`` in ``F_M``, m."""
        return self._references[name]

    def measure(
        self, q: FloatArray, t: float, reference: str, all_obstacles: bool = False
    ) -> Measurements:
        """Camera and laser measurements at state ``q``.

        Args:
            q: The state.
            t: Time, s.
            reference: ``M`` or ``O0``, the point distances are measured from.
            all_obstacles: Also measure every obstacle in view (``Measurements.obstacles``).
        """
        projection = self.camera.project(self.robot.camera_pose(q), self.scene.target.points)
        scan = self.scanner.scan(self.robot.laser_pose(q), self.scene.obstacles)
        point = self._references[reference]
        everything: tuple[ObstacleMeasurement, ...] = ()
        if all_obstacles:
            everything = tuple(self.extractor.measure_all(scan, point))
            obstacle: ObstacleReading = everything[0] if everything else NoObstacle(scan.max_range)
        else:
            obstacle = self.extractor.measure(scan, point)
        s = projection.s
        if self._image_noise is not None:
            noise = self._rng.normal(0.0, 1.0, size=(len(s) // 2, 2)) * self._image_noise
            s = s + noise.reshape(-1)
        return Measurements(
            t=t,
            q=q,
            s=s,
            depths=projection.depths,
            visible=projection.visible,
            obstacle=obstacle,
            obstacles=everything,
        )


class Simulator:
    """Runs a controller on the robot in a scene.

    Args:
        robot: The robot.
        sensors: Its sensors in the scene.
        controller: Any :class:`~servoqp.controllers.base.Controller`.
        params: Period, duration, bounds, saturation.
        interaction: Defines the logged ``e = C (s - s*)`` (the same for every law on a scene).
        footprint: The base outline for collision checks (default: the robot description's
            ``footprint``; without one, the distances from ``M`` and ``O0`` are still logged
            but no collision is detected).
    """

    def __init__(
        self,
        robot: MobileManipulator,
        sensors: SensorSuite,
        controller: Controller,
        params: SimulationParameters,
        interaction: InteractionModel,
        footprint: Footprint | None = None,
    ) -> None:
        self.robot = robot
        self.sensors = sensors
        self.controller = controller
        self.params = params
        self.interaction = interaction
        if footprint is None and robot.config.footprint is not None:
            footprint = Footprint(np.array(robot.config.footprint))
        self.footprint: Footprint | None = footprint

    @property
    def steps(self) -> int:
        """Number of control steps of a run."""
        return self.params.steps

    def run(
        self,
        q0: Any,
        progress: Callable[[int, int], None] | None = None,
        observer: Callable[[float, FloatArray], None] | None = None,
    ) -> SimulationResult:
        """Simulate from the state ``q0``.

        Args:
            q0: Initial state ``[x, y, theta, q1, q5]``.
            progress: Called as ``progress(step, steps)`` every 100 steps.
            observer: Called as ``observer(t, q)`` at every step (a live viewer).
        """
        q = as_vector(q0, 5, "initial state q0 = [x, y, theta, q1, q5]")
        p = self.params
        steps = p.steps
        data = np.full((steps, len(LOG_COLUMNS)), np.nan)
        clearance_column = LOG_COLUMNS.index("clearance")
        obstacles = self.sensors.scene.obstacles
        Dx = self.robot.parameters.Dx
        reference = self.controller.distance_reference
        all_obstacles = bool(getattr(self.controller, "uses_all_obstacles", False))
        self.controller.reset()
        status, message = "completed", ""
        start = time.perf_counter()
        rows = 0
        for k in range(steps):
            t = k * p.dt
            measurements = self.sensors.measure(q, t, reference, all_obstacles)
            try:
                command = self.controller.step(measurements)
                if not all_finite(command.qdot):
                    raise ControlError(
                        f"{self.controller.name}: non-finite command {command.qdot}."
                    )
            except ControlError as exc:
                status, message = "control_error", f"t = {t:.2f} s: {exc}"
                command = Command(qdot=np.zeros(4), phase="stopped")
            applied = p.bounds.saturate(command.qdot, p.saturation)
            row = data[k]
            self._fill(row, t, q, measurements, command, applied, obstacles, Dx)
            rows = k + 1
            if status != "completed":
                break
            if p.stop_on_collision and row[clearance_column] <= 0.0:  # NaN: no footprint
                status, message = "collided", f"t = {t:.2f} s: the base touches an obstacle."
                break
            q = self._integrate(q, applied)
            if observer is not None:
                observer(t + p.dt, q)
            if progress is not None and k % 100 == 0:
                progress(k, steps)
        wall = time.perf_counter() - start
        self._derive(data[:rows])
        if progress is not None:
            progress(steps, steps)
        if status != "completed":
            logger.warning("simulation stopped: %s", message)
        return SimulationResult(SimulationLog(data[:rows]), status, message, wall)

    def _integrate(self, q: FloatArray, qdot: FloatArray) -> FloatArray:
        """The next state, for a finite ``qdot`` held for ``dt``."""
        dt = self.params.dt
        x, y, theta, q1, q5 = q.tolist()
        v, omega, q1dot, q5dot = qdot.tolist()
        if self.params.integrator == "exact":
            x, y, theta = integrate_unicycle(x, y, theta, v, omega, dt)
        else:
            x, y, theta = (
                x + dt * v * math.cos(theta),
                y + dt * v * math.sin(theta),
                theta + dt * omega,
            )
        return np.array([x, y, theta, q1 + dt * q1dot, q5 + dt * q5dot])

    def _fill(
        self,
        row: FloatArray,
        t: float,
        q: FloatArray,
        measurements: Measurements,
        command: Command,
        applied: FloatArray,
        obstacles: Sequence[Any],
        Dx: float,
    ) -> None:
        """Write the measured and commanded part of a log row (order of :data:`LOG_COLUMNS`).

        The columns derived from these (``e``, ``feature_error``, ``saturated`` and the
        ground-truth distances) are filled for the whole log by :meth:`_derive`; the footprint's
        clearance is computed here, since a collision ends the run.
        """
        nan = math.nan
        obstacle = measurements.obstacle
        if isinstance(obstacle, ObstacleMeasurement):
            laser = [obstacle.d, obstacle.alpha, obstacle.chi, float(obstacle.side)]
        else:
            laser = [nan, nan, nan, nan]
        clearance = nan
        if obstacles and self.footprint is not None:
            x, y, theta = q[0], q[1], q[2]
            clearance = min(self.footprint.clearance(x, y, theta, o) for o in obstacles)
        diagnostics = command.diagnostics
        row[:] = (
            [t, *q.tolist(), *applied.tolist(), *command.qdot.tolist(), nan, *laser]
            + [nan, nan, clearance, command.mu, command.det_JT, nan, nan, nan]
            + [diagnostics.get("e_pan", nan), diagnostics.get("e_av", nan), nan]
            + [*measurements.s[:8].tolist(), *measurements.depths[:4].tolist()]
            + [float(measurements.visible), _PHASE_CODES.get(command.phase, 0.0)]
        )

    def _derive(self, data: FloatArray) -> None:
        """Fill the derived columns of the whole log in place."""
        c = {name: i for i, name in enumerate(LOG_COLUMNS)}
        applied = data[:, c["v"] : c["q5dot"] + 1]
        commanded = data[:, c["v_cmd"] : c["q5dot_cmd"] + 1]
        data[:, c["saturated"]] = np.any(applied != commanded, axis=1)
        error = data[:, c["s0"] : c["s7"] + 1] - self.interaction.s_star
        data[:, c["e0"] : c["e2"] + 1] = error @ self.interaction.C.T
        data[:, c["feature_error"]] = np.linalg.norm(error, axis=1)
        obstacles = self.sensors.scene.obstacles
        if obstacles:
            x, y, theta = data[:, c["x"]], data[:, c["y"]], data[:, c["theta"]]
            Dx = self.robot.parameters.Dx
            m = np.column_stack((x, y))
            o0 = np.column_stack((x + Dx * np.cos(theta), y + Dx * np.sin(theta)))
            data[:, c["d_true_M"]] = np.min([o.distances(m) for o in obstacles], axis=0)
            data[:, c["d_true_O0"]] = np.min([o.distances(o0) for o in obstacles], axis=0)
