"""What the sensors give a controller at one control step."""

from __future__ import annotations

from dataclasses import dataclass

from servoqp._validation import FloatArray
from servoqp.sensors.laser import ObstacleMeasurement, ObstacleReading

DistanceReference = str
"""The laser's reference point ``d`` is measured from, by name: on the paper's robot ``M``
(sec. 4) or ``O0`` (sec. 5); a laser of a scenario has one, ``P``."""


@dataclass(frozen=True)
class Measurements:
    """What a controller knows at one control step.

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
            ``uses_all_obstacles``; empty otherwise.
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
