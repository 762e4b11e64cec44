"""Joint task: ``e = q_j - q_j*`` for one joint of any robot (``q5 - q5*`` of (10))."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.exceptions import ConfigError
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("joint", needs=("joint",))
class JointTask(Task):
    """``e = q_j - target`` (rad or m), ``J`` the unit row of ``q_j``'s input (``J_q5`` of (11)).

    Args:
        joint: A revolute or prismatic joint of the robot, by name: on the paper robot ``q1``
            or ``q5`` (or their URDF names), on any other robot a joint of its URDF.
        target: Desired position, rad or m.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).

    The joint is looked up on the robot of the first context it is evaluated in
    (``robot.joint_input``); an unknown name is refused there, with a "did you mean".
    """

    def __init__(self, joint: str, target: float, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if not isinstance(joint, str) or not joint:
            raise ConfigError(f"joint task: joint must be a joint's name, got {joint!r}.")
        self.joint = joint
        self.target = float(target)
        self._robot: object | None = None
        self._state_index = 0
        self._row = np.zeros((1, 0))

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``q_j - target`` and its unit row."""
        if context.robot is not self._robot:
            state_index, input_index = context.robot.joint_input(self.joint)
            row = np.zeros((1, context.nu))
            row[0, input_index] = 1.0
            row.flags.writeable = False
            self._state_index, self._row, self._robot = state_index, row, context.robot
        return TaskValue(np.array([context.q[self._state_index] - self.target]), self._row)
