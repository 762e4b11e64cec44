"""The visual positioning task (2): ``e = C (s - s*)``, ``J = C L_red J_arm``."""

from __future__ import annotations

from typing import Any

from servoqp.sensors.visual import InteractionModel
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("visual_points")
class VisualPointsTask(Task):
    """Task (2) on image points.

    ``e = C (s - s*)`` (3,), with ``C = pinv(L_red(s*))``, and ``J = C L_red J_arm`` (3 x 4), with
    ``L_red`` chosen by the interaction model (DESIRED: the paper's constant ``L_red(s*)``).

    Args:
        interaction: ``s*``, ``Z*``, the interaction-matrix choice and ``C``.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name`` (:class:`Task`).
    """

    def __init__(self, interaction: InteractionModel, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.interaction = interaction

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``C (s - s*)`` and ``C L_red J_arm``."""
        m = context.sensed
        CL = self.interaction.CL(m.s, m.depths)
        return TaskValue.of(self.interaction.task_error(m.s), CL @ context.camera_jacobian())
