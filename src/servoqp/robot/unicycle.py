"""The unicycle base: input map and exact integration (docs/conventions.md).

The base is a Pinocchio ``JointModelPlanar`` whose local velocity is ``(vx, vy, omega)``. A
unicycle cannot slide sideways (``vy = 0``), so its inputs ``(v, omega)`` enter through the
constant map

    (vx, vy, omega) = B (v, omega),   B = [[1, 0], [0, 0], [0, 1]].

For constant ``(v, omega)`` the motion is an arc of circle, integrated exactly by
:func:`integrate_unicycle` (the exponential map of SE(2)). The drive wheels of a URDF, when
they are joints of the model, turn with the base (:class:`Wheels`): rolling without slipping,
``phi_left' = (v - omega track / 2) / radius`` and ``phi_right' = (v + omega track / 2) /
radius``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import RobotDescriptionError

UNICYCLE_INPUT_MAP: FloatArray = np.array([[1.0, 0.0], [0.0, 0.0], [0.0, 1.0]])
"""``B``, 3x2: planar-joint local velocity ``(vx, vy, omega)`` from the inputs ``(v, omega)``."""


def integrate_unicycle(
    x: float, y: float, theta: float, v: float, omega: float, dt: float
) -> tuple[float, float, float]:
    """Exact pose of a unicycle after ``dt`` seconds at constant ``(v, omega)``.

    ``(xdot, ydot, thetadot) = (v cos theta, v sin theta, omega)``, integrated in closed form.

    Args:
        x: Position of ``M`` along the world x axis, m.
        y: Position of ``M`` along the world y axis, m.
        theta: Heading of ``x_M`` from the world x axis, rad.
        v: Linear velocity of ``M`` along ``x_M``, m/s.
        omega: Angular velocity, rad/s.
        dt: Duration, s.

    Returns:
        The new ``(x, y, theta)``; ``theta`` is not wrapped, so it stays continuous.
    """
    dtheta = omega * dt
    if abs(dtheta) < 1e-9:
        # Second-order expansion of the arc: exact to rounding for |dtheta| < 1e-9.
        heading = theta + 0.5 * dtheta
        return x + v * dt * math.cos(heading), y + v * dt * math.sin(heading), theta + dtheta
    radius = v / omega
    new_theta = theta + dtheta
    return (
        x + radius * (math.sin(new_theta) - math.sin(theta)),
        y - radius * (math.cos(new_theta) - math.cos(theta)),
        new_theta,
    )


@dataclass(frozen=True)
class Wheels:
    """The two drive wheels of a differential-drive base, as joints of the URDF.

    Attributes:
        left: The left wheel's joint (it turns forward for ``v > 0``, about its ``+axis``).
        right: The right wheel's joint.
        radius: The wheels' radius, m (> 0).
        track: The distance between the wheels' contact points, m (> 0).
    """

    left: str
    right: str
    radius: float
    track: float

    def __post_init__(self) -> None:
        for key in ("radius", "track"):
            value = getattr(self, key)
            if not (math.isfinite(value) and value > 0.0):
                raise RobotDescriptionError(f"wheels: {key} must be > 0 (m), got {value}.")
        if self.left == self.right:
            raise RobotDescriptionError(f"wheels: left and right are one joint, '{self.left}'.")

    def rates(self) -> FloatArray:
        """``[[phi_left'], [phi_right']]`` per ``(v, omega)``: a 2 x 2 matrix, rad/m and rad."""
        half = 0.5 * self.track
        rates: FloatArray = np.array([[1.0, -half], [1.0, half]]) / self.radius
        return rates
