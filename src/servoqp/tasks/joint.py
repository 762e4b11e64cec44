"""Joint task: ``e = q_j - q_j*`` for one controlled joint (``q5 - q5*`` of (10))."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.exceptions import ConfigError
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS

_JOINTS = {"q1": (3, 2), "q5": (4, 3)}  # joint -> (state index, input index)


@TASKS.register("joint")
class JointTask(Task):
    """``e = q_j - target`` (rad), ``J`` the unit row of ``q_j``'s input (``J_q5`` of (11)).

    Args:
        joint: ``q1`` or ``q5``.
        target: Desired angle, rad.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name`` (:class:`Task`).
    """

    def __init__(self, joint: str, target: float, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if joint not in _JOINTS:
            raise ConfigError(
                f"joint task: joint must be one of {sorted(_JOINTS)}, got {joint!r}."
            )
        self.joint = joint
        self.target = float(target)
        self._state_index, input_index = _JOINTS[joint]
        self._row = np.zeros((1, 4))
        self._row[0, input_index] = 1.0
        self._row.flags.writeable = False

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``q_j - target`` and its unit row."""
        return TaskValue(np.array([context.q[self._state_index] - self.target]), self._row)
