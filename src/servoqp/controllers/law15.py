"""Method 2 (sec. 5): the mixed task function ``e'`` (14) and law (15).

``e_VS = [e; q5 - q5*]`` (10) with ``J_VS = [C L_red J_arm; J_q5]`` (11); ``e_AV = [e; d - d0]``
(12) with ``J_AV = [C L_red J_arm; J_d]`` (13), ``d`` measured from ``O0``;
``e' = (1 - mu) e_VS + mu e_AV`` (14) and

    qdot = -lambda J_T^{-1} e',   J_T = (1 - mu) J_VS + mu J_AV + (e_AV - e_VS) J_mu     (15)

with ``J_mu = mu'(d) J_d``; ``mu`` rises from 0 on ``xi_+`` to 1 on ``xi_0``.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray, contiguous
from servoqp.blending import Smoothstep
from servoqp.config.schema import Law15Config
from servoqp.controllers import _kernels
from servoqp.controllers.base import Command, Diagnostics, blend_phase
from servoqp.exceptions import ControlError
from servoqp.robot import PaperShape
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel

J_Q5 = np.array([0.0, 0.0, 0.0, 1.0])
"""``J_q5`` of eq. (11)."""

_LOGGED = ("mu", "e_av", "det_JT")
_INDEX = Diagnostics.index_of(_LOGGED)


class Law15Terms(NamedTuple):
    """The terms of (10)-(15) at one instant, for logging and for tests.

    ``J_VS``, ``J_AV``, ``e_VS`` and ``e_AV`` share their first three rows (``C L_red J_arm``
    and ``e``); only their last rows differ, so only those are stored and the full matrices are
    built on demand.

    Attributes:
        e: ``C (s - s*)`` (3,).
        CLJ: ``C L_red J_arm`` (3x4).
        e_vs_last: ``q5 - q5*``, the last entry of ``e_VS`` (10).
        e_av_last: ``d - d0``, the last entry of ``e_AV`` (12); ``q5 - q5*`` with no obstacle.
        J_d: ``J_d`` of (13) (4,); ``J_q5`` with no obstacle.
        J_mu: ``mu'(d) J_d`` (4,).
        mu: ``mu(d)``.
        e_prime: (14) (4,).
        J_T: the matrix of (15) (4x4).
        det_JT: ``det(J_T)``.
        qdot: ``-lambda J_T^{-1} e'`` (4,).
    """

    e: FloatArray
    CLJ: FloatArray
    e_vs_last: float
    e_av_last: float
    J_d: FloatArray
    J_mu: FloatArray
    mu: float
    e_prime: FloatArray
    J_T: FloatArray
    det_JT: float
    qdot: FloatArray

    @property
    def e_VS(self) -> FloatArray:
        """(10): ``[e; q5 - q5*]`` (4,)."""
        return np.append(self.e, self.e_vs_last)

    @property
    def e_AV(self) -> FloatArray:
        """(12): ``[e; d - d0]`` (4,)."""
        return np.append(self.e, self.e_av_last)

    @property
    def J_VS(self) -> FloatArray:
        """(11): ``[C L_red J_arm; J_q5]`` (4x4)."""
        return np.vstack((self.CLJ, J_Q5))

    @property
    def J_AV(self) -> FloatArray:
        """(13): ``[C L_red J_arm; J_d]`` (4x4)."""
        return np.vstack((self.CLJ, self.J_d))


def law15_terms(
    *,
    e: FloatArray,
    CLJ: FloatArray,
    q5: float,
    obstacle: ObstacleReading,
    params: Law15Config,
    mu_of_d: Smoothstep,
) -> Law15Terms:
    """Evaluate (10)-(15).

    Args:
        e: ``C (s - s*)`` (3,).
        CLJ: ``C L_red J_arm`` (3x4).
        q5: Joint-5 angle, rad.
        obstacle: The closest obstacle measured from ``O0`` (or :class:`NoObstacle`).
        params: Gains and envelopes (``q5_star_deg`` in deg).
        mu_of_d: ``mu(d)``, 0 on ``xi_+``, 1 on ``xi_0``.

    Raises:
        ControlError: if ``J_T`` is singular.
    """
    if CLJ.shape != (3, 4) or e.shape != (3,):  # the compiled call reads these sizes
        raise ControlError(
            f"law (15): C L J must be 3 x 4 and e of 3 (the paper's inputs v, omega, q1dot, "
            f"q5dot), got {CLJ.shape} and {e.shape}."
        )
    e_vs_last = q5 - math.radians(params.q5_star_deg)
    J_d, J_mu = np.empty(4), np.empty(4)
    J_T, e_prime, qdot = np.empty((4, 4)), np.empty(4), np.empty(4)
    seen = isinstance(obstacle, ObstacleMeasurement)
    given, alpha, side, px, py, d = None, 0.0, 0.0, 0.0, 0.0, math.inf
    if isinstance(obstacle, ObstacleMeasurement):  # (seen, said so for the type checker)
        given, alpha, side, d = obstacle.jacobian, obstacle.alpha, float(obstacle.side), obstacle.d
        px, py = obstacle.reference_point.tolist()
        if given is not None:  # J_d as the laser gave it; else eq. (13)'s closed form
            J_d[:] = given
    det_JT, mu, e_av_last = _kernels.law15(
        contiguous(CLJ), contiguous(e), e_vs_last, seen, given is None, alpha, side, px, py, d,
        params.d0, mu_of_d.d_start, mu_of_d.d_end, params.lam, J_d, J_mu, J_T, e_prime, qdot,
    )  # fmt: skip
    if math.isnan(det_JT):
        raise ControlError(f"law (15): J_T is singular (mu = {mu:.3f}).")
    return Law15Terms(e, CLJ, e_vs_last, e_av_last, J_d, J_mu, mu, e_prime, J_T, det_JT, qdot)


class MixedTaskController:
    """Law (15): the visual task (2) mixed with the avoidance task ``d - d0`` (sec. 5).

    Args:
        shape: The robot, of the paper's shape (its ``camera_jacobian`` gives ``J_arm``).
        interaction: ``s*``, the interaction matrix choice and ``C``.
        params: Gains and envelopes (the schema's, defined there with their defaults and units;
            default: those defaults).
    """

    name = "law15"
    distance_reference: DistanceReference = "O0"
    logged: tuple[str, ...] = _LOGGED

    def __init__(
        self,
        shape: PaperShape,
        interaction: InteractionModel,
        params: Law15Config | None = None,
    ) -> None:
        params = params if params is not None else Law15Config()
        shape.require_q5("law15")
        self.shape = shape
        self.interaction = interaction
        self.params = params
        self.envelopes = {"d+": params.d_plus, "d0": params.d0}
        self.mu_of_d = Smoothstep(params.d_plus, params.d0)

    def reset(self) -> None:
        """Law (15) keeps no state between steps."""

    def terms(self, measurements: Measurements) -> Law15Terms:
        """All the terms of (10)-(15) for these measurements."""
        CL = self.interaction.CL(measurements.s, measurements.depths)
        CLJ = CL @ self.shape.camera_jacobian(measurements.q)
        return law15_terms(
            e=self.interaction.task_error(measurements.s),
            CLJ=CLJ,
            q5=self.shape.q5(measurements.q),
            obstacle=measurements.obstacle,
            params=self.params,
            mu_of_d=self.mu_of_d,
        )

    def step(self, measurements: Measurements) -> Command:
        """Law (15): ``qdot = -lambda J_T^{-1} e'``."""
        terms = self.terms(measurements)
        mu = terms.mu
        logged = [mu, terms.e_av_last if mu > 0 else math.nan, terms.det_JT]  # as `logged`
        return Command(terms.qdot, blend_phase(mu), Diagnostics(self.logged, logged, _INDEX))
