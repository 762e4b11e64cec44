"""The ``hqp`` hierarchy of the paper robot, solved step by step without the generic machinery.

The hierarchy is fixed: hard bounds (actuator velocities, joint limits at velocity level) and
hard damper rows, level 1 the visual task (3 rows over the 4 inputs), level 2 the ``q5`` task (1
row). :class:`~servoqp.qp.hierarchy.HierarchicalQP` solves it as it solves any hierarchy, to
the exact lexicographic optimum; this kernel computes the same cascade with a regularisation
``eps = 1e-9`` on its first level and the structure known in advance, so that a control step
costs a few dozen array operations:

- level 1: ``min ||J x + lambda e||^2 / 2 + eps ||x||^2 / 2`` under the bounds and the damper
  rows, one daqp call;
- the free direction ``n`` of ``J`` (3 x 4) from its signed maximal minors;
- level 2: ``x = x1 + n y`` with ``y`` the closed-form minimiser of the ``q5`` task on the
  interval the bounds and rows leave.

It is tested against the exact generic cascade at every step of a closed-loop run (measured
1.3e-8 apart in the command, 2.1e-9 in the visual residual: the regularisation's bias), and
the controller falls back to the generic cascade where the kernel does not apply (a backend other
than daqp, the field-of-view rows, a rank-deficient ``J``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import daqp
import numpy as np

from servoqp._validation import FloatArray
from servoqp.qp.hierarchy import narrow_interval
from servoqp.robot import MobileManipulator
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.sensors.measurements import Measurements
from servoqp.sensors.visual import InteractionMode, InteractionModel

if TYPE_CHECKING:
    from servoqp.config.schema import HQPConfig

EPSILON = 1e-9
"""The cascade's regularisation, as :class:`~servoqp.qp.hierarchy.HierarchicalQP`'s default."""


class KernelStep(NamedTuple):
    """One step of the kernel.

    Attributes:
        qdot: The command ``[v, omega, q1dot, q5dot]`` (zeros if ``ok`` is False).
        ok: Whether both levels were solved.
        visual_residual: ``||J qdot + lambda e||`` of level 1.
        reason: Why not, when ``ok`` is False (empty otherwise).
    """

    qdot: FloatArray
    ok: bool
    visual_residual: float
    reason: str = ""


class PaperHQPKernel:
    """The ``hqp`` cascade of the paper robot with its structure built in.

    Args:
        robot: The paper robot.
        interaction: ``s*``, ``C`` and the interaction-matrix choice.
        params: The ``hqp`` gains and damper (those of the generic hierarchy).
        bounds: ``|v|, |omega|, |q1dot|, |q5dot|`` bounds (``inf`` where none).
    """

    def __init__(
        self,
        robot: MobileManipulator,
        interaction: InteractionModel,
        params: HQPConfig,
        bounds: Sequence[float],
    ) -> None:
        self.robot = robot
        self.interaction = interaction
        self.q5_star = math.radians(params.q5_star_deg)
        self.q5_gain = params.q5_gain
        self.velocity = [float(v) for v in bounds]
        gain = self.joint_limit_gain = params.joint_limit_gain
        limits = robot.position_limits()
        self.joint_lower = [gain * float(v) for v in limits.lower]
        self.joint_upper = [gain * float(v) for v in limits.upper]
        self.d_influence = params.d_influence
        self.d_security = params.d_security
        self.damper_scale = params.xi / (params.d_influence - params.d_security)
        self._desired = interaction.mode is InteractionMode.DESIRED
        identity_error = float(np.max(np.abs(interaction.CL_star - np.eye(3))))
        self._CL_star_is_identity = identity_error < 1e-12  # C = pinv(L*): exact but rounding
        self._lam_C = params.lam * interaction.C
        self._lam_C_s_star = self._lam_C @ interaction.s_star
        self._no_rows = np.zeros((0, 4))
        self._sense: dict[int, np.ndarray] = {}

    def _senses(self, m: int) -> np.ndarray:
        """DAQP's row types, all inequalities (kept per size; DAQP does not write to them)."""
        if m not in self._sense:
            self._sense[m] = np.zeros(m, dtype=np.intc)
        return self._sense[m]

    def _bounds(self, q1: float, q5: float) -> tuple[list[float], list[float]]:
        """Velocity bounds intersected with the joint limits at velocity level."""
        v = self.velocity
        g = self.joint_limit_gain
        lower = [
            -v[0],
            -v[1],
            max(-v[2], self.joint_lower[0] - g * q1),
            max(-v[3], self.joint_lower[1] - g * q5),
        ]
        upper = [
            v[0],
            v[1],
            min(v[2], self.joint_upper[0] - g * q1),
            min(v[3], self.joint_upper[1] - g * q5),
        ]
        return lower, upper

    def _damper(self, m: Measurements) -> tuple[list[list[float]], list[float]]:
        """One row ``-J_d qdot <= xi (d - d_s) / (d_i - d_s)`` per obstacle within ``d_i``."""
        closest = (m.obstacle,) if isinstance(m.obstacle, ObstacleMeasurement) else ()
        seen = m.obstacles or closest
        rows, bounds = [], []
        for o in seen:
            if o.d < self.d_influence:
                px, py = o.reference_point.tolist()
                sa, ca = math.sin(o.alpha), math.cos(o.alpha)
                rows.append([-o.side * sa, o.side * (px * ca + py * sa), 0.0, 0.0])
                bounds.append(self.damper_scale * (o.d - self.d_security))
        return rows, bounds

    def solve(self, m: Measurements) -> KernelStep | None:
        """The cascade at this step, or ``None`` where the kernel does not apply.

        It does not where the visual Jacobian is rank-deficient; the caller then runs the
        generic cascade.
        """
        interaction = self.interaction
        J_arm = self.robot.camera_jacobian(m.q)  # checks the state
        _, _, _, q1, q5 = m.q.tolist()
        if not self._desired:
            J = interaction.CL(m.s, m.depths) @ J_arm
        elif self._CL_star_is_identity:
            J = J_arm  # C L(s*) = I up to rounding: the product would change J by < 1e-12
        else:
            J = interaction.CL_star @ J_arm
        (a0, a1, a2, a3), (b0, b1, b2, b3), (c0, c1, c2, c3) = J.tolist()
        r0, r1, r2 = (self._lam_C @ m.s - self._lam_C_s_star).tolist()  # J x + r -> 0
        lower, upper = self._bounds(q1, q5)
        rows, row_bounds = self._damper(m)
        # P = J^T J + eps I and c = J^T r, from the twelve entries of J.
        p01 = a0 * a1 + b0 * b1 + c0 * c1
        p02 = a0 * a2 + b0 * b2 + c0 * c2
        p03 = a0 * a3 + b0 * b3 + c0 * c3
        p12 = a1 * a2 + b1 * b2 + c1 * c2
        p13 = a1 * a3 + b1 * b3 + c1 * c3
        p23 = a2 * a3 + b2 * b3 + c2 * c3
        p00 = a0 * a0 + b0 * b0 + c0 * c0
        p11 = a1 * a1 + b1 * b1 + c1 * c1
        p22 = a2 * a2 + b2 * b2 + c2 * c2
        p33 = a3 * a3 + b3 * b3 + c3 * c3
        P = np.array(
            [
                *(p00 + EPSILON, p01, p02, p03),
                *(p01, p11 + EPSILON, p12, p13),
                *(p02, p12, p22 + EPSILON, p23),
                *(p03, p13, p23, p33 + EPSILON),
            ]
        ).reshape(4, 4)
        c = np.array(
            [
                a0 * r0 + b0 * r1 + c0 * r2,
                a1 * r0 + b1 * r1 + c1 * r2,
                a2 * r0 + b2 * r1 + c2 * r2,
                a3 * r0 + b3 * r1 + c3 * r2,
            ]
        )
        k = len(rows)
        x1, _, exitflag, _ = daqp.solve(
            P,
            c,
            np.array(rows) if k else self._no_rows,
            np.array(upper + row_bounds),
            np.array(lower + [-math.inf] * k),
            self._senses(4 + k),
        )
        x = x1.tolist()
        if exitflag < 0 or not math.isfinite(sum(x)):
            return KernelStep(np.zeros(4), False, math.nan, f"daqp exit flag {exitflag}")
        # The free direction of J: its signed maximal minors.
        n0 = a1 * (b2 * c3 - b3 * c2) - a2 * (b1 * c3 - b3 * c1) + a3 * (b1 * c2 - b2 * c1)
        n1 = -(a0 * (b2 * c3 - b3 * c2) - a2 * (b0 * c3 - b3 * c0) + a3 * (b0 * c2 - b2 * c0))
        n2 = a0 * (b1 * c3 - b3 * c1) - a1 * (b0 * c3 - b3 * c0) + a3 * (b0 * c1 - b1 * c0)
        n3 = -(a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0))
        size = math.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)
        scale = math.sqrt(p00 + p11 + p22 + p33)  # ||J||_F: the minors scale as its cube
        if not size > 1e-10 * max(scale, 1.0) ** 3:
            return None
        n = (n0 / size, n1 / size, n2 / size, n3 / size)
        # Level 2: the q5 task along n, on the interval the bounds and rows leave.
        a5 = n[3]
        r5 = x[3] + self.q5_gain * (q5 - self.q5_star)
        low, high = -math.inf, math.inf
        for (g0, g1, g2, g3), h in zip(rows, row_bounds, strict=True):
            slope = g0 * n[0] + g1 * n[1] + g2 * n[2] + g3 * n[3]
            room = h - (g0 * x[0] + g1 * x[1] + g2 * x[2] + g3 * x[3])
            low, high = narrow_interval(low, high, slope, room)
        for ni, xi, lo, up in zip(n, x, lower, upper, strict=True):  # lo <= xi + ni y <= up
            if ni > 0.0:
                low, high = max(low, (lo - xi) / ni), min(high, (up - xi) / ni)
            elif ni < 0.0:
                low, high = max(low, (up - xi) / ni), min(high, (lo - xi) / ni)
            elif xi > up + 1e-12 or xi < lo - 1e-12:
                low, high = math.inf, -math.inf
        # An empty interval: level 2 is infeasible and the cascade keeps level 1's solution.
        y = 0.0 if low > high + 1e-12 else min(max(-a5 * r5 / (a5 * a5 + EPSILON), low), high)
        u = [x[0] + y * n[0], x[1] + y * n[1], x[2] + y * n[2], x[3] + y * n[3]]
        e0 = a0 * u[0] + a1 * u[1] + a2 * u[2] + a3 * u[3] + r0
        e1 = b0 * u[0] + b1 * u[1] + b2 * u[2] + b3 * u[3] + r1
        e2 = c0 * u[0] + c1 * u[1] + c2 * u[2] + c3 * u[3] + r2
        return KernelStep(np.array(u), True, math.sqrt(e0 * e0 + e1 * e1 + e2 * e2))
