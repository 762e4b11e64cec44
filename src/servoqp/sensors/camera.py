"""Pinhole camera and point target (sec. 3 of the paper).

Camera frame (docs/conventions.md): ``z_c`` is the optical axis, ``y_c`` points up,
``x_c = y_c x z_c`` points to the left of the optical axis. A point ``p_c = (x, y, z)`` in that
frame has normalised image coordinates ``X = x / z``, ``Y = y / z`` and depth ``Z = z``. Pixel
coordinates follow the usual image convention (``u`` to the right, ``v`` down):

    u = cx - fx X,    v = cy - fy Y.

The feature vector of ``n`` points is ``s = (X1, Y1, ..., Xn, Yn)``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray, as_points, as_vector, positive
from servoqp.exceptions import SensorConfigError
from servoqp.sensors import _kernels

_MIN_DEPTH = 1e-9


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics.

    Attributes:
        fx: Horizontal focal length, px.
        fy: Vertical focal length, px.
        cx: Principal point, horizontal, px.
        cy: Principal point, vertical, px.
        width: Image width, px.
        height: Image height, px.
    """

    fx: float = 600.0
    fy: float = 600.0
    cx: float = 320.0
    cy: float = 240.0
    width: int = 640
    height: int = 480

    def __post_init__(self) -> None:
        positive(self.fx, "CameraIntrinsics.fx", "px")
        positive(self.fy, "CameraIntrinsics.fy", "px")
        positive(self.width, "CameraIntrinsics.width", "px")
        positive(self.height, "CameraIntrinsics.height", "px")
        for name, value, size in (("cx", self.cx, self.width), ("cy", self.cy, self.height)):
            if not 0.0 <= float(value) <= float(size):
                raise SensorConfigError(
                    f"CameraIntrinsics.{name} = {value} px must lie in the image [0, {size}] px."
                )

    @classmethod
    def from_fov(
        cls, horizontal_fov: float, width: int = 640, height: int = 480
    ) -> CameraIntrinsics:
        """Square pixels, centred principal point, a given horizontal field of view (rad)."""
        if not 0.0 < horizontal_fov < math.pi:
            raise SensorConfigError(
                f"horizontal_fov must be in (0, pi) rad, got {horizontal_fov!r} rad."
            )
        f = 0.5 * width / math.tan(0.5 * horizontal_fov)
        return cls(fx=f, fy=f, cx=0.5 * width, cy=0.5 * height, width=width, height=height)

    @property
    def horizontal_fov(self) -> float:
        """Horizontal field of view, rad (centred principal point)."""
        return 2.0 * math.atan(0.5 * self.width / self.fx)

    @property
    def vertical_fov(self) -> float:
        """Vertical field of view, rad (centred principal point)."""
        return 2.0 * math.atan(0.5 * self.height / self.fy)

    def to_pixels(self, s: FloatArray) -> FloatArray:
        """Pixel coordinates ``(n, 2)`` of ``u, v`` for normalised features ``s`` (2n,)."""
        xy = np.asarray(s, dtype=np.float64).reshape(-1, 2)
        return np.column_stack((self.cx - self.fx * xy[:, 0], self.cy - self.fy * xy[:, 1]))

    def to_normalized(self, pixels: FloatArray) -> FloatArray:
        """Normalised features ``s`` (2n,) of pixel coordinates ``(n, 2)``."""
        uv = np.asarray(pixels, dtype=np.float64).reshape(-1, 2)
        return np.column_stack(
            ((self.cx - uv[:, 0]) / self.fx, (self.cy - uv[:, 1]) / self.fy)
        ).ravel()

    @cached_property
    def bounds(self) -> FloatArray:
        """``(x_min, x_max, y_min, y_max)``: the image in normalised coordinates (no margin)."""
        x_max, y_max = (self.cx - 0.0) / self.fx, (self.cy - 0.0) / self.fy
        x_min = (self.cx - self.width + 0.0) / self.fx
        y_min = (self.cy - self.height + 0.0) / self.fy
        return np.array([x_min, x_max, y_min, y_max])

    def in_image(self, s: FloatArray, margin: float = 0.0) -> np.ndarray:
        """Per point: is it inside the image with ``margin`` pixels to spare on each side?

        ``margin <= u <= width - margin`` and ``margin <= v <= height - margin``, checked on the
        normalised coordinates (``u = cx - fx X``, ``v = cy - fy Y``).
        """
        xy = np.asarray(s, dtype=np.float64).reshape(-1, 2)
        x_max, y_max = (self.cx - margin) / self.fx, (self.cy - margin) / self.fy
        x_min = (self.cx - self.width + margin) / self.fx
        y_min = (self.cy - self.height + margin) / self.fy
        X, Y = xy[:, 0], xy[:, 1]
        return (x_min <= X) & (x_max >= X) & (y_min <= Y) & (y_max >= Y)


class Projection(NamedTuple):
    """Projection of the target points into the camera (an immutable record, built every step).

    Attributes:
        s: Normalised image coordinates ``(X1, Y1, ..., Xn, Yn)`` (2n,), dimensionless.
        depths: Depths ``Z_i`` along ``z_c`` (n,), m.
        in_image: Per point, inside the image (and in front of the camera).
    """

    s: FloatArray
    depths: FloatArray
    in_image: np.ndarray

    @property
    def in_front(self) -> np.ndarray:
        """Per point, ``Z_i > 0``."""
        return self.depths > 0.0

    @property
    def visible(self) -> bool:
        """Whether every point is in front of the camera and inside the image."""
        return all(self.in_image.tolist())  # (a few points: no numpy reduction)


@dataclass(frozen=True)
class PointTarget:
    """A target of ``n`` points fixed in the world.

    Attributes:
        points: World coordinates ``(n, 3)``, m.
    """

    points: FloatArray

    def __post_init__(self) -> None:
        object.__setattr__(self, "points", as_points(self.points, 3, "PointTarget.points"))

    @classmethod
    def square(cls, center: FloatArray, facing: float, side: float) -> PointTarget:
        """Four corners of a vertical square of side ``side`` (m) centred on ``center`` (m).

        ``facing`` (rad) is the world heading of the square's normal on the side the camera
        looks from. With ``l = (-sin facing, cos facing, 0)`` and ``u = (0, 0, 1)``, the corners
        are ``center + a (l + u), a (-l + u), a (-l - u), a (l - u)``, ``a = side / 2``.
        """
        c = as_vector(center, 3, "PointTarget.square center", error=SensorConfigError)
        a = 0.5 * positive(side, "PointTarget.square side", "m")
        lateral = np.array([-math.sin(facing), math.cos(facing), 0.0])
        up = np.array([0.0, 0.0, 1.0])
        corners = [lateral + up, -lateral + up, -lateral - up, lateral - up]
        return cls(np.array([c + a * k for k in corners]))

    @property
    def center(self) -> FloatArray:
        """Centroid of the points, m."""
        return np.asarray(self.points.mean(axis=0))


def camera_looking_at(position: FloatArray, heading: float) -> FloatArray:
    """4x4 world pose of an upright camera at ``position`` whose optical axis has ``heading``.

    ``z_c = (cos heading, sin heading, 0)``, ``y_c = (0, 0, 1)``, ``x_c = y_c x z_c``.
    """
    p = as_vector(position, 3, "camera position", error=SensorConfigError)
    z_c = np.array([math.cos(heading), math.sin(heading), 0.0])
    y_c = np.array([0.0, 0.0, 1.0])
    pose = np.eye(4)
    pose[:3, 0] = np.cross(y_c, z_c)
    pose[:3, 1] = y_c
    pose[:3, 2] = z_c
    pose[:3, 3] = p
    return pose


def desired_camera_pose(target: PointTarget, facing: float, distance: float) -> FloatArray:
    """Pose from which the camera sees the target straight on, at ``distance`` m from its centre.

    The camera sits on the target's normal of heading ``facing`` and looks back along it; its
    height is the target centre's.
    """
    d = positive(distance, "distance", "m")
    direction = np.array([math.cos(facing), math.sin(facing), 0.0])
    return camera_looking_at(target.center + d * direction, facing + math.pi)


class Camera:
    """A pinhole camera: projects world points into normalised and pixel coordinates.

    Args:
        intrinsics: Pinhole intrinsics (default 640x480 px, f = 600 px).
    """

    def __init__(self, intrinsics: CameraIntrinsics | None = None) -> None:
        self.intrinsics = intrinsics if intrinsics is not None else CameraIntrinsics()

    def project(self, T_world_camera: FloatArray, points_world: FloatArray) -> Projection:
        """Project world points seen from the camera pose ``T_world_camera`` (4x4).

        Raises:
            SensorConfigError: if a point lies in the camera's focal plane (``Z = 0``).
        """
        pose = np.asarray(T_world_camera, dtype=np.float64)
        points = np.asarray(points_world, dtype=np.float64)
        n = len(points)
        s, depths, in_image = np.empty(2 * n), np.empty(n), np.empty(n, dtype=np.bool_)
        flat = _kernels.project(
            pose, points, self.intrinsics.bounds, _MIN_DEPTH, s, depths, in_image
        )
        if flat:
            raise SensorConfigError(
                "A target point lies in the camera's focal plane (depth 0 m); it has no image."
            )
        return Projection(s, depths, in_image)
