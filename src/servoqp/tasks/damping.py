"""Damping: ``||u||^2`` as a task, the velocity target zero."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("damping")
class DampingTask(Task):
    """``J = I``, ``e = 0``: asks for ``u = 0``, a cost ``weight ||u||^2 / 2`` in a weighted QP.

    At the bottom of a hierarchy it picks the smallest input among those the levels above leave
    equally good; in a weighted QP it regularises the solution near singularities (the
    damped least squares). Not a task function (``J`` is not the derivative of ``e``).

    Args:
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    is_task_function = False

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._value: TaskValue | None = None

    def evaluate(self, context: ControlContext) -> TaskValue:
        """Zeros and the identity (built once per input size)."""
        if self._value is None or self._value.J.shape[1] != context.nu:
            self._value = TaskValue(np.zeros(context.nu), np.eye(context.nu))
        return self._value
