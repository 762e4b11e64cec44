"""Task functions (Samson) and their QP form.

A task has an error ``e(q, t)`` (k,) and a Jacobian ``J`` (k x nu) over the robot's inputs,
and optionally a feedforward ``de/dt`` at fixed ``q``. Regulating it as ``edot = -gain e`` asks
for ``J qdot = -gain e - de/dt``; as a QP cost that is

    weight * || J qdot + gain e + de/dt ||^2 / 2
        =  1/2 qdot^T (weight J^T J) qdot + (weight J^T (gain e + de/dt))^T qdot + const.

A task implements :meth:`Task.evaluate`; the base class turns it into an :class:`Objective` or
an :class:`Equality`. Tasks never import a solver.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from typing import Any, NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError, ControlError
from servoqp.robot import RobotModel
from servoqp.robot.kinematics import REDUCED_SIGNS
from servoqp.robot.paper_shape import REDUCED_TWIST_ROWS
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.terms import Equality, Objective

ENVELOPE_ROLES: dict[str, str] = {
    "d+": "d+",
    "d0": "d0",
    "d-": "d-",
    "d_influence": "d+",
    "d_security": "d0",
    "d_start": "d+",
    "d_end": "d0",
    "d_follow": "d_follow",
}
"""What each envelope's name stands for: the paper's ``d+`` (where an avoidance starts acting),
``d0`` (the distance kept) and ``d-`` (where the avoidance is fully on), or the detour's
``d_follow``. An envelope is named by the key the user wrote (the paper laws' ``d+``, ``d0``,
``d-``; a damper's ``d_influence`` and ``d_security``; a blend's ``d_start`` and ``d_end``), and
drawn by its role."""


def envelope_role(name: str) -> str:
    """The role of the envelope ``name`` (:data:`ENVELOPE_ROLES`); its own name if unknown."""
    return ENVELOPE_ROLES.get(name, name)


class ControlContext:
    """What tasks read at one control step, and what is computed once for all of them.

    Build it from the sensors' measurements, ``ControlContext(robot, measurements)``, or
    from a configuration alone, ``ControlContext.at(robot, q)``.

    Args:
        robot: The robot model (:class:`~servoqp.robot.RobotModel`, or a model of your own
            with its :class:`~servoqp.robot.Kinematics`).
        measurements: Joint angles, image features, obstacles, or ``None`` when only the
            configuration is known.
        q: The configuration, when there are no measurements (checked by :meth:`at`).
        t: Time, s, when there are no measurements.

    Attributes:
        q: The configuration (from ``measurements`` when they are given).
        t: Time, s.
    """

    __slots__ = ("_cache", "_views", "measurements", "q", "robot", "t")

    def __init__(
        self,
        robot: RobotModel,
        measurements: Measurements | None = None,
        q: FloatArray | None = None,
        t: float = 0.0,
    ) -> None:
        self.robot = robot
        self.measurements = measurements
        if measurements is not None:
            self.q: FloatArray = measurements.q
            self.t = measurements.t
        else:
            self.q = np.zeros(0) if q is None else q
            self.t = t
        self._cache: dict[Any, Any] = {}
        self._views: dict[Task, TaskRows] = _NO_VIEWS

    def provide(self, views: dict[Task, TaskRows]) -> None:
        """Hand the tasks of a compiled stack their views (:meth:`Task.write` fills them)."""
        self._views = views

    @classmethod
    def at(cls, robot: RobotModel, q: Any, t: float = 0.0) -> ControlContext:
        """A context from the configuration alone (no camera, no laser).

        Raises:
            StateError: if ``q`` is not a configuration of ``robot``.
        """
        return cls(robot, None, robot.prepare(q), float(t))

    @property
    def nu(self) -> int:
        """Number of inputs."""
        return self.robot.nu

    @property
    def sensed(self) -> Measurements:
        """The sensor measurements.

        Raises:
            ControlError: when the context was built from a configuration alone.
        """
        if self.measurements is None:
            raise ControlError(
                "this task reads the camera or the laser: build the context from measurements, "
                "ControlContext(robot, measurements)."
            )
        return self.measurements

    def value_of(self, task: Task) -> TaskValue:
        """``task.evaluate(self)``, computed once per step; idle while its ``during`` is.

        A task whose ``during`` is idle is not evaluated (its size read once, at the first such
        step): idle, with as many rows of zeros.

        Keyed by the task object itself (not its ``id``), which the cache keeps alive, so that
        a context is never confused by a new task at a recycled address.
        """
        value: TaskValue | None = self._cache.get(task)
        if value is None:
            if task.during is not None and not self.value_of(task.during).active:
                if task._idle_rows is None:  # its size, read once
                    size = task.row_count(self.nu)
                    task._idle_rows = len(task.evaluate(self).e) if size is None else size
                value = TaskValue.inactive(task._idle_rows, self.nu)
            else:
                views = self._views.get(task)
                value = task.evaluate(self) if views is None else task.write(self, views)
            self._cache[task] = value
        return value

    def interaction_matrix(self, interaction: InteractionModel) -> FloatArray:
        """``interaction.L_red`` at the measured features and depths, computed once per step.

        (The visual task and a pan centring on the same target read the same matrix.) Keyed by
        the model's ``id``: the tasks that hold it keep it alive for the context's step.
        """
        key = ("L_red", id(interaction))
        matrix: FloatArray | None = self._cache.get(key)
        if matrix is None:
            m = self.sensed
            matrix = self._cache[key] = interaction.L_red(m.s, m.depths)
        return matrix

    def camera_jacobian(self, frame: str | None = None, axes: str = "paper") -> FloatArray:
        """``J_arm`` (3 x nu) at the measured state, computed once per step.

        The rows ``V_x, V_z, Omega_y`` of the camera's twist in the paper's camera axes (x left,
        y up, z forward: ``T_red`` of the paper) over the inputs: of a camera ``frame`` whose
        own axes are ``axes`` (``paper`` or ``opencv``), or (``frame=None``) of the camera the
        robot's description names (:attr:`~servoqp.robot.RobotModel.named_frames`), in its
        axes.

        Raises:
            ControlError: ``frame=None`` on a robot whose description names no camera.
        """
        if frame is None:
            frame = getattr(self.robot, "named_frames", {}).get("camera")
            if frame is None:
                raise ControlError(
                    "this task reads a camera: name its frame (the scenario's "
                    "sensors.camera.frame)."
                )
            axes = self.robot.camera_axes
        key = ("J_arm", frame, axes)
        if key not in self._cache:
            reduced = self.robot.frame_jacobian_rows(self.q, frame, REDUCED_TWIST_ROWS)
            if axes != "paper":  # the paper's axes: the rows as they are
                reduced = REDUCED_SIGNS[axes][:, None] * reduced
            self._cache[key] = reduced
        return np.asarray(self._cache[key])


class TaskRows(NamedTuple):
    """The views a task writes one step into, in place (:meth:`Task.write`).

    Attributes:
        J: The task's Jacobian rows (k x nu); for a task of weight 1 in a compiled stack, its
            rows of the QP's matrix itself.
        e: Its error (k,).
    """

    J: FloatArray
    e: FloatArray

    @classmethod
    def new(cls, size: int, nu: int) -> TaskRows:
        """Fresh views of ``size`` rows (what :meth:`Task.evaluate` of an in-place task fills)."""
        return cls(np.zeros((size, nu)), np.zeros(size))


_NO_VIEWS: dict[Any, TaskRows] = {}
"""A context's views when no compiled stack gave it any (never written to)."""


class TaskValue(NamedTuple):
    """A task at one instant (an immutable record, cheap to build at every step).

    Attributes:
        e: Error (k,), in the task's units.
        J: Jacobian (k x nu): ``edot = J qdot + de/dt``.
        feedforward: ``de/dt`` at fixed ``q`` (k,); ``None`` for a fixed target (zero).
        active: False when the task contributes nothing now: idle (no obstacle in range, a
            detour not engaged) or, with a :attr:`reason`, unevaluable.
        reason: Why the task cannot be evaluated now (a camera point behind the camera), empty
            when it can or is only idle. A run ends with status ``task_unevaluable`` on it,
            and ``check`` refuses a scenario whose task has one at the start.
    """

    e: FloatArray
    J: FloatArray
    feedforward: FloatArray | None = None
    active: bool = True
    reason: str = ""

    def rate(self) -> FloatArray:
        """``de/dt`` at fixed ``q`` as a vector (zeros for a fixed target)."""
        return np.zeros(len(self.e)) if self.feedforward is None else self.feedforward

    @classmethod
    def of(cls, e: Any, J: Any, feedforward: Any = None) -> TaskValue:
        """Build a value from array-likes (a scalar error is a 1-row task)."""
        e_arr = np.atleast_1d(np.asarray(e, dtype=np.float64))
        J_arr = np.atleast_2d(np.asarray(J, dtype=np.float64))
        if feedforward is None:
            return cls(e_arr, J_arr)
        return cls(e_arr, J_arr, np.atleast_1d(np.asarray(feedforward, dtype=np.float64)))

    @classmethod
    def inactive(cls, size: int, nu: int) -> TaskValue:
        """A task that contributes nothing this step (idle: nothing to do)."""
        return cls(np.zeros(size), np.zeros((size, nu)), active=False)

    @classmethod
    def unevaluable(cls, size: int, nu: int, reason: str) -> TaskValue:
        """A task that cannot be evaluated this step, and why (it contributes nothing)."""
        return cls(np.zeros(size), np.zeros((size, nu)), active=False, reason=reason)


class Task(ABC):
    """Base class of every task.

    Args:
        gain: ``lambda`` of ``edot = -lambda e``, 1/s (> 0).
        weight: Weight of the task's cost in a weighted QP (> 0).
        priority: Level in a strict hierarchy, 0 the highest.
        name: A label for results and logs (default: the registered type name).
        during: Live only while this other task is active (``None``: always): the level below
            a :class:`~servoqp.tasks.DetourTask` that keeps the target centred only while the
            detour goes round. Read through :meth:`ControlContext.value_of`, which does not
            evaluate the task while that one is idle.
    """

    type_name = "task"
    """Set by the registry decorator."""

    all_obstacles = False
    """Whether the task reads every obstacle the laser sees (``Measurements.obstacles``), not
    only the closest: its controller then asks the laser for them all."""

    obstacle_reach = math.inf
    """With :attr:`all_obstacles`: the farthest obstacle the task reads, m (``d`` below it). The
    laser gives its controller no record of an obstacle farther than every task's and
    constraint's reach (the closest one always); ``inf``: any."""

    is_task_function = True
    """Whether ``J`` is the derivative of ``e`` over the inputs (False for a velocity target such
    as :class:`~servoqp.tasks.gradient.GradientTask`, whose ``J`` selects the inputs)."""

    def __init__(
        self,
        *,
        gain: float = 1.0,
        weight: float = 1.0,
        priority: int = 0,
        name: str | None = None,
        during: Task | None = None,
    ) -> None:
        if not gain > 0.0:
            raise ConfigError(f"{type(self).__name__}: gain must be > 0 (1/s), got {gain}.")
        if not weight > 0.0:
            raise ConfigError(f"{type(self).__name__}: weight must be > 0, got {weight}.")
        if int(priority) != priority or priority < 0:
            raise ConfigError(f"{type(self).__name__}: priority must be an integer >= 0.")
        self.gain = float(gain)
        self.weight = float(weight)
        self.priority = int(priority)
        self.name = name if name is not None else self.type_name
        if during is self:
            raise ConfigError(f"task '{self.name}': during names the task itself.")
        self.during = during
        self._idle_rows: int | None = None  # the rows of a gated task, once read

    @property
    def envelopes(self) -> dict[str, float]:
        """The distances to the obstacles the task acts at, m, by the name its user wrote.

        (``d0``, ``d_start``, ...; :data:`ENVELOPE_ROLES` says what each stands for.)
        """
        return {}

    def reset(self) -> None:  # noqa: B027 (most tasks have no memory: nothing to forget)
        """Back to the start of a run (a task with a memory forgets it; most have none)."""

    @abstractmethod
    def evaluate(self, context: ControlContext) -> TaskValue:
        """The error, Jacobian and feedforward at this step."""

    def row_count(self, nu: int) -> int | None:
        """How many rows the task has on a robot of ``nu`` inputs; ``None``: its first value's.

        A compiled stack (:mod:`servoqp.qp.compiled`) places the task's rows by it, once.
        """
        return None

    def write(self, context: ControlContext, rows: TaskRows) -> TaskValue:
        """This step's value, written into ``rows`` where the task can (the in-place form).

        The default is the easy way: :meth:`evaluate`, a new value, which the stack then
        copies into its place. An in-place task writes ``J`` and ``e`` into ``rows`` (of
        :meth:`row_count` rows) and returns a value made of them, ``TaskValue(rows.e,
        rows.J)``; its :meth:`evaluate` is then ``write(context, TaskRows.new(k, nu))``.
        """
        return self.evaluate(context)

    def target_rate(self, value: TaskValue) -> FloatArray:
        """``J qdot`` this task asks for: ``-gain e - de/dt``."""
        return -self.residual(value)

    def residual(self, value: TaskValue) -> FloatArray:
        """``gain e + de/dt``: the cost's residual is ``J qdot + residual``."""
        if value.feedforward is None:
            return self.gain * value.e
        return self.gain * value.e + value.feedforward

    def objective(self, context: ControlContext) -> Objective:
        """``weight ||J qdot + gain e + de/dt||^2 / 2`` as ``(H, c)``."""
        value = context.value_of(self)
        if not value.active:
            return Objective.zero(context.nu)
        return Objective(
            self.weight * value.J.T @ value.J, self.weight * value.J.T @ self.residual(value)
        )

    def equality(self, context: ControlContext) -> Equality:
        """``J qdot = -gain e - de/dt`` as rows ``A x = b`` (none when inactive)."""
        value = context.value_of(self)
        if not value.active:
            return Equality(np.zeros((0, context.nu)), np.zeros(0))
        return Equality(value.J, self.target_rate(value))
