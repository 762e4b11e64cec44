"""Tasks made of tasks: a stack, and a blend ``mu(d)`` of two (eq. (14), with ``J_mu``)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from servoqp.blending import Smoothstep
from servoqp.exceptions import ConfigError
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("stack")
class StackedTask(Task):
    """Several tasks as one: errors and Jacobians stacked (``e_VS = [e; q5 - q5*]`` of (10)).

    The stack is inactive as soon as one of its tasks is.

    Args:
        tasks: The tasks, in order.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`);
            the tasks' own gains are not used.
    """

    def __init__(self, tasks: Sequence[Task], **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if not tasks:
            raise ConfigError("stack task: needs at least one task.")
        self.tasks = list(tasks)

    @property
    def envelopes(self) -> dict[str, float]:
        """Its tasks' envelopes (the first task's where two name the same)."""
        found: dict[str, float] = {}
        for task in self.tasks:
            found = task.envelopes | found
        return found

    def evaluate(self, context: ControlContext) -> TaskValue:
        """The stacked values."""
        values = [task.evaluate(context) for task in self.tasks]
        stacked = TaskValue(
            np.concatenate([v.e for v in values]),
            np.vstack([v.J for v in values]),
            None
            if all(v.feedforward is None for v in values)
            else np.concatenate([v.rate() for v in values]),
        )
        if not all(v.active for v in values):
            reason = next((v.reason for v in values if v.reason), "")
            if reason:
                return TaskValue.unevaluable(len(stacked.e), context.nu, reason)
            return TaskValue.inactive(len(stacked.e), context.nu)
        return stacked


@TASKS.register("blend", needs=("laser",))
class BlendedTask(Task):
    """``e = (1 - mu(d)) e_a + mu(d) e_b`` and its exact Jacobian (eq. (14) and (15)).

    ``J = (1 - mu) J_a + mu J_b + (e_b - e_a) J_mu``, ``J_mu = mu'(d) J_d``, with ``d`` and ``J_d``
    from the laser. ``mu`` rises from 0 at ``d_start`` to 1 at ``d_end`` with a continuous
    derivative. With no obstacle in range ``mu = 0`` and the blend is task ``a``.

    Args:
        task_a: The task far from obstacles (``e_VS``).
        task_b: The task near them (``e_AV``); same size as ``task_a``.
        d_start: ``mu = 0`` beyond, m (``d+`` in law (15)).
        d_end: ``mu = 1`` below, m (``d0`` in law (15)).
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(
        self, task_a: Task, task_b: Task, d_start: float, d_end: float, **kwargs: Any
    ) -> None:
        super().__init__(**kwargs)
        self.task_a, self.task_b = task_a, task_b
        self.mu_of_d = Smoothstep(d_start, d_end)
        self.d_start, self.d_end = float(d_start), float(d_end)

    @property
    def envelopes(self) -> dict[str, float]:
        """``d_start`` where ``mu`` starts rising, ``d_end`` where it reaches 1, and its tasks'."""
        return (
            self.task_b.envelopes
            | self.task_a.envelopes
            | {"d_start": self.d_start, "d_end": self.d_end}
        )

    def mu(self, context: ControlContext) -> float:
        """``mu(d)`` at this step (0 with no obstacle)."""
        obstacle = context.sensed.obstacle
        return self.mu_of_d(obstacle.d) if isinstance(obstacle, ObstacleMeasurement) else 0.0

    def evaluate(self, context: ControlContext) -> TaskValue:
        """(14) and the matrix of (15)."""
        a = self.task_a.evaluate(context)
        obstacle = context.sensed.obstacle
        if not isinstance(obstacle, ObstacleMeasurement):
            return a
        b = self.task_b.evaluate(context)
        for value in (a, b):
            if value.reason:  # either cannot be evaluated: nor can the blend
                return TaskValue.unevaluable(len(value.e), context.nu, value.reason)
        if a.e.shape != b.e.shape:
            raise ConfigError(
                f"blend task: both tasks must have the same size, got {a.e.size} and {b.e.size}."
            )
        mu = self.mu_of_d(obstacle.d)
        J_mu = self.mu_of_d.derivative(obstacle.d) * obstacle.distance_jacobian()
        return TaskValue(
            (1.0 - mu) * a.e + mu * b.e,
            (1.0 - mu) * a.J + mu * b.J + np.outer(b.e - a.e, J_mu),
            None
            if a.feedforward is None and b.feedforward is None
            else (1.0 - mu) * a.rate() + mu * b.rate(),
        )
