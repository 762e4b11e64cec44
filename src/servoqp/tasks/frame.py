"""Frame task: a frame of any robot to a target pose, in SE(3) or on a subset of its axes."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError, did_you_mean
from servoqp.tasks.base import ControlContext, Task, TaskRows, TaskValue
from servoqp.tasks.registry import TASKS

AXES = ("x", "y", "z", "rx", "ry", "rz")
"""The six components of a frame error: translation, then rotation, in the frame's axes."""


def _as_placement(target: Any, where: str) -> pin.SE3:
    if isinstance(target, pin.SE3):
        return pin.SE3(target)
    matrix = np.asarray(target, dtype=np.float64)
    if matrix.shape != (4, 4) or not np.all(np.isfinite(matrix)):
        raise ConfigError(f"{where}: the target must be a pin.SE3 or a finite 4x4 matrix.")
    rotation = matrix[:3, :3]
    if not np.allclose(rotation.T @ rotation, np.eye(3), atol=1e-9) or np.linalg.det(rotation) < 0:
        raise ConfigError(f"{where}: the target's rotation block is not a rotation matrix.")
    return pin.SE3(rotation, matrix[:3, 3])


def _axes_mask(axes: str | Sequence[str], where: str) -> np.ndarray:
    names = list(AXES) if axes == "all" else ([axes] if isinstance(axes, str) else list(axes))
    for name in names:
        if name not in AXES:
            raise ConfigError(
                f"{where}: unknown axis '{name}'.{did_you_mean(name, AXES)} "
                f"Allowed: {', '.join(AXES)} or 'all'."
            )
    if not names:
        raise ConfigError(f"{where}: select at least one axis of {', '.join(AXES)}.")
    return np.array([AXES.index(name) for name in AXES if name in names])


@TASKS.register("frame", needs=("frame",))
class FrameTask(Task):
    """``e = log6(T_world_target^-1 T_world_frame)`` on the selected axes.

    The error is the twist (translation first, then rotation; m and rad) that moves the target to
    the frame in 1 s, in the frame's own axes: ``e = 0`` exactly when the frame is on the
    target. Its Jacobian over the inputs is exact: ``J = Jlog6(T_target_frame) J_frame`` with
    ``J_frame`` the frame's LOCAL Jacobian (through the unicycle map on a wheeled base). Driving
    ``edot = -gain e`` moves the frame along the geodesic to the target.

    Args:
        frame: A frame of the robot's model.
        target: ``T_world_target`` (``pin.SE3`` or 4x4); set later with :meth:`set_target`.
        axes: ``"all"``, or the components to regulate among ``x, y, z, rx, ry, rz`` (e.g.
            ``["x", "y", "z"]``: position and free orientation, for a target whose orientation
            is the frame's).
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).
    """

    def __init__(
        self,
        frame: str,
        target: Any = None,
        *,
        axes: str | Sequence[str] = "all",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        self.frame = frame
        self.rows = _axes_mask(axes, f"frame task '{self.name}'")
        self.target: pin.SE3 | None = None
        if target is not None:
            self.set_target(target)

    def set_target(self, target: Any) -> None:
        """Set ``T_world_target`` (``pin.SE3`` or 4x4 homogeneous matrix)."""
        self.target = _as_placement(target, f"frame task '{self.name}'")

    def row_count(self, nu: int) -> int:
        """One row per selected axis."""
        return len(self.rows)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``log6(T_target^-1 T_frame)[axes]`` and ``(Jlog6 J_frame)[axes]``.

        Raises:
            ConfigError: if no target was set.
        """
        return self.write(context, TaskRows.new(len(self.rows), context.nu))

    def write(self, context: ControlContext, rows: TaskRows) -> TaskValue:
        """:meth:`evaluate`, written into ``rows`` (the in-place form)."""
        if self.target is None:
            raise ConfigError(f"frame task '{self.name}': no target; call set_target first.")
        T_world_frame, J_frame = context.robot.frame_kinematics(context.q, self.frame)
        T_target_frame = self.target.actInv(T_world_frame)
        error: FloatArray = pin.log6(T_target_frame).vector
        if len(self.rows) == 6:
            np.matmul(pin.Jlog6(T_target_frame), J_frame, out=rows.J)
            rows.e[:] = error
        else:
            rows.J[:] = (pin.Jlog6(T_target_frame) @ J_frame)[self.rows]
            rows.e[:] = error[self.rows]
        return TaskValue(rows.e, rows.J)
