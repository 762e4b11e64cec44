"""Gradient task: ``qdot -> -gain * beta * g`` (the secondary term of the redundancy formalism)."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("gradient")
class GradientTask(Task):
    """``e = beta g(q)`` with ``J = I``: asks for ``qdot = -gain beta g``, the descent of a cost.

    Put under a task ``W``, it yields the redundancy formalism's secondary term
    ``-gain beta (I - W^+ W) g`` of (16).

    Args:
        gradient: ``g(context)``, the gradient of the cost over the inputs (4,).
        beta: Its weight, > 0.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    is_task_function = False

    def __init__(
        self, gradient: Callable[[ControlContext], FloatArray], beta: float = 1.0, **kwargs: Any
    ) -> None:
        super().__init__(**kwargs)
        self.gradient = gradient
        self.beta = float(beta)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``beta g`` and the identity."""
        return TaskValue.of(self.beta * np.asarray(self.gradient(context)), np.eye(context.nu))
