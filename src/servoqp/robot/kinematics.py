"""What tasks and constraints read from a robot, whatever its base: :class:`Kinematics`.

:class:`~servoqp.robot.RobotModel` implements it (any URDF, the paper's robot among them; its
inputs are Pinocchio's velocity, through the unicycle map on a unicycle base); a model of your
own may too. Every Jacobian is over the inputs.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.exceptions import SensorConfigError

REFERENCE_FRAMES = {
    "local": pin.LOCAL,
    "world": pin.WORLD,
    "local_world_aligned": pin.LOCAL_WORLD_ALIGNED,
}
"""Where a frame Jacobian's twist is expressed (Pinocchio's reference frames)."""


@dataclass(frozen=True)
class PositionLimits:
    """Position limits of the joints that have them.

    Attributes:
        configuration_indices: Where each joint's position is in the configuration (k,).
        input_indices: Where its velocity is in the input (k,).
        lower: Lower limits (k,), rad or m.
        upper: Upper limits (k,), rad or m.
        names: The joints' names.
    """

    configuration_indices: np.ndarray
    input_indices: np.ndarray
    lower: FloatArray
    upper: FloatArray
    names: tuple[str, ...] = ()


class Kinematics(Protocol):
    """The kinematic interface of a robot model, over its inputs (``nu`` of them)."""

    nu: int

    def prepare(self, q: Any) -> FloatArray:
        """Check a configuration, once per control step; returns it as checked."""

    def frame_placement(self, q: Any, frame: str) -> pin.SE3:
        """``T_world_frame``."""

    def frame_jacobian(self, q: Any, frame: str, reference: str = "local") -> FloatArray:
        """6 x nu: inputs to the frame's twist ``(v, omega)`` in ``reference``."""

    def frame_jacobian_rows(self, q: Any, frame: str, rows: tuple[int, ...]) -> FloatArray:
        """Rows of the LOCAL frame Jacobian over the inputs (``len(rows) x nu``)."""

    def frame_kinematics(self, q: Any, frame: str) -> tuple[pin.SE3, FloatArray]:
        """``T_world_frame`` (read it, do not keep it) and the LOCAL Jacobian, in one call."""

    def point_position(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """World position of a point fixed in ``frame``, m."""

    def point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """3 x nu: inputs to the world velocity of a point fixed in ``frame``."""

    def planar_pose(self, q: Any, frame: str) -> tuple[float, float, float]:
        """``(x, y, yaw)`` of a frame in the world plane (m, m, rad)."""

    def planar_point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0)) -> FloatArray:
        """2 x nu: inputs to the planar velocity of a point ``(x, y)`` fixed in ``frame``.

        In the frame's axes (a laser's reference point).
        """

    def posture_error(self, q: Any, q_ref: Any) -> tuple[FloatArray, FloatArray]:
        """``q ⊖ q_ref`` on the joints, and its Jacobian over the inputs."""

    def joint_input(self, joint: str) -> tuple[int, int]:
        """A joint's index in the configuration and in the inputs (a joint task's row)."""

    def configuration_index(self, joint: str) -> int:
        """Where a joint (by name) is in ``q``."""

    def position_limits(self) -> PositionLimits:
        """The joints' position limits."""

    def velocity_limits(self) -> FloatArray:
        """``|u_i|`` bounds (nu,), ``inf`` where none."""


CameraAxes = str
"""A camera frame's ``x`` and ``y`` (``z`` is the optical axis in both): ``paper`` (x left,
y up: docs/conventions.md) or ``opencv`` (x right, y down)."""

REDUCED_SIGNS: dict[str, FloatArray] = {
    "paper": np.array([1.0, 1.0, 1.0]),
    "opencv": np.array([-1.0, 1.0, -1.0]),
}
"""``(V_x, V_z, Omega_y)`` in the paper's axes from those of a frame with these axes."""


def in_paper_axes(pose: FloatArray, axes: CameraAxes) -> FloatArray:
    """A camera pose (4x4) with the paper's axes: an OpenCV frame turned by pi about ``z``."""
    if axes == "paper":
        return pose
    if axes != "opencv":
        raise SensorConfigError(f"camera axes must be 'paper' or 'opencv', got {axes!r}.")
    turned = np.array(pose, dtype=np.float64, copy=True)
    turned[:3, :2] = -turned[:3, :2]
    return turned
