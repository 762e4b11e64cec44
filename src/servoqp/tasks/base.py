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

from abc import ABC, abstractmethod
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.controllers.base import Measurements
from servoqp.exceptions import ConfigError
from servoqp.qp.types import Equality, Objective
from servoqp.robot import MobileManipulator


@dataclass
class ControlContext:
    """What tasks read at one control step, and what is computed once for all of them.

    Attributes:
        robot: The robot.
        measurements: Joint angles, image features, the closest obstacle.
    """

    robot: MobileManipulator
    measurements: Measurements
    _cache: dict[Any, Any] = field(default_factory=dict, repr=False)

    @property
    def nu(self) -> int:
        """Number of inputs."""
        return self.robot.nu

    def value_of(self, task: Task) -> TaskValue:
        """``task.evaluate(self)``, computed once per step.

        Keyed by the task object itself (not its ``id``), which the cache keeps alive, so that
        a context is never confused by a new task at a recycled address.
        """
        if task not in self._cache:
            self._cache[task] = task.evaluate(self)
        value: TaskValue = self._cache[task]
        return value

    def camera_jacobian(self) -> FloatArray:
        """``J_arm`` (3 x 4) at the measured state, computed once per step."""
        if "J_arm" not in self._cache:
            self._cache["J_arm"] = self.robot.camera_jacobian(self.measurements.q)
        return np.asarray(self._cache["J_arm"])


@dataclass(frozen=True)
class TaskValue:
    """A task at one instant.

    Attributes:
        e: Error (k,), in the task's units.
        J: Jacobian (k x nu): ``edot = J qdot + de/dt``.
        feedforward: ``de/dt`` at fixed ``q`` (k,); zeros for a fixed target.
        active: False when the task cannot be evaluated now (e.g. no obstacle in range); an
            inactive task contributes nothing.
    """

    e: FloatArray
    J: FloatArray
    feedforward: FloatArray
    active: bool = True

    @classmethod
    def of(cls, e: Any, J: Any, feedforward: Any = None) -> TaskValue:
        """Build a value from array-likes (a scalar error is a 1-row task)."""
        e_arr = np.atleast_1d(np.asarray(e, dtype=np.float64))
        J_arr = np.atleast_2d(np.asarray(J, dtype=np.float64))
        ff = np.zeros_like(e_arr) if feedforward is None else np.atleast_1d(feedforward)
        return cls(e_arr, J_arr, np.asarray(ff, dtype=np.float64))

    @classmethod
    def inactive(cls, size: int, nu: int) -> TaskValue:
        """A task that contributes nothing this step."""
        return cls(np.zeros(size), np.zeros((size, nu)), np.zeros(size), active=False)


class Task(ABC):
    """Base class of every task.

    Args:
        gain: ``lambda`` of ``edot = -lambda e``, 1/s (> 0).
        weight: Weight of the task's cost in a weighted QP (> 0).
        priority: Level in a strict hierarchy, 0 the highest.
        name: A label for results and logs (default: the registered type name).
    """

    type_name = "task"
    """Set by the registry decorator."""

    is_task_function = True
    """Whether ``J`` is the derivative of ``e`` over the inputs (False for a velocity target such
    as :class:`~servoqp.tasks.gradient.GradientTask`, whose ``J`` selects the inputs)."""

    def __init__(
        self, *, gain: float = 1.0, weight: float = 1.0, priority: int = 0, name: str | None = None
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

    @abstractmethod
    def evaluate(self, context: ControlContext) -> TaskValue:
        """The error, Jacobian and feedforward at this step."""

    def target_rate(self, value: TaskValue) -> FloatArray:
        """``J qdot`` this task asks for: ``-gain e - de/dt``."""
        return np.asarray(-self.gain * value.e - value.feedforward)

    def objective(self, context: ControlContext) -> Objective:
        """``weight ||J qdot + gain e + de/dt||^2 / 2`` as ``(H, c)``."""
        value = context.value_of(self)
        if not value.active:
            return Objective.zero(context.nu)
        residual = -self.target_rate(value)
        return Objective(self.weight * value.J.T @ value.J, self.weight * value.J.T @ residual)

    def equality(self, context: ControlContext) -> Equality:
        """``J qdot = -gain e - de/dt`` as rows ``A x = b`` (none when inactive)."""
        value = context.value_of(self)
        if not value.active:
            return Equality(np.zeros((0, context.nu)), np.zeros(0))
        return Equality(value.J, self.target_rate(value))
