"""Distance task (12)-(13): ``e = d - d0`` from the laser, ``J = J_d``."""

from __future__ import annotations

from typing import Any

from servoqp.exceptions import ConfigError
from servoqp.sensors.laser import ObstacleMeasurement
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.registry import TASKS


@TASKS.register("distance", needs=("laser",))
class DistanceTask(Task):
    """``e = d - d0`` (m) to the closest obstacle seen by the laser, ``J = J_d`` (1 x 4).

    ``d`` is measured from the controller's reference point (``O0`` for law (15)), and
    ``J_d = sigma [sin alpha, -Dx cos alpha, 0, 0]``. Inactive when no obstacle is in range.

    Args:
        d0: The distance to keep, m.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(self, d0: float, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        if not d0 > 0.0:
            raise ConfigError(f"distance task: d0 must be > 0 (m), got {d0}.")
        self.d0 = float(d0)

    @property
    def envelopes(self) -> dict[str, float]:
        """``d0``, the distance it regulates to."""
        return {"d0": self.d0}

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``d - d0`` and ``J_d``, or an inactive value with no obstacle."""
        obstacle = context.sensed.obstacle
        if not isinstance(obstacle, ObstacleMeasurement):
            return TaskValue.inactive(1, context.nu)
        return TaskValue.of(obstacle.d - self.d0, obstacle.distance_jacobian())
