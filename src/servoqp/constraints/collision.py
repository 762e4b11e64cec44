"""The whole body kept from obstacles and from itself: a velocity damper per pair within reach."""

from __future__ import annotations

import math

import numpy as np

from servoqp.exceptions import ConfigError
from servoqp.robot.collision import CollisionGeometry, Proximities
from servoqp.tasks.base import ControlContext
from servoqp.tasks.registry import CONSTRAINTS
from servoqp.terms import Inequality


@CONSTRAINTS.register("collision_damper")
class CollisionDamper:
    """``d_dot >= -xi (d - d_s) / (d_i - d_s)`` for every pair of the geometry within ``d_i``.

    The pairs are a :class:`~servoqp.robot.collision.CollisionGeometry`'s: each link against
    each obstacle it was given, and the self-collision pairs. A pair's distance ``d`` and its
    ``d_dot = n^T (J_1(p1) - J_2(p2)) qdot`` are computed from the true geometry at the step's
    configuration (Pinocchio's placements, coal's closest points); as a row,
    ``-n^T (J_1 - J_2) qdot <= xi (d - d_s) / (d_i - d_s)``: the distance approaches ``d_s`` no
    faster than exponentially and never crosses it (to first order in the step). A pair
    already within ``d_s`` may not come closer (its right-hand side is negative: it must move
    apart at that rate); a pair whose shapes overlap has no normal and no row (a collision
    already: the log's ``d_links`` says 0; only the base's outline ends a run as ``collided``).

    Args:
        geometry: The robot's collision geometry, with the scene's obstacles if any.
        d_influence: ``d_i``: a pair gets a row while nearer than this, m.
        d_security: ``d_s``: the distance never to cross, m (``0 <= d_s < d_i``).
        xi: Convergence speed, m/s (> 0).
    """

    def __init__(
        self, geometry: CollisionGeometry, d_influence: float, d_security: float, xi: float
    ) -> None:
        if not (math.isfinite(d_influence) and 0.0 <= d_security < d_influence):
            raise ConfigError(
                "collision damper: need 0 <= d_security < d_influence (m, finite), got "
                f"{d_security}, {d_influence}."
            )
        if not (math.isfinite(xi) and xi > 0.0):
            raise ConfigError(f"collision damper: xi must be > 0 (m/s), got {xi}.")
        self.geometry = geometry
        self.d_influence = float(d_influence)
        self.d_security = float(d_security)
        self.xi = float(xi)
        self.last: Proximities | None = None
        """The pairs of the last step within reach (their distances, for diagnostics)."""

    logged: tuple[str, ...] = ("d_links",)
    """What a controller logs of it at each step (:meth:`logged_values`)."""

    def logged_values(self) -> list[float]:
        """The nearest pair's distance at the last step, m (NaN: none within ``d_i``)."""
        if self.last is None:
            return [math.nan]
        _, distance = self.last.closest()
        return [distance if distance < self.d_influence else math.nan]

    def inequality(self, context: ControlContext) -> Inequality | None:
        """One row per pair nearer than ``d_i`` (and not overlapping), or ``None``."""
        found = self.last = self.geometry.proximities(context.q, self.d_influence)
        near = (found.distances > 0.0) & (found.distances < self.d_influence)
        if not near.any():
            return None
        scale = self.xi / (self.d_influence - self.d_security)
        G = -found.jacobians[near]
        h = scale * (found.distances[near] - self.d_security)
        return Inequality(np.ascontiguousarray(G), h)
