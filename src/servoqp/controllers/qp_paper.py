"""``paper15-qp``: law (15) posed as a QP over the tasks of servoqp.

The blend of two stacked tasks, ``e_VS = [visual; q5 - q5*]`` and ``e_AV = [visual; d - d0]``,
with ``mu(d)`` from ``xi_+`` to ``xi_0``, is exactly ``e'`` of (14), and its Jacobian is ``J_T``
of (15). With gain ``lambda`` the weighted QP minimises ``||J_T qdot + lambda e'||^2``, whose
minimiser is ``-lambda J_T^{-1} e'`` whenever ``J_T`` is invertible and no constraint is active:
law (15), solved by a QP backend. ``paper15-qp`` is this task stack (:func:`paper15_qp`).
"""

from __future__ import annotations

import math

from servoqp.config.schema import Law15Config, Paper15QPConfig
from servoqp.controllers.stack import TaskStackController
from servoqp.robot import PaperShape
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import (
    BlendedTask,
    DistanceTask,
    JointTask,
    StackedTask,
    VisualPointsTask,
)


def law15_task(interaction: InteractionModel, params: Law15Config) -> BlendedTask:
    """The task whose regulation is law (15): ``e'`` of (14), Jacobian ``J_T``, gain ``lambda``."""
    visual = VisualPointsTask(interaction)
    q5_star = math.radians(params.q5_star_deg)
    e_vs = StackedTask([visual, JointTask("q5", q5_star)], name="e_VS")
    e_av = StackedTask([visual, DistanceTask(params.d0)], name="e_AV")
    return BlendedTask(e_vs, e_av, params.d_plus, params.d0, gain=params.lam, name="e_prime")


def paper15_qp(
    shape: PaperShape,
    interaction: InteractionModel,
    params: Paper15QPConfig | None = None,
) -> TaskStackController:
    """Law (15) as a task stack: its one task :func:`law15_task` in a weighted QP, no constraint.

    The preset ``paper15-qp``: the same command as law (15), by a QP backend (exact: no
    damping, the backend's solution refined).

    Args:
        shape: The robot, of the paper's shape.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, envelopes and the QP backend of law (15) (the schema's).
    """
    params = params if params is not None else Paper15QPConfig()
    shape.require_q5("paper15-qp")
    return TaskStackController(
        shape.robot, [law15_task(interaction, params)], mode="weighted", solver=params.solver,
        damping=0.0, refine=True, name="paper15-qp",
    )  # fmt: skip
