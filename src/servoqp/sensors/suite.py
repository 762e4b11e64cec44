"""The robot's sensors in a scene, as a controller reads them at each step.

:class:`CameraSensor` is a pinhole camera on any frame of the robot looking at the target's
points; :class:`SensorSuite` is all a robot senses (its joints' encoders with their noise, a
camera, a laser on a frame) with the faults of a real sensor: lost camera frames, a target out of
the image, the camera's own rate and its detections from pixels, latency, a low-pass on the
features. Each step's :class:`~servoqp.sensors.measurements.Measurements` carry why they are
missing, if they are (:data:`FAULTS`).
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Sequence
from typing import Any

import numpy as np

from servoqp._validation import FloatArray, all_finite
from servoqp.exceptions import ConfigError
from servoqp.robot.kinematics import in_paper_axes
from servoqp.sensors.camera import Camera
from servoqp.sensors.fiducial import JUMPED, NOT_DETECTED, MarkerCamera
from servoqp.sensors.laser import NoObstacle, Obstacle
from servoqp.sensors.measurements import FeatureFilter, Measurements
from servoqp.sensors.mounted import MountedLaser

_EMPTY = np.zeros(0)

LOST_FRAME = "camera frame lost"
OUT_OF_IMAGE = "target out of the image"
NOT_FINITE = "non-finite measurement"
FAULTS: tuple[str, ...] = ("", LOST_FRAME, OUT_OF_IMAGE, NOT_FINITE, NOT_DETECTED, JUMPED)
"""Codes of the ``fault`` column: why a step's measurements were missing (0: none)."""


class CameraSensor:
    """A pinhole camera on a frame of the robot, looking at the target's points.

    Args:
        robot: The robot carrying it (``frame_pose``).
        frame: The camera's frame (its axes: docs/conventions.md).
        camera: The intrinsics.
        points: The target's points (world, m), n x 3.
        image_noise_px: Standard deviation of the Gaussian noise on each image coordinate, px.
        seed: Seed of the image noise.
        axes: The frame's axes, ``paper`` (x left, y up) or ``opencv`` (x right, y down); the
            image features are in the paper's in both.
    """

    def __init__(
        self,
        robot: Any,
        frame: str,
        camera: Camera,
        points: FloatArray,
        image_noise_px: float = 0.0,
        seed: int = 0,
        axes: str = "paper",
    ) -> None:
        if not image_noise_px >= 0.0:
            raise ConfigError(f"image noise must be >= 0 (px), got {image_noise_px}.")
        intrinsics = camera.intrinsics
        self._noise = (
            image_noise_px / np.array([intrinsics.fx, intrinsics.fy]) if image_noise_px else None
        )
        self._rng = np.random.default_rng(seed)
        self.robot = robot
        self.frame = frame
        self.camera = camera
        self.points = np.asarray(points, dtype=np.float64)
        self.axes = axes

    @property
    def intrinsics(self) -> Any:
        """The camera's :class:`~servoqp.sensors.camera.CameraIntrinsics`."""
        return self.camera.intrinsics

    def pose(self, q: FloatArray) -> FloatArray:
        """``T_world_camera`` (4x4) at ``q``, in the paper's camera axes (x left, y up)."""
        return in_paper_axes(self.robot.frame_pose(q, self.frame), self.axes)

    def measure(self, q: FloatArray) -> tuple[FloatArray, FloatArray, bool]:
        """``s`` (in the paper's axes), the depths and whether every point is in the image."""
        projection = self.camera.project(self.pose(q), self.points)
        s = projection.s
        if self._noise is not None:
            noise = self._rng.normal(0.0, 1.0, size=(len(s) // 2, 2)) * self._noise
            s = s + noise.reshape(-1)
        return s, projection.depths, projection.visible


class SensorSuite:
    """What the robot senses: its joints (optional noise), a camera and a laser (each optional).

    Args:
        robot: The robot carrying them.
        obstacles: The scene's obstacles (the laser sees them; the base's outline meets them).
        above: What only the laser sees besides: the parts of solids within its band
            (``sensors.laser.band_m``: a shelf's board at the arm's height), projected onto
            its plane.
        camera: The camera on a frame, if any.
        laser: The laser on a frame, if any.
        joint_noise_std: Gaussian noise on the measured joint coordinates, rad or m.
        noisy_coordinates: The coordinates of ``q`` that noise applies to (the joints').
        seed: Seed of the joint noise (and, apart, of the camera's lost frames).
        camera_dropout: Probability that a camera frame is lost (a fault).
        lose_points_outside: A frame with a target point outside the image is lost.
        latency_steps: The measurements given are those of this many steps before.
        marker: The camera's features from pixels (``camera.features: detection``): the image
            rendered and the marker detected, instead of the exact projection.
        frame_period: With ``marker``: a frame every this many steps (the camera's rate below
            the control rate); the last detection serves until the next, with its age.
        feature_filter_hz: Low-pass the image features given to the controller at this
            cut-off (:class:`~servoqp.sensors.measurements.FeatureFilter`); ``None``: none.
    """

    def __init__(
        self,
        robot: Any,
        obstacles: Sequence[Obstacle] = (),
        *,
        above: Sequence[Obstacle] = (),
        camera: CameraSensor | None = None,
        laser: MountedLaser | None = None,
        joint_noise_std: float = 0.0,
        noisy_coordinates: Sequence[int] = (),
        seed: int = 0,
        camera_dropout: float = 0.0,
        lose_points_outside: bool = False,
        latency_steps: int = 0,
        marker: MarkerCamera | None = None,
        frame_period: int = 1,
        feature_filter_hz: float | None = None,
    ) -> None:
        if not joint_noise_std >= 0.0:
            raise ConfigError(f"joint noise must be >= 0 (rad or m), got {joint_noise_std}.")
        if not 0.0 <= camera_dropout <= 1.0:
            raise ConfigError(f"camera dropout is a probability, got {camera_dropout}.")
        if int(latency_steps) != latency_steps or latency_steps < 0:
            raise ConfigError(f"latency is a number of steps >= 0, got {latency_steps}.")
        self.robot = robot
        self.obstacles = list(obstacles)
        self.above = list(above)
        self._seen = self.obstacles + self.above
        """What the laser scans: the obstacles, then what it sees above them."""
        self.camera = camera
        self.laser = laser
        self.joint_noise_std = float(joint_noise_std)
        self._noisy = np.asarray(noisy_coordinates, dtype=int)
        self._rng = np.random.default_rng(seed)
        self.camera_dropout = float(camera_dropout)
        self.lose_points_outside = bool(lose_points_outside)
        self._frames = np.random.default_rng([seed, 2])  # the lost frames, apart from the noise
        self.latency_steps = int(latency_steps)
        self._delayed: deque[Measurements] = deque(maxlen=self.latency_steps + 1)
        self.marker = marker
        self.frame_period = max(1, int(frame_period))
        self._calls = 0
        self._frame: tuple[FloatArray | None, str, float] = (None, "", 0.0)
        self.feature_filter = (
            FeatureFilter(feature_filter_hz) if feature_filter_hz is not None else None
        )

    def reset(self) -> None:
        """Forget the measurements held back by the latency and the last detection (a new run)."""
        self._delayed.clear()
        self._calls = 0
        if self.marker is not None:
            self.marker.reset()
        if self.feature_filter is not None:
            self.feature_filter.reset()

    def measure(
        self,
        q: FloatArray,
        t: float,
        reference: str | None = None,
        all_obstacles: bool = False,
        reach: float = math.inf,
    ) -> Measurements:
        """Every sensor's measurement at the configuration ``q``.

        Args:
            q: The true configuration.
            t: Time, s.
            reference: The laser's reference point the controller asks for, by name.
            all_obstacles: Also measure every obstacle in view (``Measurements.obstacles``).
            reach: With ``all_obstacles``: only those nearer than this, m (the closest always).
        """
        if self.joint_noise_std > 0.0 and len(self._noisy):
            q = q.copy()
            q[self._noisy] += self._rng.normal(0.0, self.joint_noise_std, len(self._noisy))
        q = self.robot.prepare(q)
        s, depths, visible = (
            self.camera.measure(q) if self.camera is not None else (_EMPTY, _EMPTY, False)
        )
        if self.laser is not None:
            obstacle, everything = self.laser.measure(
                q, self._seen, reference, all_obstacles, reach
            )
        else:
            obstacle, everything = NoObstacle(math.inf), ()
        fault, age = "", 0.0
        if self.camera is not None:
            if self.camera_dropout > 0.0 and self._frames.random() < self.camera_dropout:
                fault = LOST_FRAME
            elif self.lose_points_outside and not visible:
                fault = OUT_OF_IMAGE
            elif self.marker is not None:  # from pixels: the corners the detector found
                if self._calls % self.frame_period == 0:  # a new frame
                    self._frame = (*self.marker.measure(self.camera.pose(q)), t)
                corners, fault, taken = self._frame
                age = t - taken
                if corners is not None:
                    s = self.camera.intrinsics.to_normalized(corners)
            if fault:  # nothing measured (visible: whether the points are in the image)
                s, depths = np.full(len(s), math.nan), np.full(len(depths), math.nan)
            elif self.feature_filter is not None and all_finite(s):  # a point behind: as is
                s = self.feature_filter.update(s, t)
        self._calls += 1
        measured = Measurements(t, q, s, depths, visible, obstacle, everything, fault, age)
        if not self.latency_steps:
            return measured
        self._delayed.append(measured)
        return self._delayed[0]  # k steps before (the first, for the first k steps)
