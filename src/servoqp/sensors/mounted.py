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
from collections.abc import Mapping, Sequence
from typing import Any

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
    """A laser fixed to a frame of any robot (:class:`~servoqp.robot.RobotModel`, or the paper's).

    Args:
        robot: The robot: ``planar_pose``, ``frame_placement``, ``point_jacobian`` over its
            inputs.
        frame: The frame that carries the laser; it scans that frame's ``xy`` plane, and the
            measurements (``alpha``, the reference points) are in its axes.
        scanner: Field of view, beams, range, noise.
        window: Radius of the echoes the closest-point fit uses, m.
        reference_point: ``P``, the point distances are measured from, ``(x, y)`` in ``frame``,
            m (default: the frame's origin). Named ``P``.
        mount: The scanner's planar pose ``(x, y, yaw)`` in ``frame`` (m, m, rad); the centre
            beam is its ``x`` axis (default: the frame itself).
        references: Further named reference points in ``frame``, m; a controller picks one by
            name (:attr:`~servoqp.controllers.base.Controller.distance_reference`).
        jacobians: Give each measurement its ``J_d = n^T J_P`` from the robot's point Jacobian.
            The paper's robot has it in closed form (eq. (13)) and does not need it.
        min_echoes: The fewest consecutive echoes that make an obstacle
            (:class:`~servoqp.sensors.laser.ObstacleExtractor`).
    """

    def __init__(
        self,
        robot: Any,
        frame: str,
        scanner: LaserScanner,
        window: float = 0.25,
        reference_point: Sequence[float] = (0.0, 0.0),
        *,
        mount: Sequence[float] = (0.0, 0.0, 0.0),
        references: Mapping[str, Sequence[float]] | None = None,
        jacobians: bool = True,
        min_echoes: int = 1,
    ) -> None:
        self.robot = robot
        self.frame = frame
        robot.frame_id(frame)  # the frame exists (a "did you mean" otherwise)
        self.scanner = scanner
        self.mount = as_vector(mount, 3, "laser mount (x, y, yaw)", error=SensorConfigError)
        self._at_frame = not self.mount.any()
        """The scanner is its frame (no offset, no yaw)."""
        self.extractor = ObstacleExtractor(
            laser_mount=self.mount, window=window, min_echoes=min_echoes
        )
        named = {"P": reference_point} if references is None else dict(references)
        self.references = {
            name: as_vector(point, 2, f"laser reference point {name}", error=SensorConfigError)
            for name, point in named.items()
        }
        self.default_reference = next(iter(self.references))
        self.jacobians = jacobians

    def reference_name(self, name: str | None = None) -> str:
        """The reference point a controller's ``name`` picks.

        That one, or the default one for ``None`` or a name this laser has not.
        """
        return name if name in self.references else self.default_reference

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

    def _scanner_pose(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        """The scanner's planar pose in the world, from its frame's ``(x, y, yaw)``."""
        if self._at_frame:
            return x, y, yaw
        lx, ly, lyaw = self.mount.tolist()
        c, s = math.cos(yaw), math.sin(yaw)
        return x + c * lx - s * ly, y + s * lx + c * ly, yaw + lyaw

    def measure(
        self,
        q: FloatArray,
        obstacles: Sequence[Obstacle],
        reference: str | None = None,
        every: bool = True,
        reach: float = math.inf,
    ) -> tuple[ObstacleReading, tuple[ObstacleMeasurement, ...]]:
        """The closest obstacle and (``every``) every obstacle seen at ``q``, closest first.

        Args:
            q: The configuration.
            obstacles: The scene's obstacles.
            reference: The reference point's name (default: :attr:`default_reference`).
            every: Measure every obstacle in view; else only the closest (one fit).
            reach: With ``every``: only the obstacles nearer than this, m, and the closest
                (the farthest any task or constraint of the controller reads).
        """
        point = self.references[self.reference_name(reference)]
        x, y, yaw = self._scanner_pose(*self.robot.planar_pose(q, self.frame))
        rows = self.scanner.readings(x, y, yaw, obstacles, self.extractor, point, every, reach)
        if not len(rows):
            return NoObstacle(self.scanner.max_range), ()
        in_frame = (
            self.robot.planar_point_jacobian(q, self.frame, point) if self.jacobians else None
        )
        if not every:
            return self.extractor.measurement(rows[0], point, in_frame), ()
        # no record of an obstacle no one reads: the rows within reach, nearest first
        found = [self.extractor.measurement(row, point, in_frame) for row in rows]
        return found[0], tuple(found)
