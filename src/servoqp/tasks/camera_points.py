"""Camera task on any robot: image points seen by a camera fixed to any frame (IBVS)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError
from servoqp.sensors.visual import InteractionMode, interaction_matrix
from servoqp.tasks.base import ControlContext, Task, TaskValue
from servoqp.tasks.frame import _as_placement
from servoqp.tasks.registry import TASKS


def project(T_world_camera: pin.SE3, points: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Normalised coordinates ``(x1, y1, ..., xn, yn)`` and depths of world points.

    The camera looks along its frame's ``z`` axis; ``(x, y)`` are a point's ``X/Z, Y/Z`` in the
    frame's axes (any right-handed frame with ``z`` forward: OpenCV's ``x`` right and ``y`` down,
    or the paper's ``x`` left and ``y`` up, docs/conventions.md).
    """
    in_camera = (points - T_world_camera.translation) @ T_world_camera.rotation
    depths = in_camera[:, 2]
    s = (in_camera[:, :2] / depths[:, None]).reshape(-1)
    return s, depths


@TASKS.register("camera_points", needs=("frame",))
class CameraPointsTask(Task):
    """``e = s - s*`` of points seen by a camera on ``frame``, ``J = L J_frame``.

    ``s`` are the normalised coordinates of the points (unitless: pixels divided by the focal
    length), ``L`` the interaction matrix (2n x 6) of the points and ``J_frame`` the frame's LOCAL
    Jacobian: the camera twist ``(v, omega)`` in its own axes, the convention of ``L``. With
    ``interaction="desired"``, ``L`` is taken at ``s*`` and the desired depths (constant);
    ``"current"`` at ``s`` and the current depths; ``"mean"`` their average.

    Args:
        frame: The camera's frame, its ``z`` axis the optical axis (:func:`project`).
        points: The target's points in the world, (n x 3), m (n >= 1).
        desired_pose: ``T_world_camera`` at which the points are seen as desired (``pin.SE3``
            or 4x4): ``s*`` and the desired depths are the projection from there.
        interaction: ``desired``, ``current`` or ``mean``.
        **kwargs: ``gain``, ``weight``, ``priority``, ``name``, ``during`` (:class:`Task`).

    Raises:
        ConfigError: for points behind the desired camera, or a bad shape.
    """

    def __init__(
        self,
        frame: str,
        points: Any,
        desired_pose: Any,
        *,
        interaction: str = "desired",
        **kwargs: Any,
    ) -> None:
        super().__init__(**kwargs)
        where = f"camera task '{self.name}'"
        array = np.asarray(points, dtype=np.float64)
        if array.ndim != 2 or array.shape[1] != 3 or len(array) == 0:
            raise ConfigError(
                f"{where}: points must be a list of (x, y, z), got shape {array.shape}."
            )
        if not np.all(np.isfinite(array)):
            raise ConfigError(f"{where}: points must be finite.")
        try:
            self.mode = InteractionMode(interaction)
        except ValueError:
            allowed = ", ".join(m.value for m in InteractionMode)
            raise ConfigError(
                f"{where}: interaction {interaction!r}; allowed: {allowed}."
            ) from None
        self.frame = frame
        self.points = array
        self.desired_pose = _as_placement(desired_pose, where)
        self.s_star, self.depths_star = project(self.desired_pose, array)
        if np.any(self.depths_star <= 0.0):
            raise ConfigError(f"{where}: a point lies behind the camera at the desired pose.")
        self._L_star = interaction_matrix(self.s_star, self.depths_star)

    def features(self, context: ControlContext) -> tuple[FloatArray, FloatArray]:
        """``s`` and the depths at this step."""
        return project(context.robot.frame_placement(context.q, self.frame), self.points)

    def evaluate(self, context: ControlContext) -> TaskValue:
        """``s - s*`` and ``L J_frame``."""
        T_world_camera, J_frame = context.robot.frame_kinematics(context.q, self.frame)
        s, depths = project(T_world_camera, self.points)
        if np.any(depths <= 0.0):
            behind = int(np.argmin(depths))
            return TaskValue.unevaluable(
                len(s), context.nu,
                f"point {behind} {self.points[behind].round(4).tolist()} is behind camera frame "
                f"'{self.frame}' (depth {depths[behind]:.3g} m): the task cannot be evaluated",
            )  # fmt: skip
        if self.mode is InteractionMode.DESIRED:
            L = self._L_star
        elif self.mode is InteractionMode.CURRENT:
            L = interaction_matrix(s, depths)
        else:
            L = 0.5 * (self._L_star + interaction_matrix(s, depths))
        return TaskValue(s - self.s_star, L @ J_frame)
