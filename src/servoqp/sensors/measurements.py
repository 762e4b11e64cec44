"""What the sensors give a controller at one control step."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading

DistanceReference = str
"""The laser's reference point ``d`` is measured from, by name: on the paper's robot ``M``
(sec. 4) or ``O0`` (sec. 5); a laser of a scenario has one, ``P``."""


class Measurements(NamedTuple):
    """What a controller knows at one control step (an immutable record, built every step).

    Attributes:
        t: Time since the start, s.
        q: State ``[x, y, theta, q1, q5]``. The paper's laws read only ``q1`` and ``q5`` (joint
            encoders); the base pose is there for the QP modes and for logging.
        s: Image features ``(X1, Y1, ..., X4, Y4)``.
        depths: Depths of the target points, m (true depths, for the CURRENT interaction matrix).
        visible: Whether all target points are in the image.
        obstacle: The closest obstacle from the laser, measured from the controller's
            :attr:`Controller.distance_reference`.
        obstacles: Every obstacle the laser sees, closest first, for controllers that set
            ``uses_all_obstacles``, as far as their ``obstacle_reach`` (and the closest one
            always); empty otherwise.
        fault: Why this step's measurements are missing (a lost camera frame, the target
            out of the image), empty when they are all there: the simulator then asks no
            controller (the command holds and decays).
        feature_age: How old the image features are, s: 0 but with a camera from pixels at a
            frame rate below the control rate, whose last detection serves until the next.
    """

    t: float
    q: FloatArray
    s: FloatArray
    depths: FloatArray
    visible: bool
    obstacle: ObstacleReading
    obstacles: tuple[ObstacleMeasurement, ...] = ()
    fault: str = ""
    feature_age: float = 0.0


class FeatureFilter:
    """A low-pass filter of the image features: two exponential smoothings in series.

    Each stage is ``y <- y + (1 - exp(-dt / tau)) (u - y)``, ``tau = 1 / (2 pi cutoff)``, with
    ``dt`` the time since the last update (a gap of lost frames counts, so that after one the
    filter follows the new measurement at once): a critically damped second-order low-pass whose
    delay at low frequency is ``2 tau = 1 / (pi cutoff)``. The first update starts both stages
    at the measurement.

    Args:
        cutoff_hz: The cut-off frequency, Hz (> 0).
    """

    def __init__(self, cutoff_hz: float) -> None:
        if not (math.isfinite(cutoff_hz) and cutoff_hz > 0.0):
            raise ConfigError(f"feature filter: the cut-off must be > 0 Hz, got {cutoff_hz}.")
        self.cutoff_hz = float(cutoff_hz)
        self.tau = 1.0 / (2.0 * math.pi * self.cutoff_hz)
        self._state: tuple[FloatArray, FloatArray, float] | None = None

    def reset(self) -> None:
        """Forget the past (a new run)."""
        self._state = None

    def update(self, s: FloatArray, t: float) -> FloatArray:
        """The filtered features at time ``t`` (s), ``s`` measured then."""
        if self._state is None or len(self._state[0]) != len(s):
            self._state = (s.copy(), s.copy(), t)
            return np.array(s, dtype=np.float64)
        first, second, before = self._state
        gain = 1.0 - math.exp(-max(t - before, 0.0) / self.tau)
        first = first + gain * (s - first)
        second = second + gain * (first - second)
        self._state = (first, second, t)
        return np.array(second, dtype=np.float64)
