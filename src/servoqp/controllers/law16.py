"""The redundancy-formalism variant of sec. 5, eq. (16), combined by (9).

Two global tasks, each a primary task plus the gradient of a cost projected on its null space:

    e_VS = W_VS^+ e   + beta_VS (I - W_VS^+ W_VS) g_VS
    e_AV = W_AV^+ e_d + beta_AV (I - W_AV^+ W_AV) g_AV

with ``W_VS = C L_red J_arm``, ``g_VS = [0 0 q_arm - q_arm*]``, ``W_AV = J_d``, ``e_d = d - d0``,
``g_AV = J_arm^T L_red^T eps`` and ``eps = s - s*`` (so ``g_AV`` is the gradient of
``h_AV = eps^T eps / 2``); each is regulated by ``qdot_X = -lambda_X e_X``, and the two are
blended by (9) with ``mu`` from 0 on ``xi_0`` to 1 on ``xi_-``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.blending import Smoothstep
from servoqp.config.schema import Law16Config
from servoqp.controllers.base import Command, blend_phase
from servoqp.robot import PaperShape
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel


def arm_target(params: Law16Config) -> tuple[float, float]:
    """``(q1*, q5*)`` of ``h_VS``, rad."""
    return math.radians(params.q1_star_deg), math.radians(params.q5_star_deg)


class Law16Terms(NamedTuple):
    """The terms of (16) and (9) at one instant.

    Attributes:
        e_VS: (16), first line (4,).
        e_AV: (16), second line (4,); zeros when no obstacle is seen.
        qdot_VS: ``-lambda_VS e_VS`` (4,).
        qdot_AV: ``-lambda_AV e_AV`` (4,).
        mu: ``mu(d)``.
        qdot: (9): ``(1 - mu) qdot_VS + mu qdot_AV`` (4,).
    """

    e_VS: FloatArray
    e_AV: FloatArray
    qdot_VS: FloatArray
    qdot_AV: FloatArray
    mu: float
    qdot: FloatArray


def law16_terms(
    *,
    e: FloatArray,
    W_VS: FloatArray,
    g_AV: FloatArray,
    q_arm: FloatArray,
    obstacle: ObstacleReading,
    params: Law16Config,
    mu_of_d: Smoothstep,
) -> Law16Terms:
    """Evaluate (16) and (9).

    Args:
        e: ``C (s - s*)`` (3,).
        W_VS: ``C L_red J_arm`` (3x4).
        g_AV: ``J_arm^T L_red^T (s - s*)`` (4,).
        q_arm: ``(q1, q5)``, rad.
        obstacle: The closest obstacle measured from ``O0``.
        params: Gains and envelopes.
        mu_of_d: ``mu(d)``, 0 on ``xi_0``, 1 on ``xi_-``.
    """
    eye = np.eye(4)
    W_VS_pinv = np.linalg.pinv(W_VS)
    g_VS = np.concatenate(([0.0, 0.0], np.asarray(q_arm) - np.asarray(arm_target(params))))
    e_VS = W_VS_pinv @ e + params.beta_vs * (eye - W_VS_pinv @ W_VS) @ g_VS
    qdot_VS = -params.lambda_vs * e_VS
    if isinstance(obstacle, ObstacleMeasurement):
        W_AV = obstacle.distance_jacobian()
        W_AV_pinv = W_AV / float(W_AV @ W_AV)
        e_AV = W_AV_pinv * (obstacle.d - params.d0) + params.beta_av * (
            g_AV - W_AV_pinv * float(W_AV @ g_AV)
        )
        mu = mu_of_d(obstacle.d)
    else:
        e_AV, mu = np.zeros(4), 0.0
    qdot_AV = -params.lambda_av * e_AV
    return Law16Terms(e_VS, e_AV, qdot_VS, qdot_AV, mu, (1.0 - mu) * qdot_VS + mu * qdot_AV)


class RedundancyController:
    """The variant (16) of sec. 5: two redundancy-formalism tasks blended by (9).

    Args:
        shape: The robot, of the paper's shape.
        interaction: ``s*``, the interaction matrix choice and ``C``.
        params: Gains, weights and envelopes (the schema's, defined there with their defaults
            and units; default: those defaults).
    """

    name = "law16"
    distance_reference: DistanceReference = "O0"
    logged: tuple[str, ...] = ("mu",)

    def __init__(
        self,
        shape: PaperShape,
        interaction: InteractionModel,
        params: Law16Config | None = None,
    ) -> None:
        params = params if params is not None else Law16Config()
        shape.require_q5("law16")
        self.shape = shape
        self.interaction = interaction
        self.params = params
        self.envelopes = {"d0": params.d0, "d-": params.d_minus}
        self.mu_of_d = Smoothstep(params.d0, params.d_minus)

    def reset(self) -> None:
        """The variant (16) keeps no state between steps."""

    def terms(self, measurements: Measurements) -> Law16Terms:
        """All the terms of (16) and (9) for these measurements."""
        s = measurements.s
        L_red = self.interaction.L_red(s, measurements.depths)
        q = measurements.q
        J_arm = self.shape.camera_jacobian(q)
        return law16_terms(
            e=self.interaction.task_error(s),
            W_VS=self.interaction.C @ L_red @ J_arm,
            g_AV=J_arm.T @ L_red.T @ (s - self.interaction.s_star),
            q_arm=np.array([self.shape.q1(q), self.shape.q5(q)]),
            obstacle=measurements.obstacle,
            params=self.params,
            mu_of_d=self.mu_of_d,
        )

    def step(self, measurements: Measurements) -> Command:
        """(9) of the two controllers of (16)."""
        terms = self.terms(measurements)
        return Command(qdot=terms.qdot, phase=blend_phase(terms.mu), diagnostics={"mu": terms.mu})
