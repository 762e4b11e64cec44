"""One simulation loop for every robot: sensors -> controller -> saturation -> integration -> log.

At each control period ``dt``: the sensors measure (the joint encoders, with optional noise; the
camera, if the robot has one, projects the target; the laser, if it has one, scans the obstacles
and the obstacles are extracted from the scan from the point the controller asks for); the
controller returns a command of the robot's input size; each input saturates at its bound; the
robot moves by its exact motion for ``dt`` at that command (zero-order hold: the unicycle arc,
Pinocchio's exponential). One log row per step.
"""

from __future__ import annotations

import io
import logging
import math
import tempfile
import time
from collections import deque
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from servoqp._validation import FloatArray, all_finite
from servoqp.controllers.base import Command, Controller, Diagnostics
from servoqp.exceptions import ConfigError, ControlError
from servoqp.robot.collision import CollisionGeometry
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.suite import FAULTS, NOT_FINITE, SensorSuite
from servoqp.sensors.visual import InteractionModel
from servoqp.sim.scene import Footprint

logger = logging.getLogger(__name__)

Saturation = Literal["clip", "scale"]
"""``clip``: each actuator at its own bound; ``scale``: the whole command shrunk uniformly."""

PHASES: tuple[str, ...] = (
    "",
    "visual",
    "blend",
    "avoidance",
    "after_avoidance",
    "final",
    "stopped",
    "fault",
)
"""Codes of the ``phase`` column: its value is the index in this tuple (0 for other labels)."""

_FAULT_CODES = {label: float(code) for code, label in enumerate(FAULTS)}

STALL_CHECK = 10
"""Steps between two checks of a stall."""

STALL_PROGRESS = 0.01
"""A run makes no progress while its error falls by less than this fraction over the window."""

STOPPED_FOR = 5.0
"""A run whose data is missing for its last ``STOPPED_FOR`` hold time constants (its command
decayed below 1 %: the robot stopped for want of data) ends ``sensor_fault``."""

_PHASE_CODES = {label: float(code) for code, label in enumerate(PHASES)}
_EMPTY = np.zeros(0)


@dataclass(frozen=True)
class Bounds:
    """Velocity bounds of the inputs, ``|u_i| <= limits_i`` (``inf`` where an input has none).

    Attributes:
        limits: One bound per input (m/s or rad/s).
    """

    limits: FloatArray = field(default_factory=lambda: np.full(4, math.inf))
    _lower: FloatArray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        limits = np.asarray(self.limits, dtype=np.float64).reshape(-1)
        if np.any(np.isnan(limits)) or np.any(limits <= 0.0):
            raise ConfigError(f"velocity bounds must be > 0 (or inf), got {limits.tolist()}.")
        object.__setattr__(self, "limits", limits)
        object.__setattr__(self, "_lower", -limits)

    def saturate(self, qdot: FloatArray, mode: Saturation) -> FloatArray:
        """The command each actuator can execute."""
        if mode == "clip":
            return np.minimum(np.maximum(qdot, self._lower), self.limits)
        ratio = float(np.max(np.abs(qdot) / self.limits))
        return qdot / ratio if ratio > 1.0 else qdot


@dataclass(frozen=True)
class SimulationParameters:
    """How to run.

    Attributes:
        dt: Control period, s.
        duration: Simulated time, s.
        bounds: Velocity bounds of the inputs (none: unbounded).
        saturation: How commands beyond the bounds are brought back.
        integrator: ``exact`` (the robot's exact motion) or ``euler`` (first order, for
            comparison; the paper's robot only).
        stop_on_collision: End the run when the footprint touches an obstacle.
        stop_on_failure: End the run at the first step whose controller fails (a failed solve);
            else the robot is sent zero and the run goes on, and still ends ``solver_failed``.
        rate_limits: Per input, the most the applied input changes in a second (``inf`` where
            none; none: no limit).
        hold_time_constant: On a step without data, the applied command decays to zero with
            this time constant, s.
        stall_window: End the run ``stalled`` when, over this window (s), the error
            (``||s - s*||``, or the logged task errors' sum) stayed above ``stall_error`` and fell
            by less than :data:`STALL_PROGRESS` of itself, while the base moved less than
            ``stall_motion`` (a robot without a base: every coordinate) (none: never).
    """

    dt: float = 0.01
    duration: float = 60.0
    bounds: Bounds | None = None
    saturation: Saturation = "clip"
    integrator: Literal["exact", "euler"] = "exact"
    stop_on_collision: bool = True
    stop_on_failure: bool = True
    rate_limits: FloatArray | None = None
    hold_time_constant: float = 0.5
    stall_window: float | None = None
    stall_motion: float = 1e-3
    stall_error: float = 0.05

    def __post_init__(self) -> None:
        if not self.hold_time_constant > 0.0:
            raise ConfigError(
                f"simulation.hold_time_constant_s must be > 0 s, got {self.hold_time_constant}."
            )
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
        return max(1, round(self.duration / self.dt))


class SimulationLog:
    """One row per control step, one column per name.

    A run's log is written as the run goes: its last rows in memory, the others in a temporary
    file, so that an hour-long run holds no more memory than a minute-long one. A column is
    read from it as it is asked for; :attr:`data` reads it all.

    Args:
        columns: The column names (:meth:`Simulator.columns`).
        data: The rows (``(steps, len(columns))``); NaN where a value does not apply. With
            ``spilled``: the last rows only.
        spilled: The earlier rows, in a file (written by the simulator).
    """

    def __init__(
        self, columns: Sequence[str], data: FloatArray, spilled: _Spilled | None = None
    ) -> None:
        self.columns = tuple(columns)
        self._tail = np.asarray(data, dtype=np.float64)
        self._spilled = spilled

    @property
    def data(self) -> FloatArray:
        """Every row, ``(steps, len(columns))`` (read whole into memory)."""
        if self._spilled is None:
            return self._tail
        return np.vstack([*self._spilled.blocks(), self._tail])

    def blocks(self) -> Iterator[FloatArray]:
        """The rows a block at a time, in order (a long log without holding it whole)."""
        if self._spilled is not None:
            yield from self._spilled.blocks()
        yield self._tail

    def __getitem__(self, column: str) -> FloatArray:
        """A column by name.

        Raises:
            KeyError: naming the columns this log has.
        """
        try:
            index = self.columns.index(column)
        except ValueError:
            raise KeyError(f"no column '{column}' in this log; it has {self.columns}") from None
        if self._spilled is None:
            return np.asarray(self._tail[:, index])
        return np.concatenate([self._spilled.column(index), self._tail[:, index]])

    def __contains__(self, column: object) -> bool:
        return column in self.columns

    def __len__(self) -> int:
        spilled = 0 if self._spilled is None else self._spilled.rows
        return spilled + int(self._tail.shape[0])

    def block(self, names: Sequence[str]) -> FloatArray:
        """Several columns as one ``(steps, len(names))`` array."""
        return np.column_stack([self[n] for n in names]) if names else np.zeros((len(self), 0))

    def phases(self) -> list[str]:
        """The ``phase`` column as labels."""
        return [PHASES[int(code)] for code in self["phase"]]

    def __getstate__(self) -> dict[str, Any]:
        """Pickled whole (a temporary file does not cross processes)."""
        return {"columns": self.columns, "_tail": self.data, "_spilled": None}


class _Spilled:
    """Blocks of a log's rows in a temporary file, deleted with the log.

    Each block is written column after column, so that a column is read without the others.
    """

    def __init__(self, width: int) -> None:
        self.width = width
        self.rows = 0
        self._sizes: list[int] = []
        self._file = tempfile.TemporaryFile()  # noqa: SIM115 (open as long as the log lives)

    def write(self, block: FloatArray) -> None:
        """Append ``block`` (rows x width)."""
        self._file.seek(0, io.SEEK_END)
        self._file.write(np.asarray(block, dtype=np.float64).tobytes(order="F"))
        self._sizes.append(len(block))
        self.rows += len(block)

    def blocks(self) -> Iterator[FloatArray]:
        """Each block, rows x width."""
        offset = 0
        for size in self._sizes:
            self._file.seek(offset)
            values = np.fromfile(self._file, dtype=np.float64, count=size * self.width)
            yield values.reshape((size, self.width), order="F")
            offset += size * self.width * 8

    def column(self, index: int) -> FloatArray:
        """Column ``index`` of every block."""
        out = np.empty(self.rows)
        offset = written = 0
        for size in self._sizes:
            self._file.seek(offset + index * size * 8)
            out[written : written + size] = np.fromfile(self._file, dtype=np.float64, count=size)
            offset += size * self.width * 8
            written += size
        return out


@dataclass(frozen=True)
class SimulationResult:
    """What a run produced.

    Attributes:
        log: The per-step log.
        status: ``completed``, ``collided``, ``solver_failed`` or ``control_error``.
        message: Why the run did not complete.
        wall_time: Wall time of the loop, s.
        final_q: The configuration after the last step.
        configuration_names: The log's configuration columns, in order.
        input_names: The log's (applied) input columns, in order.
    """

    log: SimulationLog
    status: str
    message: str
    wall_time: float
    final_q: FloatArray
    configuration_names: tuple[str, ...]
    input_names: tuple[str, ...]

    @property
    def t(self) -> FloatArray:
        """Times, s (steps,)."""
        return self.log["t"]

    @property
    def q(self) -> FloatArray:
        """The configuration at the start of each step (steps x nq)."""
        return self.log.block(self.configuration_names)

    @property
    def qdot(self) -> FloatArray:
        """The applied inputs (steps x nu)."""
        return self.log.block(self.input_names)

    @property
    def states(self) -> FloatArray:
        """Every configuration of the run, the final one included ((steps + 1) x nq)."""
        return np.vstack([self.q, self.final_q])


class _LogWriter:
    """A run's rows as it writes them: :data:`BLOCK_ROWS` in memory, the others in a file.

    A full block goes to a :class:`_Spilled` file once its derived columns are filled
    (``finish``).

    Each row has a side row (the laser frame's pose) that ``finish`` reads and that is not
    kept. Unwritten cells are NaN; a run never holds more than one block, nor allocates its
    whole duration up front.
    """

    def __init__(
        self, width: int, side: int, most: int, finish: Callable[[FloatArray, FloatArray], None]
    ) -> None:
        rows = min(most, BLOCK_ROWS)
        self._block = np.full((rows, width), np.nan)
        self._side = np.full((rows, side), np.nan)
        self._finish = finish
        self._used = 0
        self._spilled: _Spilled | None = None

    def next(self) -> tuple[FloatArray, FloatArray]:
        """The next row and its side row, to write into."""
        if self._used == len(self._block):
            self._finish(self._block, self._side)
            if self._spilled is None:
                self._spilled = _Spilled(self._block.shape[1])
            self._spilled.write(self._block)
            self._block.fill(np.nan)
            self._side.fill(np.nan)
            self._used = 0
        used = self._used
        self._used += 1
        return self._block[used], self._side[used]

    def log(self, columns: Sequence[str]) -> SimulationLog:
        """The log of the rows written (the last block's derived columns filled)."""
        tail, side = self._block[: self._used].copy(), self._side[: self._used]
        self._finish(tail, side)
        return SimulationLog(columns, tail, self._spilled)


BLOCK_ROWS = 4096
"""The rows of a log held in memory while it is written (41 s at 100 Hz)."""


class Simulator:
    """Runs a controller on a robot in a scene, with its sensors in the loop.

    Args:
        robot: The robot (:class:`~servoqp.robot.RobotModel`): ``prepare``, ``integrate``,
            its configuration's and inputs' names.
        sensors: What it senses.
        controller: Any :class:`~servoqp.controllers.base.Controller`.
        params: Period, duration, bounds, saturation.
        interaction: The target's ``s*`` and ``C``: with one, the log has ``e = C (s - s*)``
            and ``||s - s*||`` (the same for every law on a scene).
        footprint: The base outline for collision checks (default: the robot's, if it has one).
        links: The robot's collision geometry against the scene's obstacles: where
            ``stop_on_collision``, a touch of any link ends the run ``collided``
            (:meth:`~servoqp.robot.collision.CollisionGeometry.contact`; none: the footprint's
            check only).
    """

    def __init__(
        self,
        robot: Any,
        sensors: SensorSuite,
        controller: Controller,
        params: SimulationParameters,
        interaction: InteractionModel | None = None,
        footprint: Footprint | None = None,
        links: CollisionGeometry | None = None,
    ) -> None:
        self.robot = robot
        self.links = links
        self.sensors = sensors
        self.controller = controller
        self.params = params
        self.interaction = interaction
        if footprint is None and getattr(robot, "footprint", None) is not None:
            footprint = Footprint(robot.footprint)
        self.footprint = footprint
        base = getattr(robot, "base", None)
        if params.integrator == "euler" and base not in ("planar", "unicycle"):
            raise ConfigError(
                "simulation.integrator: euler (first order) is for a planar or unicycle base; "
                f"this robot's base is {base}."
            )
        # The loop's q and command are checked where they enter (q0, each command): the
        # integration takes them as they are.
        self._integrate: Callable[[FloatArray, FloatArray, float], FloatArray] = (
            robot.advance if params.integrator == "exact" else robot.advance_euler
        )
        self._logged = tuple(getattr(controller, "logged", ()))
        self._heading = getattr(robot, "base", None) in ("planar", "unicycle")
        self.columns = self._columns()

    @property
    def steps(self) -> int:
        """Number of control steps of a run."""
        return self.params.steps

    def _columns(self) -> tuple[str, ...]:
        """The log's columns, in order.

        ``t``; the configuration by name (on a planar or unicycle base, its heading
        ``theta`` in ``(-pi, pi]`` after it, rad); the applied inputs by name, the commanded ones
        (``<input>_cmd``), ``saturated``; with a laser, the closest obstacle's ``d, alpha,
        chi, side``, the true distance from each reference point ``d_true_<name>`` and, with a
        footprint, its ``clearance``; the law's own terms (:attr:`Controller.logged`: a
        blend's ``mu``, law (15)'s ``det_JT``, a stack's task errors); with a camera,
        ``e = C (s - s*)`` (with an interaction model), ``feature_error``, ``s``, the depths
        ``Z`` and ``visible``; ``fault`` and ``phase`` last.
        """
        inputs = list(self.robot.input_names)
        names = ["t", *self.robot.configuration_names]
        names += ["theta", *inputs] if self._heading else inputs
        names += [f"{n}_cmd" for n in inputs] + ["saturated"]
        laser = self.sensors.laser
        if laser is not None:
            names += ["d", "alpha", "chi", "side", *[f"d_true_{r}" for r in laser.references]]
            names += ["clearance"]
        names += list(self._logged)
        camera = self.sensors.camera
        if camera is not None:
            n = len(camera.points)
            if self.interaction is not None:
                names += [f"e{i}" for i in range(self.interaction.C.shape[0])]
            names += ["feature_error", *[f"s{i}" for i in range(2 * n)]]
            names += [f"Z{i}" for i in range(n)] + ["visible"]
            if self.sensors.marker is not None:
                names += ["feature_age"]
        return (*names, "fault", "phase")

    def run(
        self,
        q0: Any,
        progress: Callable[[int, int], None] | None = None,
        observer: Callable[[float, FloatArray], None] | None = None,
    ) -> SimulationResult:
        """Simulate from the configuration ``q0``.

        Args:
            q0: The initial configuration.
            progress: Called as ``progress(step, steps)`` every 100 steps.
            observer: Called as ``observer(t, q)`` at every step (a live viewer).
        """
        q = self.robot.prepare(np.array(q0, dtype=np.float64))
        p = self.params
        steps = p.steps
        # each row's side row: the laser frame's planar pose (for the true distances)
        writer = _LogWriter(len(self.columns), 3, steps, self._derive)
        laser = self.sensors.laser
        links = self.links
        reference = getattr(self.controller, "distance_reference", None)
        all_obstacles = bool(getattr(self.controller, "uses_all_obstacles", False))
        reach = float(getattr(self.controller, "obstacle_reach", math.inf))
        nu = len(self.robot.input_names)
        self.controller.reset()
        self.sensors.reset()
        status, message, failures = "completed", "", 0
        hold = math.exp(-p.dt / p.hold_time_constant)
        previous = np.zeros(nu)  # the applied command of the step before (at rest at first)
        faults: dict[str, int] = {}
        fault, missing = "", 0  # the last step's fault, and how many steps in a row
        checks: deque[tuple[int, FloatArray, float]] = deque()  # (step, q, error) for stalls
        start = time.perf_counter()
        rows = 0
        for k in range(steps):
            t = k * p.dt
            measurements = self.sensors.measure(q, t, reference, all_obstacles, reach)
            fault = measurements.fault or self._not_finite(measurements)
            if fault:  # no data: the controller is not asked; the command holds and decays
                if fault != measurements.fault:
                    measurements = measurements._replace(fault=fault)
                faults[fault] = faults.get(fault, 0) + 1
                missing = missing + 1
                command = Command(qdot=previous * hold, phase="fault")
            else:
                missing = 0
                try:
                    command = self.controller.step(measurements)
                    if len(command.qdot) != nu:
                        raise ControlError(
                            f"{self.controller.name}: a command of {len(command.qdot)} inputs; "
                            f"the robot has {nu} ({', '.join(self.robot.input_names)})."
                        )
                    if not all_finite(command.qdot):
                        raise ControlError(
                            f"{self.controller.name}: non-finite command {command.qdot}."
                        )
                except ControlError as exc:
                    status, message = "control_error", f"t = {t:.2f} s: {exc}"
                    command = Command(qdot=np.zeros(nu), phase="stopped")
            applied = (
                command.qdot if p.bounds is None else p.bounds.saturate(command.qdot, p.saturation)
            )
            if p.rate_limits is not None:  # each input moves at most limit * dt from the last
                step = p.rate_limits * p.dt
                applied = np.clip(applied, previous - step, previous + step)
            previous = applied
            row, frame = writer.next()
            clearance = self._fill(row, t, q, measurements, command, applied)
            if laser is not None:
                frame[:] = laser.robot.planar_pose(q, laser.frame)
            rows = k + 1
            if command.unevaluable and status == "completed":  # a task could do nothing
                status, message = "task_unevaluable", f"t = {t:.2f} s: {command.unevaluable}."
            if command.failure:
                failures += 1
                if failures == 1:
                    message = f"t = {t:.2f} s: {command.failure}"
                if p.stop_on_failure:
                    status = "solver_failed"
            if status != "completed":
                break
            if p.stop_on_collision and clearance <= 0.0:  # NaN: no footprint
                status, message = "collided", f"t = {t:.2f} s: the base touches an obstacle."
                break
            if p.stop_on_collision and links is not None:
                touching = links.contact(q)
                if touching is not None:
                    link, obstacle = links.pair_names(touching)
                    status, message = "collided", f"t = {t:.2f} s: {link} touches {obstacle}."
                    break
            if p.stall_window is not None and k % STALL_CHECK == 0:
                stalled = self._stalled(k, q, measurements, command, checks)
                if stalled:
                    status, message = "stalled", f"t = {t:.2f} s: {stalled}"
                    break
            q = self._integrate(q, applied, p.dt)
            if observer is not None:
                observer(t + p.dt, q)
            if progress is not None and k % 100 == 0:
                progress(k, steps)
        wall = time.perf_counter() - start
        if failures and status == "completed":
            status = "solver_failed"
            message = f"{failures} failed steps (commanded zero), the first at {message}"
        if faults:
            kinds = ", ".join(f"{kind}: {n}" for kind, n in faults.items())
            total = sum(faults.values())
            held = f"{total} steps without data ({kinds}): the command held and decayed"
            stopped = missing * p.dt >= STOPPED_FOR * p.hold_time_constant
            if stopped and status == "completed":  # the data had not returned at the end
                status = "sensor_fault"
                since = (rows - missing) * p.dt
                message = f"t = {since:.2f} s: {fault}, to the end; {held}"
            else:
                message = f"{message}; {held}" if message else held
        log = writer.log(self.columns)
        if status == "completed" and "visible" in log:  # as a campaign judges it: target_lost
            out = np.flatnonzero(log["visible"] != 1.0)
            if out.size:
                status = "target_lost"
                what = "was never in" if out.size == rows else "left"
                message = (
                    f"t = {float(log['t'][out[0]]):.2f} s: the target {what} the camera's image "
                    f"({out.size} of {rows} steps out of view)"
                    + (f"; {message}" if message else "")
                )
        if progress is not None:
            progress(steps, steps)
        if status != "completed":
            logger.warning("simulation stopped: %s", message)
        return SimulationResult(
            log, status, message, wall, q,
            tuple(self.robot.configuration_names), tuple(self.robot.input_names),
        )  # fmt: skip

    def _error(self, measurements: Measurements, command: Command) -> float:
        """The run's error: ``||s - s*||`` with a camera on a target, else the task errors."""
        if self.interaction is not None and len(measurements.s):
            offset = measurements.s - self.interaction.s_star
            return math.sqrt(float(offset @ offset))
        values = [
            command.diagnostics.get(name, math.nan)
            for name in self._logged
            if name.startswith("e_")
        ]
        return float(sum(values)) if values else math.nan

    def _stalled(
        self,
        k: int,
        q: FloatArray,
        measurements: Measurements,
        command: Command,
        checks: deque[tuple[int, FloatArray, float]],
    ) -> str:
        """Why the run is stalled at step ``k`` (empty if it is not): see the parameters."""
        p = self.params
        assert p.stall_window is not None
        error = self._error(measurements, command)
        checks.append((k, q.copy(), error))
        window = round(p.stall_window / p.dt)
        while len(checks) > 1 and checks[1][0] <= k - window:
            checks.popleft()
        then, q_then, error_then = checks[0]
        if k - then < window or not math.isfinite(error) or error <= p.stall_error:
            return ""
        if error_then - error < STALL_PROGRESS * error_then:  # no progress: has it moved?
            start, end = self.robot.base_pose(q_then), self.robot.base_pose(q)
            if start is not None and end is not None:
                moved, what = math.hypot(end[0] - start[0], end[1] - start[1]), "the base moved"
            else:
                moved, what = float(np.max(np.abs(q - q_then))), "no coordinate moved more than"
            if moved < p.stall_motion:
                return (
                    f"no progress for {p.stall_window:g} s: the error went from {error_then:.3g}"
                    f" to {error:.3g} (above {p.stall_error:g}) and {what} {moved:.2g}: a "
                    "deadlock"
                )
        return ""

    def _not_finite(self, measurements: Measurements) -> str:
        """:data:`NOT_FINITE` where the configuration or the image features hold NaN or inf."""
        if not all_finite(measurements.q):
            return NOT_FINITE
        if self.sensors.camera is not None and not all_finite(measurements.s):
            return NOT_FINITE
        return ""

    def _fill(
        self,
        row: FloatArray,
        t: float,
        q: FloatArray,
        measurements: Measurements,
        command: Command,
        applied: FloatArray,
    ) -> float:
        """Write the measured and commanded part of a log row; returns the clearance.

        The columns derived from these (``e``, ``feature_error``, ``saturated`` and the
        true distances) are filled for the whole log by :meth:`_derive`; the footprint's
        clearance is computed here, since a collision ends the run.
        """
        nan = math.nan
        values = [t, *q.tolist()]
        if self._heading:
            values.append(math.atan2(q[3], q[2]))
        values += [*applied.tolist(), *command.qdot.tolist(), nan]
        clearance = nan
        laser = self.sensors.laser
        if laser is not None:
            obstacle = measurements.obstacle
            if isinstance(obstacle, ObstacleMeasurement):
                values += [obstacle.d, obstacle.alpha, obstacle.chi, float(obstacle.side)]
            else:
                values += [nan, nan, nan, nan]
            obstacles = self.sensors.obstacles
            if obstacles and self.footprint is not None:
                x, y, theta = self.robot.base_pose(q)
                clearance = self.footprint.least_clearance(x, y, theta, obstacles)
            values += [nan] * len(laser.references) + [clearance]
        diagnostics = command.diagnostics
        if type(diagnostics) is Diagnostics and diagnostics.names == self._logged:
            values += diagnostics.row  # in the log's order already: one copy
        else:
            values += [diagnostics.get(name, nan) for name in self._logged]
        camera = self.sensors.camera
        if camera is not None:
            if self.interaction is not None:
                values += [nan] * self.interaction.C.shape[0]
            n = len(camera.points)
            s = measurements.s if len(measurements.s) else np.full(2 * n, nan)
            depths = measurements.depths if len(measurements.depths) else np.full(n, nan)
            values += [nan, *s.tolist(), *depths.tolist(), float(measurements.visible)]
            if self.sensors.marker is not None:
                values.append(measurements.feature_age)
        values.append(_FAULT_CODES.get(measurements.fault, 0.0))
        values.append(_PHASE_CODES.get(command.phase, 0.0))
        row[:] = values
        return clearance

    def _derive(self, data: FloatArray, frames: FloatArray) -> None:
        """Fill the derived columns of rows of the log in place (each row's from its own)."""
        c = {name: i for i, name in enumerate(self.columns)}
        inputs = list(self.robot.input_names)
        applied = data[:, [c[n] for n in inputs]]
        commanded = data[:, [c[f"{n}_cmd"] for n in inputs]]
        data[:, c["saturated"]] = np.any(applied != commanded, axis=1)
        camera = self.sensors.camera
        if camera is not None and self.interaction is not None:
            n = len(camera.points)
            error = data[:, c["s0"] : c[f"s{2 * n - 1}"] + 1] - self.interaction.s_star
            rows = self.interaction.C.shape[0]
            data[:, c["e0"] : c[f"e{rows - 1}"] + 1] = error @ self.interaction.C.T
            data[:, c["feature_error"]] = np.linalg.norm(error, axis=1)
        laser = self.sensors.laser
        obstacles = self.sensors.obstacles
        if laser is not None and obstacles and len(data):
            x, y, yaw = frames[:, 0], frames[:, 1], frames[:, 2]
            cos, sin = np.cos(yaw), np.sin(yaw)
            for name, (px, py) in laser.references.items():
                points = np.column_stack((x + cos * px - sin * py, y + sin * px + cos * py))
                data[:, c[f"d_true_{name}"]] = np.min(
                    [o.distances(points) for o in obstacles], axis=0
                )
