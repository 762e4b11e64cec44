"""``paper16-qp``: the variant (16) as two strict hierarchies blended by (9).

``qdot_VS = -lambda_VS (W_VS^+ e + beta_VS (I - W_VS^+ W_VS) g_VS)`` is the solution of the
hierarchy {1: ``W_VS qdot = -lambda_VS e``; 2: ``qdot -> -lambda_VS beta_VS g_VS``}: level 1 gives
``-lambda_VS W_VS^+ e`` (in the row space of ``W_VS``) and level 2 adds the projection of the
gradient step on the null space. The same holds for ``qdot_AV`` with ``W_AV = J_d``. (9) then
blends the two solutions with ``mu`` from ``xi_0`` to ``xi_-``: ``paper16-qp`` is two task
stacks under :class:`~servoqp.controllers.stack.CommandBlend` (:func:`paper16_qp`).
"""

from __future__ import annotations

import numpy as np

from servoqp._validation import FloatArray
from servoqp.config.schema import Paper16QPConfig
from servoqp.controllers.law16 import arm_target
from servoqp.controllers.stack import CommandBlend, TaskStackController
from servoqp.robot import PaperShape
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import ControlContext, DistanceTask, GradientTask, Task, VisualPointsTask


def paper16_qp(
    shape: PaperShape,
    interaction: InteractionModel,
    params: Paper16QPConfig | None = None,
) -> CommandBlend:
    """The variant (16) as two task stacks blended by (9) (see the module docstring).

    The preset ``paper16-qp``: each stack is a strict hierarchy, exact (no damping).

    Args:
        shape: The robot, of the paper's shape.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, weights, envelopes and the QP backend of (16) (the schema's).
    """
    p = params if params is not None else Paper16QPConfig()
    q_star = np.array(arm_target(p))
    arm = [shape.q1_index, shape.require_q5("paper16-qp")]

    def g_vs(context: ControlContext) -> FloatArray:
        return np.concatenate(([0.0, 0.0], context.q[arm] - q_star))

    def g_av(context: ControlContext) -> FloatArray:
        m = context.sensed
        L_red = interaction.L_red(m.s, m.depths)
        return np.asarray(context.camera_jacobian().T @ L_red.T @ (m.s - interaction.s_star))

    def stack(tasks: list[Task]) -> TaskStackController:
        return TaskStackController(
            shape.robot, tasks, mode="hierarchy", solver=p.solver, damping=0.0
        )

    vs = stack(
        [
            VisualPointsTask(interaction, gain=p.lambda_vs, name="e"),
            GradientTask(g_vs, p.beta_vs, gain=p.lambda_vs, priority=1, name="g_VS"),
        ]
    )
    av = stack(
        [
            DistanceTask(p.d0, gain=p.lambda_av, name="e_d"),
            GradientTask(g_av, p.beta_av, gain=p.lambda_av, priority=1, name="g_AV"),
        ]
    )
    return CommandBlend(
        vs, av, p.d0, p.d_minus, envelopes={"d0": p.d0, "d-": p.d_minus}, name="paper16-qp"
    )
