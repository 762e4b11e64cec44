"""Posture task: every joint below the root towards a reference configuration."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("posture")
class PostureTask(Task):
    """``e = q ⊖ q_ref`` on every joint below the root (rad or m), ``J`` their input rows.

    A floating or wheeled base is not part of the posture: on the paper robot the task is
    ``(q1 - q1_ref, q5 - q5_ref)`` and leaves ``v`` and ``omega`` free; on a free-flyer it
    leaves the base's six velocities free. Driving ``edot = -gain e`` moves every joint
    exponentially to its reference (the sign is the one of every task here, ``e = current -
    desired``).

    Args:
        target: A configuration of the robot (``nq``); only its joint coordinates are read.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(self, target: Any, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.target = np.array(target, dtype=np.float64)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``q ⊖ q_ref`` and the joints' rows."""
        error, jacobian = context.robot.posture_error(context.q, self.target)
        return TaskValue(error, jacobian)
