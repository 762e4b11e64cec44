"""``paper15-qp``: law (15) posed as a QP over the tasks of servoqp.

The blend of two stacked tasks, ``e_VS = [visual; q5 - q5*]`` and ``e_AV = [visual; d - d0]``,
with ``mu(d)`` from ``xi_+`` to ``xi_0``, is exactly ``e'`` of (14), and its Jacobian is ``J_T``
of (15). With gain ``lambda`` the weighted QP minimises ``||J_T qdot + lambda e'||^2``, whose
minimiser is ``-lambda J_T^{-1} e'`` whenever ``J_T`` is invertible and no constraint is active:
law (15), solved by a QP backend.
"""

from __future__ import annotations

import math

import numpy as np

from servoqp.config.schema import Law15Config, Paper15QPConfig
from servoqp.controllers.base import Command, blend_phase
from servoqp.qp.weighted import WeightedQP
from servoqp.robot import MobileManipulator
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import (
    BlendedTask,
    ControlContext,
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


class Paper15QPController:
    """Law (15) through a weighted QP (one task, no constraint): the same command, by a solver.

    Args:
        robot: The robot.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, envelopes and the QP backend of law (15) (the schema's).
    """

    name = "paper15-qp"
    distance_reference: DistanceReference = "O0"
    logged: tuple[str, ...] = ()

    def __init__(
        self,
        robot: MobileManipulator,
        interaction: InteractionModel,
        params: Paper15QPConfig | None = None,
    ) -> None:
        params = params if params is not None else Paper15QPConfig()
        self.robot = robot
        self.interaction = interaction
        self.params = params
        self.envelopes = {"d+": params.d_plus, "d0": params.d0}
        self.task = law15_task(interaction, params)
        self.qp = WeightedQP([self.task], solver=params.solver, refine=True)

    def reset(self) -> None:
        """No state between steps."""

    def step(self, measurements: Measurements) -> Command:
        """Solve the QP of this step."""
        context = ControlContext(self.robot, measurements)
        result = self.qp.solve(context)
        value = context.value_of(self.task)
        mu = self.task.mu(context)
        return Command(
            qdot=result.qdot,
            mu=mu,
            det_JT=float(np.linalg.det(value.J)),
            phase=blend_phase(mu) if result.ok else "stopped",
            diagnostics={"solve_time": result.solve_time},
            failure="" if result.ok else f"failed: {result.message or result.status}",
        )
