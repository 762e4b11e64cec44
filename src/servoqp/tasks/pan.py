"""The pan-centring task ``e1`` (3) of method 1: keep the target horizontally centred."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.controllers.method1 import pan_selector
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("pan_centring")
class PanCentringTask(Task):
    """``e1 = l^T (s - s*)`` (1 row), ``J = l^T L_red J_arm`` (1 x 4).

    ``l`` averages the horizontal coordinates ``X_i`` of the points (DESIGN §2), so ``e1`` is
    the mean horizontal offset of the target in the image from its desired one. Its first three
    columns are ``K2`` of method 1 (the pan platform, ``q5`` locked); the fourth is ``q5``'s.
    ``L_red`` is the interaction model's choice (the paper: ``L_red(s*)``).

    Args:
        interaction: ``s*``, ``Z*`` and the interaction-matrix choice.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name`` (:class:`Task`).
    """

    def __init__(self, interaction: InteractionModel, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self.interaction = interaction
        self.l_vec = pan_selector(len(interaction.Z_star))

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``l^T (s - s*)`` and ``l^T L_red J_arm``."""
        m = context.sensed
        e1 = self.l_vec @ (m.s - self.interaction.s_star)
        row = self.l_vec @ self.interaction.L_red(m.s, m.depths) @ context.camera_jacobian()
        return TaskValue(np.array([e1]), row.reshape(1, 4))
