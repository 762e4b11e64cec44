"""The camera from pixels: the target as a printed ArUco marker, rendered and detected.

:class:`MarkerRenderer` draws what the simulated camera sees: a grey image of the camera's
resolution with the marker (its black square is the target's square, on a white sheet) warped
into it by the exact planar homography from the camera's pose (OpenCV's ``warpPerspective``),
the obstacles in front of it as dark silhouettes, then optional blur and grey-level noise.

:class:`MarkerDetector` finds the marker's four corners with OpenCV's ArUco detector and
sub-pixel refinement, and returns them in the target's order (``PointTarget.square``: top
right, top left, bottom left, bottom right as the camera sees the target), in pixels. A frame
where the marker is not found, or only with another id, gives ``None``.

OpenCV comes from ``opencv-python-headless``: since OpenCV 4.7 the ArUco detector is in its
main module (``cv2.aruco.ArucoDetector``), so the contrib build is not needed, and the headless
build has no GUI dependencies.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import SensorConfigError
from servoqp.sensors.camera import Camera, CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon

ARUCO_TO_TARGET = (1, 0, 3, 2)
"""The target's point ``i`` is the detector's corner ``ARUCO_TO_TARGET[i]``. ArUco gives the
corners clockwise from the top left (top left, top right, bottom right, bottom left); the
target's square (``PointTarget.square``) is top right, top left, bottom left, bottom right."""

MARKER_PIXELS = 240
"""The side of the marker's own image, px (its cells 40 px for a 4 x 4 dictionary)."""

BACKGROUND = 110
"""The grey level of the scene behind the target."""

SILHOUETTE = 45
"""The grey level of an obstacle's silhouette."""

NOISE_BANK = 4
"""Noise images drawn once; each frame's noise is a crop of one, at a random offset."""

NOISE_PAD = 64
"""How much larger than the image the noise images are, px."""


def opencv() -> Any:
    """OpenCV, its own console logging limited to errors.

    Its ``[ WARN ]`` lines are not a servoqp user's to read: servoqp says what failed.
    """
    try:
        import cv2
    except ImportError as exc:  # pragma: no cover - a dependency of the package
        raise SensorConfigError(
            "camera.features: detection needs OpenCV (opencv-python-headless, a dependency of "
            f"servoqp): {exc}"
        ) from None
    cv2.utils.logging.setLogLevel(cv2.utils.logging.LOG_LEVEL_ERROR)
    return cv2


def dictionary(name: str) -> Any:
    """OpenCV's predefined ArUco dictionary ``name`` (``DICT_4X4_50``, ...).

    Raises:
        SensorConfigError: an unknown name, with the known ones.
    """
    cv2 = opencv()
    known = sorted(n for n in dir(cv2.aruco) if n.startswith("DICT_"))
    if name not in known:
        raise SensorConfigError(
            f"sensors.camera.marker.dictionary: unknown {name!r}; one of {', '.join(known)}."
        )
    return cv2.aruco.getPredefinedDictionary(getattr(cv2.aruco, name))


@dataclass(frozen=True)
class MarkerSpec:
    """The printed marker.

    Attributes:
        dictionary: OpenCV's ArUco dictionary.
        marker_id: The marker's id in it.
        border: The white sheet round the marker, as a fraction of its side on each side.
    """

    dictionary: str = "DICT_4X4_50"
    marker_id: int = 0
    border: float = 0.25

    def sheet(self, side: int) -> Any:
        """The printed sheet: the marker ``side`` px square, its white border round it (uint8)."""
        cv2 = opencv()
        pad = round(self.border * side)
        image = cv2.aruco.generateImageMarker(dictionary(self.dictionary), self.marker_id, side)
        sheet = np.full((side + 2 * pad, side + 2 * pad), 255, dtype=np.uint8)
        sheet[pad : pad + side, pad : pad + side] = image
        return sheet

    def __post_init__(self) -> None:
        """Refuse a marker its dictionary does not hold (OpenCV would raise when drawing it)."""
        count = len(dictionary(self.dictionary).bytesList)
        if not 0 <= self.marker_id < count:
            raise SensorConfigError(
                f"sensors.camera.marker.id = {self.marker_id}: {self.dictionary} holds the "
                f"markers 0 to {count - 1}."
            )


class MarkerRenderer:
    """The camera's image of the marker on the target's square (see the module docstring).

    Args:
        marker: The marker.
        camera: The pinhole camera (its intrinsics: the image's size).
        corners: The target's square, world ``(4, 3)`` (``PointTarget.square``'s order).
        obstacles: The scene's obstacles and their heights, drawn as silhouettes in front.
        bodies: The scene's solids, each as points of its surface (world, ``k x 3``): drawn as
            the silhouette of their convex hull, in front.
        blur_sigma_px: Gaussian blur of the image, px (0: none).
        noise_std: Gaussian noise of the grey levels (0-255; 0: none).
        seed: The noise's seed.
        background: What is seen behind the target, a grey image of the camera's size (default:
            a uniform grey, :data:`BACKGROUND`).
    """

    def __init__(
        self,
        marker: MarkerSpec,
        camera: Camera,
        corners: FloatArray,
        obstacles: Sequence[tuple[Circle | ConvexPolygon, float]] = (),
        bodies: Sequence[FloatArray] = (),
        blur_sigma_px: float = 0.0,
        noise_std: float = 0.0,
        seed: int = 0,
        background: np.ndarray | None = None,
    ) -> None:
        i = camera.intrinsics
        if background is not None and background.shape != (i.height, i.width):
            raise SensorConfigError(
                f"the background is {background.shape[1]} x {background.shape[0]} px; the "
                f"camera's image is {i.width} x {i.height}."
            )
        self.background = background
        self.marker = marker
        self.camera = camera
        self.corners = np.asarray(corners, dtype=np.float64)
        if self.corners.shape != (4, 3):
            raise SensorConfigError("camera.features: detection needs the target's four corners.")
        self.obstacles = list(obstacles)
        self.bodies = [np.asarray(points, dtype=np.float64).reshape(-1, 3) for points in bodies]
        self.blur_sigma_px = float(blur_sigma_px)
        self.noise_std = float(noise_std)
        self._rng = np.random.default_rng([seed, 3])
        i = camera.intrinsics
        # grey-level noise: crops of a bank drawn once (seeded), as fast as the rest of a frame
        self._noise = (
            np.round(self._rng.normal(0.0, self.noise_std, (NOISE_BANK, i.height + NOISE_PAD,
                                                            i.width + NOISE_PAD)))
            .astype(np.int16)
            if self.noise_std > 0.0
            else None
        )  # fmt: skip
        side = MARKER_PIXELS
        pad = round(marker.border * side)
        self.sheet = marker.sheet(side)
        low, high = pad - 0.5, pad + side - 0.5  # the square's edges: OpenCV's pixel centres
        square = np.array([[low, low], [high, low], [high, high], [low, high]], dtype=np.float32)
        # the marker's own corners, in ArUco's order
        self._square = square
        # the sheet's corners in the world (to know it is in front of the camera)
        middle = self.corners.mean(axis=0)
        self._sheet_world = middle + (self.corners - middle) * (1.0 + 2.0 * marker.border)

    @property
    def intrinsics(self) -> CameraIntrinsics:
        """The camera's intrinsics."""
        return self.camera.intrinsics

    def exact_corners(self, pose: FloatArray) -> FloatArray:
        """The target's corners in the image, px ``(4, 2)``: the exact projection."""
        projection = self.camera.project(pose, self.corners)
        return np.asarray(self.intrinsics.to_pixels(projection.s))

    def render(self, pose: FloatArray) -> np.ndarray:
        """The grey image ``(height, width)`` uint8 seen from ``T_world_camera`` = ``pose``."""
        cv2 = opencv()
        i = self.intrinsics
        if self.background is None:
            image = np.full((i.height, i.width), BACKGROUND, dtype=np.uint8)
        else:
            image = self.background.copy()
        p_c = (self._sheet_world - pose[:3, 3]) @ pose[:3, :3]
        if np.all(p_c[:, 2] > 0.05):  # the whole sheet in front of the camera
            target = self.exact_corners(pose)
            destination = target[list(ARUCO_TO_TARGET)].astype(np.float32)
            homography = cv2.getPerspectiveTransform(self._square, destination)
            if self.background is None:
                image = cv2.warpPerspective(
                    self.sheet, homography, (i.width, i.height), flags=cv2.INTER_LINEAR,
                    borderMode=cv2.BORDER_CONSTANT, borderValue=BACKGROUND,
                )  # fmt: skip
            else:  # the sheet over the background: what lies outside it stays
                cv2.warpPerspective(
                    self.sheet, homography, (i.width, i.height), dst=image,
                    flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_TRANSPARENT,
                )  # fmt: skip
            depth = float(np.mean(p_c[:, 2]))
        else:
            depth = math.inf
        for obstacle, height in self.obstacles:
            self._silhouette(image, pose, obstacle, height, depth)
        for points in self.bodies:
            self._hull(image, pose, points, depth)
        if self.blur_sigma_px > 0.0:
            image = cv2.GaussianBlur(image, (0, 0), self.blur_sigma_px)
        if self._noise is not None:
            k = int(self._rng.integers(NOISE_BANK))
            dy, dx = (int(v) for v in self._rng.integers(NOISE_PAD, size=2))
            noise = self._noise[k, dy : dy + i.height, dx : dx + i.width]
            image = np.clip(image.astype(np.int16) + noise, 0, 255).astype(np.uint8)
        return image

    def _silhouette(
        self, image: np.ndarray, pose: FloatArray, obstacle: object, height: float, depth: float
    ) -> None:
        """An obstacle's silhouette, where it stands between the camera and the target."""
        if height <= 0.0:
            return
        if isinstance(obstacle, Circle):
            angles = np.linspace(0.0, 2.0 * math.pi, 24, endpoint=False)
            ring = obstacle.center + obstacle.radius * np.column_stack(
                (np.cos(angles), np.sin(angles))
            )
        elif isinstance(obstacle, ConvexPolygon):
            ring = obstacle.vertices
        else:
            return
        points = np.vstack(
            [np.column_stack((ring, np.zeros(len(ring)))),
             np.column_stack((ring, np.full(len(ring), height)))]
        )  # fmt: skip
        self._hull(image, pose, points, depth)

    def _hull(self, image: np.ndarray, pose: FloatArray, points: FloatArray, depth: float) -> None:
        """The silhouette of the convex hull of ``points`` (world), where it is in front."""
        cv2 = opencv()
        p_c = (points - pose[:3, 3]) @ pose[:3, :3]
        if np.any(p_c[:, 2] <= 0.05) or float(np.mean(p_c[:, 2])) >= depth:
            return  # behind the camera, or behind the target
        i = self.intrinsics
        uv = np.column_stack(
            (i.cx - i.fx * p_c[:, 0] / p_c[:, 2], i.cy - i.fy * p_c[:, 1] / p_c[:, 2])
        )
        hull = cv2.convexHull(np.round(uv).astype(np.int32))
        cv2.fillConvexPoly(image, hull, SILHOUETTE)


class MarkerDetector:
    """OpenCV's ArUco detector, its corners refined to sub-pixel (see the module docstring).

    Args:
        marker: The marker looked for (its dictionary and id).
    """

    def __init__(self, marker: MarkerSpec) -> None:
        cv2 = opencv()
        self.marker = marker
        parameters = cv2.aruco.DetectorParameters()
        parameters.cornerRefinementMethod = cv2.aruco.CORNER_REFINE_SUBPIX
        parameters.cornerRefinementWinSize = 5
        parameters.cornerRefinementMaxIterations = 50
        parameters.cornerRefinementMinAccuracy = 0.005
        self._detector = cv2.aruco.ArucoDetector(dictionary(marker.dictionary), parameters)

    def detect(self, image: np.ndarray) -> FloatArray | None:
        """The marker's corners in the target's order, px ``(4, 2)``.

        ``None`` when the marker is not found, or only markers of other ids.
        """
        corners, ids, _ = self._detector.detectMarkers(image)
        if ids is None:
            return None
        for found, marker_id in zip(corners, ids.ravel(), strict=True):
            if int(marker_id) == self.marker.marker_id:
                aruco = np.asarray(found, dtype=np.float64).reshape(4, 2)
                return np.asarray(aruco[list(ARUCO_TO_TARGET)])
        return None


NOT_DETECTED = "marker not detected"
"""The fault of a frame where the detector finds no marker of the target's id."""

JUMPED = "detection rejected: corners jumped"
"""The fault of a detection whose corners moved more than the bound since the last one."""


class MarkerCamera:
    """The camera's measurement from pixels: the image rendered, the marker detected.

    Args:
        renderer: What the camera sees.
        detector: What finds the marker in it.
        max_jump_px: A detection whose corners moved more than this (px) from the last
            accepted one is rejected (a fault), and counted; ``None``: none is.

    Attributes:
        frames: Frames rendered.
        lost: Frames without the marker.
        rejected: Detections rejected for a jump.
    """

    def __init__(
        self, renderer: MarkerRenderer, detector: MarkerDetector, max_jump_px: float | None = None
    ) -> None:
        self.renderer = renderer
        self.detector = detector
        self.max_jump_px = max_jump_px
        self.reset()

    def reset(self) -> None:
        """A new run: no last detection, the counts at zero."""
        self._last: FloatArray | None = None
        self.frames = self.lost = self.rejected = 0

    def measure(self, pose: FloatArray) -> tuple[FloatArray | None, str]:
        """The target's corners detected in the image seen from ``pose``, px ``(4, 2)``.

        With the fault: empty when they were found and accepted.
        """
        self.frames += 1
        corners = self.detector.detect(self.renderer.render(pose))
        if corners is None:
            self.lost += 1
            return None, NOT_DETECTED
        if self.max_jump_px is not None and self._last is not None:
            jump = float(np.max(np.hypot(*(corners - self._last).T)))
            if jump > self.max_jump_px:
                self.rejected += 1
                return None, JUMPED
        self._last = corners
        return corners, ""


FRAMES_FILE = "camera.mp4"
"""The camera's frames of a run (``servoqp run --frames``)."""


def write_frames(
    renderer: MarkerRenderer,
    poses: Sequence[FloatArray],
    seen: Sequence[FloatArray | None],
    desired: FloatArray,
    fps: float,
    path: str,
) -> int:
    """The camera's frames as an MP4 (OpenCV's writer); how many were written.

    Each frame is rendered from its pose, the points measured drawn green (``None``: none, the
    frame's label says so) and the desired ones red.

    Raises:
        SensorConfigError: OpenCV cannot write ``path``.
    """
    cv2 = opencv()
    i = renderer.intrinsics
    writer = cv2.VideoWriter(path, cv2.VideoWriter_fourcc(*"mp4v"), fps, (i.width, i.height))
    if not writer.isOpened():
        raise SensorConfigError(f"--frames: OpenCV cannot write {path}.")
    written = 0
    try:
        for k, (pose, points) in enumerate(zip(poses, seen, strict=True)):
            frame = cv2.cvtColor(renderer.render(pose), cv2.COLOR_GRAY2BGR)
            for u, v in np.asarray(desired):
                centre = (round(float(u)), round(float(v)))
                cv2.drawMarker(frame, centre, (60, 60, 220), cv2.MARKER_CROSS, 14, 2)
            if points is not None:
                for u, v in np.asarray(points):
                    cv2.circle(frame, (round(float(u)), round(float(v))), 5, (60, 200, 60), 2)
            label = f"{k / fps:6.2f} s" + ("" if points is not None else "  no features")
            cv2.putText(frame, label, (10, 22), cv2.FONT_HERSHEY_SIMPLEX, 0.6, (0, 0, 0), 2)
            writer.write(frame)
            written += 1
    finally:
        writer.release()
    return written
