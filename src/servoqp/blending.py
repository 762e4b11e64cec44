"""Blending functions ``mu(d)`` of the paper.

Cubic ("smoothstep") transitions with a continuous derivative, so that ``J_mu = mu'(d) J_d`` is
continuous too (sec. 5).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from servoqp.exceptions import ConfigError


@dataclass(frozen=True)
class Smoothstep:
    """``mu(d)``: 0 for ``d >= d_start``, 1 for ``d <= d_end``, a cubic in between.

    With ``u = (d_start - d) / (d_start - d_end)`` clipped to ``[0, 1]``,
    ``mu = 3 u^2 - 2 u^3`` and ``mu'(d) = -6 u (1 - u) / (d_start - d_end)``; ``mu`` and
    ``mu'`` are continuous, ``mu'`` vanishes at both ends. ``d = inf`` gives ``mu = 0``.

    Attributes:
        d_start: Distance where ``mu`` starts rising from 0, m (``d+`` in law (15), ``d0``
            in method 1 and law (16)).
        d_end: Distance where ``mu`` reaches 1, m (``d0`` in law (15), ``d-`` in method 1
            and law (16)); ``d_end < d_start``.
    """

    d_start: float
    d_end: float

    def __post_init__(self) -> None:
        if not (math.isfinite(self.d_start) and math.isfinite(self.d_end)):
            raise ConfigError("mu(d): the envelope distances must be finite (m).")
        if not self.d_end < self.d_start:
            raise ConfigError(
                f"mu(d) rises from 0 at {self.d_start} m to 1 at {self.d_end} m: the second "
                "distance must be smaller than the first."
            )

    def _u(self, d: float) -> float:
        return min(max((self.d_start - d) / (self.d_start - self.d_end), 0.0), 1.0)

    def __call__(self, d: float) -> float:
        """``mu(d)``, in ``[0, 1]``."""
        u = self._u(d)
        return u * u * (3.0 - 2.0 * u)

    def derivative(self, d: float) -> float:
        """``dmu/dd``, 1/m (zero outside the transition)."""
        u = self._u(d)
        return -6.0 * u * (1.0 - u) / (self.d_start - self.d_end)
