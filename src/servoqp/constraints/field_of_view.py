"""The camera's field of view as inequalities: the target points stay in the image."""

from __future__ import annotations

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ConfigError, SensorConfigError
from servoqp.sensors._kernels import view_rows
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.visual import interaction_matrix, reduced_interaction_matrix
from servoqp.tasks.base import ControlContext
from servoqp.tasks.camera_points import project
from servoqp.tasks.registry import CONSTRAINTS
from servoqp.terms import Inequality

AXES = ("paper", "opencv")
"""A camera frame's axes (``z`` forward in both): the paper's ``x`` left and ``y`` up
(``u = cx - fx X``), or OpenCV's ``x`` right and ``y`` down (``u = cx + fx X``)."""


@CONSTRAINTS.register("field_of_view", needs=("camera",))
class FieldOfView:
    """Every target point inside the image, ``margin`` pixels from its edges.

    In normalised coordinates each ``X_i`` stays in ``[X_min, X_max]`` and each ``Y_i`` in
    ``[Y_min, Y_max]`` (``u = cx - fx X``, ``v = cy - fy Y``). At velocity level, for each
    coordinate ``c``,

        cdot <= gain (c_max - c),    -cdot <= gain (c - c_min),

    with ``cdot = L_c(s, Z) J_arm qdot``: the rows of the true interaction matrix (current
    features and depths), whatever matrix the tasks use. A point approaches an edge no faster
    than exponentially and does not cross it (for ``gain dt <= 1``).

    Args:
        intrinsics: The camera's.
        margin: Pixels to keep from each edge, >= 0.
        gain: 1/s, > 0.
    """

    def __init__(
        self,
        intrinsics: CameraIntrinsics,
        margin: float = 20.0,
        gain: float = 1.0,
        axes: str = "paper",
    ) -> None:
        if not 0.0 <= margin < 0.5 * min(intrinsics.width, intrinsics.height):
            raise ConfigError(
                f"field of view: margin must be in [0, half the image) px, got {margin} px."
            )
        if not gain > 0.0:
            raise ConfigError(f"field of view: gain must be > 0 (1/s), got {gain}.")
        if axes not in AXES:
            raise ConfigError(
                f"field of view: axes must be one of {', '.join(AXES)}, got {axes!r}."
            )
        self.gain = float(gain)
        i = intrinsics
        if axes == "paper":  # u = cx - fx X, v = cy - fy Y
            self.x_range = ((i.cx - i.width + margin) / i.fx, (i.cx - margin) / i.fx)
            self.y_range = ((i.cy - i.height + margin) / i.fy, (i.cy - margin) / i.fy)
        else:  # OpenCV: u = cx + fx X, v = cy + fy Y
            self.x_range = ((margin - i.cx) / i.fx, (i.width - margin - i.cx) / i.fx)
            self.y_range = ((margin - i.cy) / i.fy, (i.height - margin - i.cy) / i.fy)
        self._gain_limits: tuple[np.ndarray, np.ndarray] | None = None

    def inequality(self, context: ControlContext) -> Inequality:
        """Two rows per image coordinate (16 for four points)."""
        m = context.sensed
        return self._rows(m.s, m.depths, context.camera_jacobian(), reduced=True)

    def _rows(
        self, s: FloatArray, depths: FloatArray, jacobian: FloatArray, *, reduced: bool
    ) -> Inequality:
        """``sdot = L(s, Z) J qdot`` kept from each edge: ``+-sdot <= gain (edge - s)``.

        ``L`` the interaction matrix (``reduced``: its columns ``V_x, V_z, Omega_y``), ``J``
        the camera's Jacobian over the inputs (its rows those columns' twist components).
        Compiled (:func:`servoqp.sensors._kernels.view_rows`) on two inputs or more.
        """
        gain_high, gain_low = self._limits(len(s))
        if len(s) != 2 * len(depths):
            raise SensorConfigError(
                f"depths must hold one value per point ({len(s) // 2}), got shape "
                f"{np.shape(depths)}."
            )
        if jacobian.shape[1] > 1:
            G, h = view_rows(s, depths, jacobian, reduced, self.gain, gain_high, gain_low)
            return Inequality(G, h)
        L = reduced_interaction_matrix(s, depths) if reduced else interaction_matrix(s, depths)
        rates = L @ jacobian  # numpy's matrix-vector product (the loop sums as a matrix one)
        gain_s = self.gain * s
        return Inequality(
            np.concatenate((rates, -rates)),
            np.concatenate((gain_high - gain_s, gain_s - gain_low)),
        )

    def _limits(self, size: int) -> tuple[np.ndarray, np.ndarray]:
        """``gain c_max`` and ``gain c_min`` for ``size`` coordinates (kept between steps)."""
        if self._gain_limits is None or len(self._gain_limits[0]) != size:
            high = np.tile([self.x_range[1], self.y_range[1]], size // 2)
            low = np.tile([self.x_range[0], self.y_range[0]], size // 2)
            self._gain_limits = (self.gain * high, self.gain * low)
        return self._gain_limits


class FrameFieldOfView(FieldOfView):
    """:class:`FieldOfView` for a camera on a frame of any robot, seeing world points.

    Each step the points are projected from the frame's placement (``x, y`` in its axes, ``z``
    forward) and the rows are ``L(s, Z) J_frame`` (the full interaction matrix, 2n x 6, and
    the frame's LOCAL Jacobian over the inputs).

    Args:
        intrinsics: The camera's.
        frame: The camera's frame.
        points: The world points to keep in view (n x 3), m.
        margin: Pixels to keep from each edge, >= 0.
        gain: 1/s, > 0.
        axes: The frame's axes: ``opencv`` (``x`` right, ``y`` down) or ``paper``.
    """

    def __init__(
        self,
        intrinsics: CameraIntrinsics,
        frame: str,
        points: FloatArray,
        margin: float = 20.0,
        gain: float = 1.0,
        axes: str = "opencv",
    ) -> None:
        super().__init__(intrinsics, margin, gain, axes)
        self.frame = frame
        self.points = np.asarray(points, dtype=np.float64).reshape(-1, 3)

    def inequality(self, context: ControlContext) -> Inequality:
        """Two rows per image coordinate."""
        placement, jacobian = context.robot.frame_kinematics(context.q, self.frame)
        s, depths = project(placement, self.points)
        return self._rows(s, depths, jacobian, reduced=False)
