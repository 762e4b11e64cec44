"""Method 1 (sec. 4): the pan platform, laws (7) and (8) combined by (9).

``q5`` is locked at 0; the inputs are ``[v, omega, q1dot]``, ``v`` set outside the sensor loop.
The vision task is the one-dimensional ``e1 = l^T (s - s*)`` (3), with ``l`` averaging the
**horizontal** coordinates ``X_i`` (the vertical ones average to zero here: docs/conventions.md,
image features).
With ``K2 = l^T L_red J_p1`` and ``A`` of (5):

    (7)  qdot' = A^{-1} a1,  a1 = [-lambda2 e1 - K2_v v;  v / Dx tan(phi_bar)]
    (8)  qdot' = A^{-1} a2,  a2 = [-lambda2 e1 - K2_v v;  v / Dx tan(alpha_bar)]
    (9)  qdot' = (1 - mu(d)) qdot'_VS + mu(d) qdot'_AV,   mu: 0 on xi_0, 1 on xi_-

where ``qdot' = [omega, q1dot]``, ``phi = q1 - pi/2``, ``d`` measured from ``M``. The first row of
``A qdot' = a`` is ``e1dot = -lambda2 e1``; the second fixes ``omega`` so that ``O1`` moves along
the direction ``phi_bar`` (towards the target) or ``alpha_bar`` (along the obstacle's tangent).

Choices where the text is open (docs/reproduction.md):

- ``phi_bar = (1 - k exp(-t)) phi`` and ``alpha_bar = (1 - k exp(-(t - t0))) alpha``, with
  ``k = 1/2`` ("bisector", the text's reading and the default) or ``k = 1`` ("printed").
- ``t0``: the time ``mu`` first becomes positive (``d <= d0``), when (8) starts to act.
- Passing side (Remark 1): ``tau`` is oriented on detection (``d <= d+``) so that ``alpha`` lies
  in ``[-pi/2, pi/2]``; that orientation is kept until the obstacle is left.
- End of the avoidance: ``q1`` back at ``pi/2`` (``phi`` changes sign after having left
  ``+-phi_end``); ``mu`` is then held at 0 until the robot leaves ``xi_+``.
- ``v``: ``v_max (1 - exp(-t / T_acc))`` in free space, lowered by a cubic in ``d`` from ``v_max``
  on ``xi_+`` to ``v_sec`` on ``xi_-`` (the smaller of the two).
- Final switch to the full-rank task (2), ``qdot_p = -lambda_final (C L_red J_p1)^{-1} e``, when
  ``||C (s - s*)|| < final_switch_error`` (close to the target), latched.
"""

from __future__ import annotations

import math
from typing import Any, NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.blending import Smoothstep
from servoqp.config.schema import Method1Config
from servoqp.controllers.base import Command, blend_phase
from servoqp.exceptions import ControlError
from servoqp.robot import PaperShape
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import DistanceReference, Measurements
from servoqp.sensors.visual import InteractionModel, pan_selector

_BAR_FACTOR = {"bisector": 0.5, "printed": 1.0}
"""The readings of ``phi_bar`` and ``alpha_bar``: ``bisector``, ``(1 - exp(-t)/2) x``;
``printed``, ``(1 - exp(-t)) x``. The choice is discussed in docs/reproduction.md, ambiguities."""


class PanTerms(NamedTuple):
    """The terms of (3)-(8) at one instant.

    Attributes:
        e1: (3), the pan-centring error.
        K2: ``l^T L_red J_p1`` (3,), over ``(v, omega, q1dot)``.
        A: (5) (2x2).
        a: ``a1`` (6) or ``a2`` (2,).
        qdot_reduced: ``A^{-1} a`` = ``(omega, q1dot)``.
    """

    e1: float
    K2: FloatArray
    A: FloatArray
    a: FloatArray
    qdot_reduced: FloatArray


def pan_law(
    *, e1: float, K2: FloatArray, v: float, direction: float, lambda2: float, Dx: float
) -> PanTerms:
    """Law (7) (``direction = phi_bar``) or (8) (``direction = alpha_bar``).

    Raises:
        ControlError: if ``A`` is singular (``K2_q1 = 0``).
    """
    A = np.array([[K2[1], K2[2]], [1.0, 0.0]])
    a = np.array([-lambda2 * e1 - K2[0] * v, v / Dx * math.tan(direction)])
    if abs(K2[2]) < 1e-12:
        raise ControlError("method 1: A of (5) is singular (the pan joint does not move e1).")
    return PanTerms(e1, K2, A, a, np.linalg.solve(A, a))


class PanPlatformController:
    """Method 1 of the paper (sec. 4): pan-platform visual servoing with laser avoidance.

    Args:
        robot: The robot; ``q5`` stays at 0.
        interaction: ``s*``, the interaction matrix choice and ``C``.
        params: Gains, envelopes, velocities and readings (the schema's, defined there with
            their defaults and units; default: those defaults).
    """

    name = "method1"
    distance_reference: DistanceReference = "M"
    logged: tuple[str, ...] = ("mu", "e_pan")

    def __init__(
        self,
        shape: PaperShape,
        interaction: InteractionModel,
        params: Method1Config | None = None,
    ) -> None:
        params = params if params is not None else Method1Config()
        self.shape = shape
        self.interaction = interaction
        self.params = params
        self.envelopes = {"d+": params.d_plus, "d0": params.d0, "d-": params.d_minus}
        self._phi_end = math.radians(params.phi_end_deg)
        self.Dx = shape.parameters.Dx
        self.l_vec = pan_selector(len(interaction.Z_star))
        self.mu_of_d = Smoothstep(params.d0, params.d_minus)
        self.slowdown = Smoothstep(params.d_plus, params.d_minus)
        self.reset()

    def reset(self) -> None:
        """Back to the start: no obstacle met, no avoidance, no final phase."""
        self._side: int | None = None  # passing side chosen on detection (Remark 1)
        self._t0: float | None = None  # start of the avoidance phase
        self._phi_sign = 0.0  # sign of phi once the avoidance has turned the arm
        self._avoidance_done = False
        self._final = False

    def _inputs(self, pan: Any) -> FloatArray:
        """``(v, omega, q1dot)``, and ``q5dot = 0`` where the robot has ``q5``."""
        return np.append(pan, 0.0) if self.shape.has_q5 else np.asarray(pan, dtype=np.float64)

    def linear_velocity(self, t: float, d: float) -> float:
        """The externally defined ``v``: start-up ramp, lowered near obstacles, m/s."""
        p = self.params
        ramp = p.v_max * (1.0 - math.exp(-t / p.acceleration_time))
        near = p.v_max - (p.v_max - p.v_sec) * self.slowdown(d)
        return min(ramp, near)

    def step(self, measurements: Measurements) -> Command:
        """(9) of laws (7) and (8), or task (2) once close to the target."""
        p = self.params
        t, q, s = measurements.t, measurements.q, measurements.s
        q5 = self.shape.q5(q)
        if abs(q5) > 1e-9:
            raise ControlError(f"method 1 locks q5 at 0; the configuration has q5 = {q5} rad.")
        L_red = self.interaction.L_red(s, measurements.depths)
        J_p1 = self.shape.pan_jacobian(q)
        e = self.interaction.task_error(s)
        if self._final or float(np.linalg.norm(e)) < p.final_switch_error:
            self._final = True
            try:
                qdot_p = -p.lambda_final * np.linalg.solve(self.interaction.C @ L_red @ J_p1, e)
            except np.linalg.LinAlgError as exc:
                raise ControlError(
                    "method 1: C L_red J_p1 is singular in the final task."
                ) from exc
            return Command(qdot=self._inputs(qdot_p), phase="final", diagnostics={"mu": 0.0})

        obstacle = measurements.obstacle
        d = obstacle.d
        e1 = float(self.l_vec @ (s - self.interaction.s_star))
        K2 = self.l_vec @ L_red @ J_p1
        v = self.linear_velocity(t, d)
        phi = self.shape.q1(q) - 0.5 * math.pi
        phi_bar = (1.0 - _BAR_FACTOR[p.phi_bar] * math.exp(-t)) * phi
        visual = pan_law(e1=e1, K2=K2, v=v, direction=phi_bar, lambda2=p.lambda2, Dx=self.Dx)

        mu, alpha, phase = 0.0, math.nan, "visual"
        if isinstance(obstacle, ObstacleMeasurement) and d <= p.d_plus:
            if self._side is None:
                self._side = obstacle.side
            alpha = (
                obstacle.alpha
                if obstacle.side == self._side
                else math.remainder(obstacle.alpha + math.pi, 2 * math.pi)
            )
            mu = 0.0 if self._avoidance_done else self.mu_of_d(d)
        else:
            # Out of xi_+: the next obstacle gets a fresh side and a fresh avoidance.
            self._side, self._t0, self._phi_sign, self._avoidance_done = None, None, 0.0, False

        qdot_reduced = visual.qdot_reduced
        if mu > 0.0:
            if self._t0 is None:
                self._t0 = t
            alpha_bar = (1.0 - _BAR_FACTOR[p.alpha_bar] * math.exp(-(t - self._t0))) * alpha
            avoid = pan_law(e1=e1, K2=K2, v=v, direction=alpha_bar, lambda2=p.lambda2, Dx=self.Dx)
            qdot_reduced = (1.0 - mu) * visual.qdot_reduced + mu * avoid.qdot_reduced
            phase = blend_phase(mu)
            if self._phi_sign == 0.0 and abs(phi) > self._phi_end:
                self._phi_sign = math.copysign(1.0, phi)
            elif self._phi_sign != 0.0 and phi * self._phi_sign <= 0.0:
                # q1 is back at pi/2: the camera axis is tangent to the envelope; avoidance ends.
                self._avoidance_done = True
        elif self._avoidance_done:
            phase = "after_avoidance"
        return Command(
            qdot=self._inputs([v, qdot_reduced[0], qdot_reduced[1]]),
            phase=phase,
            diagnostics={"mu": mu, "e_pan": e1, "v_ext": v, "alpha_used": alpha, "phi": phi},
        )
