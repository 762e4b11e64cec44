"""Bounds on the inputs: actuator velocity bounds, and joint position limits at velocity level."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError
from servoqp.qp.types import Bounds
from servoqp.tasks.base import ControlContext


def combine_bounds(parts: Sequence[Bounds | None], n: int) -> Bounds | None:
    """The intersection of several bounds (``None`` parts ignored; ``None`` if none)."""
    present = [b for b in parts if b is not None]
    if not present:
        return None
    lb = np.full(n, -np.inf)
    ub = np.full(n, np.inf)
    for b in present:
        lb = np.maximum(lb, b.lb)
        ub = np.minimum(ub, b.ub)
    return Bounds(lb, ub)


class VelocityBounds:
    """``|qdot_i| <= limit_i`` for ``v, omega, q1dot, q5dot`` (m/s, rad/s, ...).

    Args:
        limits: The four bounds; ``inf`` where an actuator has none.
    """

    def __init__(self, limits: Sequence[float] | FloatArray) -> None:
        values = np.asarray(limits, dtype=np.float64).reshape(4)
        if np.any(np.isnan(values)) or np.any(values <= 0.0):
            raise ConfigError(f"velocity bounds must be > 0 (or inf), got {values.tolist()}.")
        self.limits = values

    def bounds(self, context: ControlContext) -> Bounds:
        """``-limits <= qdot <= limits``."""
        return Bounds(-self.limits, self.limits.copy())


class JointPositionLimits:
    """``gain (q_min - q) <= qdot_j <= gain (q_max - q)`` for ``q1`` and ``q5`` (URDF limits).

    At velocity level: with the gain in 1/s, a joint slows down exponentially as it nears a
    limit and never crosses it (for ``gain dt <= 1``).

    Args:
        lower: ``(q1_min, q5_min)``, rad.
        upper: ``(q1_max, q5_max)``, rad.
        gain: 1/s, > 0.
    """

    def __init__(
        self,
        lower: Sequence[float] | FloatArray,
        upper: Sequence[float] | FloatArray,
        gain: float = 1.0,
    ) -> None:
        self.lower = np.asarray(lower, dtype=np.float64)
        self.upper = np.asarray(upper, dtype=np.float64)
        if not gain > 0.0:
            raise ConfigError(f"joint limits: gain must be > 0 (1/s), got {gain}.")
        if np.any(self.lower >= self.upper):
            raise ConfigError(
                f"joint limits: lower {self.lower} must be below upper {self.upper}."
            )
        self.gain = float(gain)

    def bounds(self, context: ControlContext) -> Bounds:
        """Bounds on ``q1dot``, ``q5dot``; the base inputs are free."""
        # lb < ub always (q_min < q_max); outside a limit both point back inside.
        q = context.measurements.q[3:5]
        lb = np.array([-np.inf, -np.inf, *(self.gain * (self.lower - q))])
        ub = np.array([np.inf, np.inf, *(self.gain * (self.upper - q))])
        return Bounds(lb, ub)
