"""A 2-D laser on a frame of any robot: the scan, the obstacles, their distance Jacobians.

The laser scans the horizontal plane of its frame (the frame's ``z`` axis up). Each step, the
frame's planar pose ``(x, y, yaw)`` in the world places a :class:`~servoqp.sensors.LaserScanner`,
an :class:`~servoqp.sensors.ObstacleExtractor` (mounted at the frame itself) measures every
obstacle from the reference point ``P`` (fixed in the frame), and each measurement carries its
``J_d = n^T J_P``: ``n`` the unit normal from the closest point towards ``P`` and ``J_P`` the
planar velocity of ``P`` in the laser's axes, from the robot's point Jacobian over its inputs.
The same ``(d, alpha, chi)`` as on the paper robot, whose ``J_d`` (eq. (13)) this is on its own
model.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import replace
from typing import Any

import numpy as np

from servoqp._validation import FloatArray, as_vector
from servoqp.exceptions import SensorConfigError
from servoqp.sensors.laser import (
    LaserScanner,
    NoObstacle,
    Obstacle,
    ObstacleExtractor,
    ObstacleMeasurement,
    ObstacleReading,
)

UPRIGHT = 1e-6
"""The laser frame's ``z`` axis must be within this of the world's vertical (``1 - cos``)."""


class MountedLaser:
    """A laser fixed to a frame of any robot (:class:`~servoqp.robot.RobotModel`).

    Args:
        robot: The robot: ``frame_placement``, ``point_jacobian`` over its inputs.
        frame: The laser's frame; it scans that frame's ``xy`` plane, ``x`` the centre beam.
        scanner: Field of view, beams, range, noise.
        window: Radius of the echoes the closest-point fit uses, m.
        reference_point: ``P``, the point distances are measured from, ``(x, y)`` in ``frame``,
            m (default: the laser's centre).
    """

    def __init__(
        self,
        robot: Any,
        frame: str,
        scanner: LaserScanner,
        window: float = 0.25,
        reference_point: Sequence[float] = (0.0, 0.0),
    ) -> None:
        self.robot = robot
        self.frame = frame
        robot.frame_id(frame)  # the frame exists (a "did you mean" otherwise)
        self.scanner = scanner
        self.extractor = ObstacleExtractor(window=window)
        self.reference = as_vector(
            reference_point, 2, "laser reference_point", error=SensorConfigError
        )
        self._point = np.array([*self.reference.tolist(), 0.0])

    def check_upright(self, q: FloatArray) -> None:
        """Refuse a laser whose frame is not level at ``q``.

        Raises:
            SensorConfigError: naming the frame and its tilt.
        """
        up = float(self.robot.frame_placement(q, self.frame).rotation[2, 2])
        if up < 1.0 - UPRIGHT:
            tilt = math.degrees(math.acos(max(-1.0, min(1.0, up))))
            raise SensorConfigError(
                f"laser frame '{self.frame}': its z axis is {tilt:.3g} deg from the vertical; a "
                "2-D laser scans a level plane (choose a frame whose z axis points up)."
            )

    def measure(
        self, q: FloatArray, obstacles: Sequence[Obstacle]
    ) -> tuple[ObstacleReading, tuple[ObstacleMeasurement, ...]]:
        """The closest obstacle and every obstacle seen at ``q``, closest first."""
        placement = self.robot.frame_placement(q, self.frame)
        rotation, position = placement.rotation, placement.translation
        yaw = math.atan2(float(rotation[1, 0]), float(rotation[0, 0]))
        scan = self.scanner.scan((float(position[0]), float(position[1]), yaw), obstacles)
        found = self.extractor.measure_all(scan, self.reference)
        if not found:
            return NoObstacle(self.scanner.max_range), ()
        world = self.robot.point_jacobian(q, self.frame, self._point)[:2]  # 2 x nu
        c, s = math.cos(yaw), math.sin(yaw)
        in_laser = np.array([[c, s], [-s, c]]) @ world  # the planar velocity of P, laser axes
        measured = tuple(replace(o, jacobian=o.normal @ in_laser) for o in found)
        return measured[0], measured
