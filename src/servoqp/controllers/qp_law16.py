"""``paper16-qp``: the variant (16) as two strict hierarchies blended by (9).

``qdot_VS = -lambda_VS (W_VS^+ e + beta_VS (I - W_VS^+ W_VS) g_VS)`` is the solution of the
hierarchy {1: ``W_VS qdot = -lambda_VS e``; 2: ``qdot -> -lambda_VS beta_VS g_VS``}: level 1 gives
``-lambda_VS W_VS^+ e`` (in the row space of ``W_VS``) and level 2 adds the projection of the
gradient step on the null space. The same holds for ``qdot_AV`` with ``W_AV = J_d``. (9) then
blends the two solutions with ``mu`` from ``xi_0`` to ``xi_-``.
"""

from __future__ import annotations

import numpy as np

from servoqp._validation import FloatArray
from servoqp.blending import Smoothstep
from servoqp.config.schema import Paper16QPConfig
from servoqp.controllers.base import Command, blend_phase
from servoqp.controllers.law16 import arm_target
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.robot import MobileManipulator
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import ControlContext, DistanceTask, GradientTask, VisualPointsTask


class Paper16QPController:
    """The variant (16) through two cascades of QPs (see the module docstring).

    Args:
        robot: The robot.
        interaction: ``s*``, the interaction-matrix choice and ``C``.
        params: Gains, weights, envelopes and the QP backend of (16) (the schema's).
    """

    name = "paper16-qp"
    distance_reference: DistanceReference = "O0"
    logged: tuple[str, ...] = ()

    def __init__(
        self,
        robot: MobileManipulator,
        interaction: InteractionModel,
        params: Paper16QPConfig | None = None,
    ) -> None:
        params = params if params is not None else Paper16QPConfig()
        solver = params.solver
        self.robot = robot
        self.interaction = interaction
        self.params = params
        self.envelopes = {"d0": params.d0, "d-": params.d_minus}
        self.mu_of_d = Smoothstep(params.d0, params.d_minus)
        q_star = np.array(arm_target(params))

        def g_vs(context: ControlContext) -> FloatArray:
            return np.concatenate(([0.0, 0.0], context.q[3:5] - q_star))

        def g_av(context: ControlContext) -> FloatArray:
            m = context.sensed
            L_red = interaction.L_red(m.s, m.depths)
            return np.asarray(context.camera_jacobian().T @ L_red.T @ (m.s - interaction.s_star))

        p = params
        self.vs = HierarchicalQP(
            [
                Level([VisualPointsTask(interaction, gain=p.lambda_vs)], name="e"),
                Level([GradientTask(g_vs, p.beta_vs, gain=p.lambda_vs)], name="g_VS"),
            ],
            solver=solver,
        )
        self.av = HierarchicalQP(
            [
                Level([DistanceTask(p.d0, gain=p.lambda_av)], name="e_d"),
                Level([GradientTask(g_av, p.beta_av, gain=p.lambda_av)], name="g_AV"),
            ],
            solver=solver,
        )

    def reset(self) -> None:
        """No state between steps."""

    def step(self, measurements: Measurements) -> Command:
        """(9) of the two cascades' solutions."""
        context = ControlContext(self.robot, measurements)
        vs = self.vs.solve(context)
        obstacle = measurements.obstacle
        mu = self.mu_of_d(obstacle.d) if isinstance(obstacle, ObstacleMeasurement) else 0.0
        qdot, failure = vs.qdot, "" if vs.ok else f"the visual cascade: {vs.status}"
        if mu > 0.0:
            av = self.av.solve(context)
            qdot = (1.0 - mu) * vs.qdot + mu * av.qdot
            failure = failure or ("" if av.ok else f"the avoidance cascade: {av.status}")
        if failure:
            return Command(qdot=np.zeros(4), mu=mu, phase="stopped", failure=failure)
        return Command(qdot=qdot, mu=mu, phase=blend_phase(mu))
