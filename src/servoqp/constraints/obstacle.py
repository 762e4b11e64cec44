"""Obstacle avoidance as an inequality: the velocity damper on the laser distance."""

from __future__ import annotations

import numpy as np

from servoqp.exceptions import ConfigError
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.tasks.base import ControlContext
from servoqp.tasks.registry import CONSTRAINTS
from servoqp.terms import Inequality


@CONSTRAINTS.register("obstacle_damper", needs=("laser",))
class ObstacleDamper:
    """``ddot >= -xi (d - d_s) / (d_i - d_s)`` while ``d < d_i`` (Faverjon and Tournassoud).

    As a row: ``-J_d qdot <= xi (d - d_s) / (d_i - d_s)``, with ``d`` and ``J_d`` from the laser.
    The distance then approaches ``d_s`` no faster than exponentially and never crosses it.

    Args:
        d_influence: ``d_i``, distance below which the row is active, m.
        d_security: ``d_s``, the distance never to cross, m (``< d_i``).
        xi: Convergence speed, m/s (> 0); a scenario's default is the schema's
            (:data:`servoqp.config.base.DAMPER_XI`, 0.05 m/s).
    """

    def __init__(self, d_influence: float, d_security: float, xi: float) -> None:
        if not 0.0 < d_security < d_influence:
            raise ConfigError(
                f"obstacle damper: need 0 < d_security < d_influence (m), got {d_security}, "
                f"{d_influence}."
            )
        if not xi > 0.0:
            raise ConfigError(f"obstacle damper: xi must be > 0 (m/s), got {xi}.")
        self.d_influence = float(d_influence)
        self.d_security = float(d_security)
        self.xi = float(xi)
        self.obstacle_reach = self.d_influence
        """The farthest obstacle the damper reads, m (its rows are those within ``d_i``)."""

    def inequality(self, context: ControlContext) -> Inequality | None:
        """One damper row per obstacle within ``d_i``, or ``None``.

        The obstacles are ``measurements.obstacles`` when the laser measured them all, else the
        closest one.
        """
        m = context.sensed
        seen = m.obstacles or (
            (m.obstacle,) if isinstance(m.obstacle, ObstacleMeasurement) else ()
        )
        near = [o for o in seen if o.d < self.d_influence]
        if not near:
            return None
        scale = self.xi / (self.d_influence - self.d_security)
        G = -np.array([o.distance_jacobian() for o in near])
        h = np.array([scale * (o.d - self.d_security) for o in near])
        return Inequality(G, h)
