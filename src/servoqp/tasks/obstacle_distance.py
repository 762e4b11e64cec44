"""Distance task from geometry: ``e = d - d0`` from a point of the robot to a known obstacle."""

from __future__ import annotations

from typing import Any

import numpy as np

from servoqp._validation import as_vector
from servoqp.exceptions import ConfigError
from servoqp.sensors.laser import Circle, ConvexPolygon
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("obstacle_distance", needs=("frame",))
class ObstacleDistanceTask(Task):
    """``e = d(p) - d0`` (m), ``d`` the planar distance from a robot point to a known obstacle.

    The geometric counterpart of ``distance`` (which reads ``d`` from the laser): ``p`` is a
    point fixed in a frame of any robot, ``d`` its distance in the world ``xy`` plane to a
    circle or convex polygon (negative inside), and ``J = grad d(p)^T J_p[:2]`` with ``J_p`` the
    point's world Jacobian over the inputs. On the paper robot, ``p = O0`` (the arm's base) gives
    the ``d`` of sec. 5 from geometry.

    Args:
        obstacle: A :class:`~servoqp.sensors.Circle` or :class:`~servoqp.sensors.ConvexPolygon`.
        d0: The distance to keep, m.
        frame: The robot frame the point is fixed in.
        point: The point's coordinates in ``frame``, m.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(
        self,
        obstacle: Circle | ConvexPolygon,
        d0: float,
        frame: str,
        point: Any = (0.0, 0.0, 0.0),
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        if not isinstance(obstacle, Circle | ConvexPolygon):
            raise ConfigError(
                f"obstacle distance task: the obstacle must be a Circle or a ConvexPolygon, "
                f"got {type(obstacle).__name__}."
            )
        if not d0 > 0.0:
            raise ConfigError(f"obstacle distance task: d0 must be > 0 (m), got {d0}.")
        self.obstacle = obstacle
        self.d0 = float(d0)
        self.frame = frame
        self.point = as_vector(point, 3, "obstacle distance task: point", error=ConfigError)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``d - d0`` and ``grad d^T J_p[:2]``."""
        robot = context.robot
        p = robot.point_position(context.q, self.frame, self.point)[:2]
        gradient = self.obstacle.distance_gradient(p)
        J_p = robot.point_jacobian(context.q, self.frame, self.point)
        return TaskValue(
            np.array([self.obstacle.distance(p) - self.d0]), (gradient @ J_p[:2]).reshape(1, -1)
        )
