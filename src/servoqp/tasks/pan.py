"""The pan-centring task ``e1`` (3) of method 1: keep the target horizontally centred."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.exceptions import ConfigError
from servoqp.sensors.visual import InteractionModel, pan_selector
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.camera_points import CameraPointsTask
from servoqp.tasks.registry import TASKS


@TASKS.register("pan_centring", needs=("target",))
class PanCentringTask(Task):
    """``e1 = l^T (s - s*)`` (1 row), ``J = l^T L_red J_arm`` (1 x 4).

    ``l`` averages the horizontal coordinates ``X_i`` of the points (docs/conventions.md, image
    features), so ``e1`` is the mean horizontal offset of the target in the image from its
    desired one. Its first three
    columns are ``K2`` of method 1 (the pan platform, ``q5`` locked); the fourth is ``q5``'s.
    ``L_red`` is the interaction model's choice (the paper: ``L_red(s*)``).

    On any robot, the same row of a camera task (:class:`CameraPointsTask`, the camera on a
    frame): ``e1 = l^T (s - s*)``, ``J = l^T L J_frame`` over the robot's inputs.

    Args:
        interaction: ``s*``, ``Z*`` and the interaction-matrix choice of the scene's target.
        camera: Or the camera task whose points are centred (any robot).
        frame: With ``interaction`` on any robot: the camera's frame (``None``: the paper
            robot's camera).
        axes: That frame's axes, ``paper`` or ``opencv``.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(
        self,
        interaction: InteractionModel | None = None,
        camera: CameraPointsTask | None = None,
        frame: str | None = None,
        axes: str = "paper",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.frame = frame
        self.axes = axes
        if (interaction is None) == (camera is None):
            raise ConfigError("pan centring: give the interaction model or a camera task.")
        self.interaction = interaction
        self.camera = camera
        count = len(interaction.Z_star) if interaction is not None else len(camera.points)  # type: ignore[union-attr]
        self.l_vec = pan_selector(count)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``l^T (s - s*)`` and ``l^T L_red J_arm`` (``l^T L J_frame`` on any robot)."""
        if self.camera is not None:
            value = context.value_of(self.camera)
            return TaskValue(
                np.array([self.l_vec @ value.e]), (self.l_vec @ value.J).reshape(1, -1)
            )
        assert self.interaction is not None
        m = context.sensed
        e1 = self.l_vec @ (m.s - self.interaction.s_star)
        L_red = context.interaction_matrix(self.interaction)
        row = self.l_vec @ L_red @ context.camera_jacobian(self.frame, self.axes)
        return TaskValue(np.array([e1]), row.reshape(1, -1))
