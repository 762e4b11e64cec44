"""The visual positioning task (2): ``e = C (s - s*)``, ``J = C L_red J_arm``."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp.sensors.visual import InteractionModel
from servoqp.tasks.base import ControlContext, Task, TaskRows, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("visual_points", needs=("target",))
class VisualPointsTask(Task):
    """Task (2) on image points.

    ``e = C (s - s*)`` (3,), with ``C = pinv(L_red(s*))``, and ``J = C L_red J_arm`` (3 x 4), with
    ``L_red`` chosen by the interaction model (DESIRED: the paper's constant ``L_red(s*)``).

    On any robot, the camera on ``frame`` (its axes ``axes``; ``s`` and ``L`` in the paper's:
    x left, y up, z forward) sees the scene's target: ``J = C L_red J_red``, ``J_red`` the rows
    ``V_x, V_z, Omega_y`` of the frame's twist over the robot's inputs. The reduction is the
    paper's: it fits a camera whose motion is planar (a level camera on a wheeled base, its
    pan), as the paper's.

    Args:
        interaction: ``s*``, ``Z*``, the interaction-matrix choice and ``C``.
        frame: The camera's frame on any robot (``None``: the paper robot's camera).
        axes: That frame's axes, ``paper`` or ``opencv``.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(
        self,
        interaction: InteractionModel,
        frame: str | None = None,
        axes: str = "paper",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.interaction = interaction
        self.frame = frame
        self.axes = axes

    def row_count(self, nu: int) -> int:
        """Three rows: ``V_x, V_z, Omega_y`` of the camera."""
        return 3

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``C (s - s*)`` and ``C L_red J_arm``."""
        return self.write(context, TaskRows.new(3, context.nu))

    def write(self, context: ControlContext, rows: TaskRows) -> TaskValue:
        """``C L_red J_arm`` and ``C (s - s*)``, written into ``rows`` (the in-place form)."""
        m = context.sensed
        CL = self.interaction.C_times(context.interaction_matrix(self.interaction))
        np.matmul(CL, context.camera_jacobian(self.frame, self.axes), out=rows.J)
        rows.e[:] = self.interaction.task_error(m.s)
        return TaskValue(rows.e, rows.J)
