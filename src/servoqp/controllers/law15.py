"""Method 2 (sec. 5): the mixed task function ``e'`` (14) and law (15).

``e_VS = [e; q5 - q5*]`` (10) with ``J_VS = [C L_red J_arm; J_q5]`` (11); ``e_AV = [e; d - d0]``
(12) with ``J_AV = [C L_red J_arm; J_d]`` (13), ``d`` measured from ``O0``;
``e' = (1 - mu) e_VS + mu e_AV`` (14) and

    qdot = -lambda J_T^{-1} e',   J_T = (1 - mu) J_VS + mu J_AV + (e_AV - e_VS) J_mu     (15)

with ``J_mu = mu'(d) J_d``; ``mu`` rises from 0 on ``xi_+`` to 1 on ``xi_0``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from servoqp._validation import FloatArray
from servoqp.blending import Smoothstep
from servoqp.controllers.base import Command, DistanceReference, Measurements
from servoqp.exceptions import ConfigError, ControlError
from servoqp.robot import MobileManipulator
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading
from servoqp.sensors.visual import InteractionModel

J_Q5 = np.array([0.0, 0.0, 0.0, 1.0])
"""``J_q5`` of eq. (11)."""


@dataclass(frozen=True)
class Law15Parameters:
    """Parameters of law (15) (section 6, method 2).

    Attributes:
        lam: ``lambda``, the gain of the exponential decrease of ``e'``, 1/s.
        q5_star: ``q5*``, the desired joint-5 angle of (10), rad.
        d0: Distance of the security envelope ``xi_0``, m.
        d_plus: Distance of ``xi_+``, where ``mu`` starts rising, m (``d+ = d0 + epsilon``).
    """

    lam: float = 0.1
    q5_star: float = 0.0
    d0: float = 0.6
    d_plus: float = 0.7

    def __post_init__(self) -> None:
        if not self.lam > 0.0:
            raise ConfigError(f"law (15): lambda must be > 0 (1/s), got {self.lam}.")
        if not 0.0 < self.d0 < self.d_plus:
            raise ConfigError(
                f"law (15): the envelopes need 0 < d0 < d_plus (m); got d0 = {self.d0}, "
                f"d_plus = {self.d_plus}."
            )


@dataclass(frozen=True)
class Law15Terms:
    """Every term of (10)-(15) at one instant, for logging and for tests.

    Attributes:
        e: ``C (s - s*)`` (3,).
        e_VS: (10) (4,).
        e_AV: (12) (4,); equal to ``e_VS`` when no obstacle is seen.
        e_prime: (14) (4,).
        J_VS: (11) (4x4).
        J_AV: (13) (4x4).
        J_mu: ``mu'(d) J_d`` (4,).
        J_T: the matrix of (15) (4x4).
        mu: ``mu(d)``.
        qdot: ``-lambda J_T^{-1} e'`` (4,).
    """

    e: FloatArray
    e_VS: FloatArray
    e_AV: FloatArray
    e_prime: FloatArray
    J_VS: FloatArray
    J_AV: FloatArray
    J_mu: FloatArray
    J_T: FloatArray
    mu: float
    qdot: FloatArray


def law15_terms(
    *,
    e: FloatArray,
    CLJ: FloatArray,
    q5: float,
    obstacle: ObstacleReading,
    params: Law15Parameters,
    mu_of_d: Smoothstep,
) -> Law15Terms:
    """Evaluate (10)-(15).

    Args:
        e: ``C (s - s*)`` (3,).
        CLJ: ``C L_red J_arm`` (3x4).
        q5: Joint-5 angle, rad.
        obstacle: The closest obstacle measured from ``O0`` (or :class:`NoObstacle`).
        params: Gains and envelopes.
        mu_of_d: ``mu(d)``, 0 on ``xi_+``, 1 on ``xi_0``.

    Raises:
        ControlError: if ``J_T`` is singular.
    """
    # J_VS, J_AV and J_T share their first three rows, C L_red J_arm; only the last differs,
    # and so does the last entry of the errors (e_AV - e_VS = [0, 0, 0, (d - d0) - (q5 - q5*)]).
    e_VS = np.empty(4)
    e_VS[:3] = e
    e_VS[3] = q5 - params.q5_star
    J_VS = np.empty((4, 4))
    J_VS[:3] = CLJ
    J_VS[3] = J_Q5
    if isinstance(obstacle, ObstacleMeasurement):
        J_d = obstacle.distance_jacobian()
        e_AV = e_VS.copy()
        e_AV[3] = obstacle.d - params.d0
        J_AV = J_VS.copy()
        J_AV[3] = J_d
        mu = mu_of_d(obstacle.d)
        J_mu = mu_of_d.derivative(obstacle.d) * J_d
    else:
        e_AV, J_AV, mu, J_mu = e_VS, J_VS, 0.0, np.zeros(4)
    e_prime = e_VS.copy()
    e_prime[3] = (1.0 - mu) * e_VS[3] + mu * e_AV[3]
    J_T = J_VS.copy()
    J_T[3] = (1.0 - mu) * J_VS[3] + mu * J_AV[3] + (e_AV[3] - e_VS[3]) * J_mu
    try:
        qdot = -params.lam * np.linalg.solve(J_T, e_prime)
    except np.linalg.LinAlgError as exc:
        raise ControlError(f"law (15): J_T is singular (mu = {mu:.3f}).") from exc
    return Law15Terms(e, e_VS, e_AV, e_prime, J_VS, J_AV, J_mu, J_T, mu, qdot)


class MixedTaskController:
    """Law (15): the visual task (2) mixed with the avoidance task ``d - d0`` (sec. 5).

    Args:
        robot: The robot (its ``camera_jacobian`` gives ``J_arm``).
        interaction: ``s*``, the interaction matrix choice and ``C``.
        params: Gains and envelopes.
    """

    name = "law15"
    distance_reference: DistanceReference = "O0"

    def __init__(
        self, robot: MobileManipulator, interaction: InteractionModel, params: Law15Parameters
    ) -> None:
        self.robot = robot
        self.interaction = interaction
        self.params = params
        self.mu_of_d = Smoothstep(params.d_plus, params.d0)

    def reset(self) -> None:
        """Law (15) keeps no state between steps."""

    def terms(self, measurements: Measurements) -> Law15Terms:
        """All the terms of (10)-(15) for these measurements."""
        L_red = self.interaction.L_red(measurements.s, measurements.depths)
        CLJ = self.interaction.C @ L_red @ self.robot.camera_jacobian(measurements.q)
        return law15_terms(
            e=self.interaction.task_error(measurements.s),
            CLJ=CLJ,
            q5=float(measurements.q[4]),
            obstacle=measurements.obstacle,
            params=self.params,
            mu_of_d=self.mu_of_d,
        )

    def step(self, measurements: Measurements) -> Command:
        """Law (15): ``qdot = -lambda J_T^{-1} e'``."""
        terms = self.terms(measurements)
        phase = "visual" if terms.mu == 0.0 else ("avoidance" if terms.mu == 1.0 else "blend")
        return Command(
            qdot=terms.qdot,
            mu=terms.mu,
            det_JT=float(np.linalg.det(terms.J_T)),
            phase=phase,
            diagnostics={"e_av": float(terms.e_AV[3]) if terms.mu > 0 else math.nan},
        )
