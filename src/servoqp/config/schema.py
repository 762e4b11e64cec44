"""Schema of a scenario YAML: robot, sensors, scene, initial state, controller, bounds, simulation.

Every key has a unit in its description; angles are in degrees where the key ends in ``_deg``,
lengths in m, times in s. Unknown keys are errors. :func:`servoqp.config.load_scenario` reads a
file against this schema and reports every error with the file, the key path and what is allowed.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
import pinocchio as pin
from pydantic import Field, PositiveFloat, field_validator, model_validator

from servoqp.config.base import DAMPER_XI, StrictModel
from servoqp.config.stack import CollisionParameters, HQPDetourParameters, TaskStackConfig
from servoqp.exceptions import ConfigError, SensorConfigError, ServoqpError
from servoqp.robot import RobotModel
from servoqp.robot.collision import (
    Solid,
    box,
    convex_band,
    convex_slice,
    cylinder,
    mesh,
    sphere,
)
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon, LaserScanner

NonNegativeFloat = Annotated[float, Field(ge=0.0)]
Point2 = tuple[float, float]


class PaperRobotConfig(StrictModel):
    """The paper's robot: its description (default: the bundled ``robot_description/``)."""

    type: Literal["paper"] = Field(
        "paper",
        description="paper: the wheeled base with the camera arm (the default); urdf: any robot.",
    )
    urdf: str | None = Field(None, description="URDF file, relative to the scenario file.")
    planar_config: str | None = Field(
        None, description="Planar-configuration YAML, relative to the scenario file."
    )


MAX_IMAGE_SIDE = 100_000

MAX_RENDERED_PIXELS = 4096 * 4096
"""The largest image the camera from pixels renders (features: detection), px: a frame of
this size and its noise bank hold about 300 MB."""

MAX_OBSTACLES = 1000
"""The most obstacles a scene holds: a laser's scan costs beams x obstacles (10,000 obstacles
made law (15) simulate 5 s in 73 s)."""

MAX_BLUR_PX = 50.0
"""The widest Gaussian blur of a rendered image, px (its kernel spans six of these)."""

MAX_OBSTACLE_HEIGHT = 100.0
"""The tallest obstacle, m (the renderer draws its silhouette)."""
"""The widest and tallest image a camera may have, px."""

MAX_BEAMS = 100_000
"""The most beams a laser scan may have (field of view / resolution)."""

MAX_STEPS = 10_000_000
"""The most control steps a run may have (duration / dt: 27.8 h at 100 Hz)."""


class IntrinsicsConfig(StrictModel):
    """Pinhole intrinsics, px."""

    fx: PositiveFloat = Field(600.0, description="Horizontal focal length, px.")
    fy: PositiveFloat = Field(600.0, description="Vertical focal length, px.")
    cx: float = Field(320.0, description="Principal point, horizontal, px.")
    cy: float = Field(240.0, description="Principal point, vertical, px.")
    width: Annotated[int, Field(gt=0, le=MAX_IMAGE_SIDE)] = Field(
        640, description="Image width, px."
    )
    height: Annotated[int, Field(gt=0, le=MAX_IMAGE_SIDE)] = Field(
        480, description="Image height, px."
    )

    @model_validator(mode="after")
    def _principal_point_in_image(self) -> IntrinsicsConfig:
        for name, value, size, side in (("cx", self.cx, self.width, "width"),
                                        ("cy", self.cy, self.height, "height")):  # fmt: skip
            if not 0.0 <= value <= size:
                raise ValueError(
                    f"{name} = {value} px must lie in the image, [0, {side}] = [0, {size}] px"
                )
        return self


class MarkerConfig(StrictModel):
    """The printed ArUco marker on the target's square (features: detection)."""

    dictionary: str = Field("DICT_4X4_50", description="OpenCV's predefined ArUco dictionary.")
    id: Annotated[int, Field(ge=0)] = Field(0, description="The marker's id in the dictionary.")
    border: Annotated[float, Field(gt=0.0, le=2.0)] = Field(
        0.25, description="The white sheet round the marker, as a fraction of its side."
    )


class CameraConfig(StrictModel):
    """A pinhole camera on a frame of the robot (its z axis the optical axis)."""

    frame: str | None = Field(
        None,
        description="The camera's frame, z forward (any robot; the paper's robot carries its "
        "own, on the arm).",
    )
    axes: Literal["opencv", "paper"] | None = Field(
        None,
        description="The frame's x and y: opencv (x right, y down: u = cx + fx X; the default "
        "on any robot) or paper (x left, y up: u = cx - fx X; the paper's robot).",
    )
    intrinsics: IntrinsicsConfig = Field(
        default_factory=IntrinsicsConfig,
        description="Focal lengths, principal point, image size, px.",
    )
    dropout: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        0.0, description="Probability that a frame is lost (no features that step; a fault)."
    )
    lose_points_outside: bool = Field(
        False,
        description="A frame with a target point outside the image is lost, as a detector "
        "loses it (a fault); false: every point is measured, as a simulation can.",
    )
    interaction: Literal["desired", "current", "mean"] = Field(
        "desired",
        description="The paper's target: interaction matrix L_red(s*) (the paper), L_red(s, Z), "
        "or their mean.",
    )
    features: Literal["projection", "detection"] = Field(
        "projection",
        description="projection: s is the exact projection of the target's points; detection: "
        "the target is a printed ArUco marker, its image rendered and its corners found by "
        "OpenCV's detector (docs/sensors.md, \"From pixels\"). The paper's robot.",
    )
    marker: MarkerConfig = Field(
        default_factory=lambda: MarkerConfig(), description="The marker (features: detection)."
    )
    image_blur_px: Annotated[float, Field(ge=0.0, le=MAX_BLUR_PX)] = Field(
        0.0, description="Gaussian blur of the rendered image, px (features: detection; at "
        "most 50).",
    )  # fmt: skip
    image_grey_noise: NonNegativeFloat = Field(
        0.0, description="Gaussian noise of the rendered image's grey levels, 0-255 "
        "(features: detection).",
    )  # fmt: skip
    frame_rate_hz: PositiveFloat | None = Field(
        None,
        description="The camera's frame rate, Hz (features: detection): between two frames the "
        "last detection serves, its age logged (feature_age); null: a frame every control step.",
    )
    max_jump_px: PositiveFloat | None = Field(
        None,
        description="A detection whose corners moved more than this since the last one is "
        "rejected (a fault) and counted, px (null: none is).",
    )
    feature_filter_hz: PositiveFloat | None = Field(
        None,
        description="Low-pass the image features given to the controller: two exponential "
        "smoothings in series (a critically damped second-order filter) of this cut-off, Hz; "
        "they lag by 1 / (pi f) s. Smooths the pixels' noise (null: none).",
    )

    def suite_arguments(self, dt: float) -> dict[str, Any]:
        """The sensor suite's arguments for this camera, at control steps of ``dt`` s.

        Its lost frames, its filter and its frame rate (:class:`~servoqp.sensors.SensorSuite`).
        """
        return {"camera_dropout": self.dropout, "lose_points_outside": self.lose_points_outside,
                "feature_filter_hz": self.feature_filter_hz,
                "frame_period": self.frame_period(dt)}  # fmt: skip

    def frame_period(self, dt: float, default_hz: float | None = None) -> int:
        """Control steps (of ``dt`` s) between two frames, at ``frame_rate_hz``.

        Without one: at ``default_hz``, or every step.
        """
        rate = self.frame_rate_hz if self.frame_rate_hz is not None else default_hz
        return 1 if rate is None else max(1, round(1.0 / (rate * dt)))

    def on(self, robot: RobotModel) -> tuple[str, CameraIntrinsics, str]:
        """The camera on ``robot``: its frame, intrinsics and axes.

        Where it names no frame, the camera the robot's description names, in its axes.

        Raises:
            ConfigError: a frame the robot has not, or none named anywhere.
        """
        frame = self.frame or robot.named_frames.get("camera")
        if frame is None:
            raise ConfigError(
                "sensors.camera.frame: the robot's description names no camera; give its frame."
            )
        try:
            robot.frame_id(frame)
        except ServoqpError as exc:
            raise ConfigError(f"sensors.camera: {exc}") from None
        axes = self.axes or (robot.camera_axes if self.frame is None else "opencv")
        return frame, CameraIntrinsics(**self.intrinsics.model_dump()), axes


class LaserConfig(StrictModel):
    """A 2-D laser range finder on a frame of the robot; it scans the frame's level xy plane."""

    frame: str | None = Field(
        None,
        description="The laser's frame, z up, x the centre beam (any robot; the paper's robot "
        "carries its own, on the base).",
    )
    reference_point: tuple[float, float] | None = Field(
        None,
        description="The point distances are measured from, (x, y) in the frame, m (any robot; "
        "default its origin). The paper's robot measures from M or O0, as its law asks.",
    )

    fov_deg: Annotated[float, Field(gt=0.0, le=360.0)] = Field(
        360.0, description="Field of view, deg, centred on the laser's x axis."
    )
    resolution_deg: PositiveFloat = Field(0.5, description="Angle between beams, deg.")
    max_range: PositiveFloat = Field(10.0, description="Maximum range, m.")
    min_range: NonNegativeFloat = Field(0.02, description="Minimum range, m.")
    noise_std: NonNegativeFloat = Field(0.0, description="Gaussian range noise, m.")
    window: PositiveFloat = Field(
        0.25, description="Radius of the echoes used to fit the closest obstacle, m."
    )
    min_echoes: Annotated[int, Field(ge=1, le=100)] = Field(
        2,
        description="The fewest consecutive echoes that make an obstacle: a lone echo (a "
        "spurious return) is none. 1: every echo counts.",
    )
    dropout: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        0.0, description="Probability that a beam returns no echo (each beam, each scan)."
    )
    spurious: Annotated[float, Field(ge=0.0, le=1.0)] = Field(
        0.0,
        description="Probability that a beam returns a spurious echo, its range uniform in "
        "[min_range, max_range] (each beam, each scan).",
    )
    band_m: tuple[NonNegativeFloat, NonNegativeFloat] | None = Field(
        None,
        description="Also see every solid's part between these heights above the floor, "
        "[low, high] m, projected onto the scan's plane (a 3-D sensor's points flattened into "
        "the scan: a shelf's board at the arm's height); the base's outline still meets only "
        "what crosses the scan's plane. null: the plane only.",
    )

    @model_validator(mode="after")
    def _band(self) -> LaserConfig:
        if self.band_m is not None and not self.band_m[0] <= self.band_m[1] <= 1000.0:
            raise ValueError(
                f"band_m: [low, high] with low <= high <= 1000, got {list(self.band_m)}"
            )
        return self

    def scanner(self, seed: int) -> LaserScanner:
        """The scanner of this laser, its noise seeded by ``seed``."""
        return LaserScanner(
            fov=math.radians(self.fov_deg), resolution=math.radians(self.resolution_deg),
            max_range=self.max_range, min_range=self.min_range, noise_std=self.noise_std,
            seed=seed, dropout=self.dropout, spurious=self.spurious,
        )  # fmt: skip

    @model_validator(mode="after")
    def _beams(self) -> LaserConfig:
        if self.min_range >= self.max_range:
            raise ValueError(
                f"min_range ({self.min_range} m) must be below max_range ({self.max_range} m)"
            )
        if self.resolution_deg > self.fov_deg:
            raise ValueError(
                f"the resolution ({self.resolution_deg} deg) is wider than the field of view "
                f"({self.fov_deg} deg): a scan needs at least one beam"
            )
        beams = self.fov_deg / self.resolution_deg
        if beams > MAX_BEAMS:
            raise ValueError(
                f"{self.fov_deg} deg at {self.resolution_deg} deg is {beams:.3g} beams; at most "
                f"{MAX_BEAMS} (a resolution of at least {self.fov_deg / MAX_BEAMS:.3g} deg)"
            )
        return self


class TargetConfig(StrictModel):
    """A vertical square of four points, seen straight on at the desired pose."""

    center: Point2 = Field(description="Centre of the square in the world plane (x, y), m.")
    height: float | None = Field(
        None, description="Height of the centre, m; default: the camera's height (at the start)."
    )
    facing_deg: float = Field(
        description="Heading of the square's normal, on the side the camera looks from, deg."
    )
    side: PositiveFloat = Field(0.5, description="Side of the square, m.")
    desired_distance: PositiveFloat = Field(
        1.0, description="Distance from the centre to the desired camera pose (Z*), m."
    )


class CircleConfig(StrictModel):
    """A vertical cylinder."""

    type: Literal["circle"]
    center: Point2 = Field(description="Centre (x, y), m.")
    radius: PositiveFloat = Field(description="Radius, m.")
    height: Annotated[float, Field(gt=0.0, le=MAX_OBSTACLE_HEIGHT)] = Field(
        0.35, description="Height, m (drawing and the camera's silhouettes; at most 100)."
    )

    def build(self) -> Circle:
        """The obstacle the laser sees."""
        return Circle(np.array(self.center), self.radius)


class PolygonConfig(StrictModel):
    """A vertical prism on a convex polygon."""

    type: Literal["polygon"]
    vertices: list[Point2] = Field(min_length=3, description="Corners (x, y) in order, m.")
    height: Annotated[float, Field(gt=0.0, le=MAX_OBSTACLE_HEIGHT)] = Field(
        0.35, description="Height, m (drawing and the camera's silhouettes; at most 100)."
    )

    @model_validator(mode="after")
    def _convex(self) -> PolygonConfig:
        try:
            ConvexPolygon(np.array(self.vertices))  # the obstacle's own check, said here
        except SensorConfigError as exc:
            raise ValueError(str(exc).removeprefix("ConvexPolygon.").rstrip(".")) from None
        return self

    def build(self) -> ConvexPolygon:
        """The obstacle the laser sees."""
        return ConvexPolygon(np.array(self.vertices))


Size = Annotated[float, Field(gt=0.0, le=MAX_OBSTACLE_HEIGHT)]
"""A solid's side, radius or height, m (at most 100)."""

Place = Annotated[float, Field(ge=-1e4, le=1e4)]
"""A coordinate of a solid, m (within 10 km of the origin)."""


class _Solid(StrictModel):
    """An obstacle in 3-D: its solid, and the slice of it the laser sees."""

    def solid(self, name: str, base: Path | None = None) -> Solid:
        """The obstacle as a solid (a file's relative to ``base``)."""
        raise NotImplementedError

    def slice(self, z: float) -> Circle | ConvexPolygon | None:
        """Its section by the plane at height ``z``, or ``None``."""
        raise NotImplementedError

    def slice_of(self, body: Solid, z: float) -> Circle | ConvexPolygon | None:
        """Its section by the plane at height ``z``, given its solid ``body``, or ``None``."""
        return self.slice(z)

    def band_of(self, body: Solid, low: float, high: float) -> Circle | ConvexPolygon | None:
        """Its part between heights ``low`` and ``high``, seen from above, or ``None``."""
        raise NotImplementedError


class BoxConfig(_Solid):
    """A box (a table's top, a shelf's board, a leg), turned about the vertical.

    The laser sees its slice at the scan's height (a rectangle), if it crosses it.
    """

    type: Literal["box"]
    center: tuple[Place, Place, Place] = Field(description="Centre (x, y, z), m.")
    size: tuple[Size, Size, Size] = Field(description="Sides along its x, y, z, m.")
    yaw_deg: float = Field(0.0, ge=-360.0, le=360.0, description="Turn about the vertical, deg.")

    def solid(self, name: str, base: Path | None = None) -> Solid:
        """The box as a solid."""
        return box(name, self.center, self.size, math.radians(self.yaw_deg))

    def band_of(self, body: Solid, low: float, high: float) -> ConvexPolygon | None:
        """Its rectangle where it reaches between ``low`` and ``high``, else ``None``."""
        z = min(max(self.center[2], low), high)  # its height in the band nearest its centre
        return self.slice(z)

    def slice(self, z: float) -> ConvexPolygon | None:
        """Its section by the plane at height ``z``: its rectangle, or ``None``."""
        if abs(z - self.center[2]) > 0.5 * self.size[2]:
            return None
        c, s = math.cos(math.radians(self.yaw_deg)), math.sin(math.radians(self.yaw_deg))
        hx, hy = 0.5 * self.size[0], 0.5 * self.size[1]
        corners = [(-hx, -hy), (hx, -hy), (hx, hy), (-hx, hy)]  # counter-clockwise
        x, y = self.center[0], self.center[1]
        return ConvexPolygon(
            np.array([[x + c * a - s * b, y + s * a + c * b] for a, b in corners])
        )


class SphereConfig(_Solid):
    """A ball. The laser sees its slice at the scan's height (a circle), if it crosses it."""

    type: Literal["sphere"]
    center: tuple[Place, Place, Place] = Field(description="Centre (x, y, z), m.")
    radius: Size = Field(description="Radius, m.")

    def solid(self, name: str, base: Path | None = None) -> Solid:
        """The ball as a solid."""
        return sphere(name, self.center, self.radius)

    def band_of(self, body: Solid, low: float, high: float) -> Circle | None:
        """Its widest section between ``low`` and ``high``, or ``None``."""
        return self.slice(min(max(self.center[2], low), high))

    def slice(self, z: float) -> Circle | None:
        """Its section by the plane at height ``z``: a circle, or ``None``."""
        offset = z - self.center[2]
        if abs(offset) >= self.radius:
            return None
        return Circle(np.array(self.center[:2]), math.sqrt(self.radius**2 - offset**2))


class CylinderConfig(_Solid):
    """A vertical cylinder from any height (a pillar, a lamp's shade).

    (``circle`` is one from the floor.) The laser sees it where it crosses the scan's height.
    """

    type: Literal["cylinder"]
    center: tuple[Place, Place] = Field(description="Axis (x, y), m.")
    radius: Size = Field(description="Radius, m.")
    bottom: Annotated[float, Field(ge=0.0, le=MAX_OBSTACLE_HEIGHT)] = Field(
        0.0, description="Height of its lower face, m."
    )
    height: Size = Field(description="Height, m.")

    def solid(self, name: str, base: Path | None = None) -> Solid:
        """The cylinder as a solid."""
        return cylinder(name, self.center, self.radius, self.bottom, self.height)

    def band_of(self, body: Solid, low: float, high: float) -> Circle | None:
        """Its circle where it reaches between ``low`` and ``high``, else ``None``."""
        return self.slice(min(max(self.bottom + 0.5 * self.height, low), high))

    def slice(self, z: float) -> Circle | None:
        """Its section by the plane at height ``z``: its circle, or ``None``."""
        if not self.bottom <= z <= self.bottom + self.height:
            return None
        return Circle(np.array(self.center), self.radius)


MESH_SUFFIXES = (".stl", ".obj", ".dae")
"""The mesh files a scene's obstacle may be read from (coal's loader; meshcat draws them)."""


class MeshConfig(_Solid):
    """An obstacle read from a mesh file (STL, OBJ, DAE), as its convex hull.

    The links and the laser meet the mesh's convex hull: a chair or an arch is given as its
    convex parts, each a mesh of its own (a warning says when a mesh is far from convex). The
    laser sees the hull's slice at the scan's height, if it crosses it.
    """

    type: Literal["mesh"]
    file: str = Field(description="The mesh file, relative to the scenario file.")
    position: tuple[Place, Place, Place] = Field(
        (0.0, 0.0, 0.0), description="Where the mesh's origin stands (x, y, z), m."
    )
    rpy_deg: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0),
        description="The mesh's roll, pitch, yaw (about x, y, z of the world, in that order), "
        "deg (a mesh drawn y-up: roll 90).",
    )
    scale: (
        Annotated[float, Field(gt=0.0, le=1000.0)]
        | tuple[
            Annotated[float, Field(gt=0.0, le=1000.0)],
            Annotated[float, Field(gt=0.0, le=1000.0)],
            Annotated[float, Field(gt=0.0, le=1000.0)],
        ]
    ) = Field(1.0, description="Its scale, one factor or one per axis (a mesh in mm: 0.001).")

    @field_validator("file")
    @classmethod
    def _kind(cls, file: str) -> str:
        if Path(file).suffix.lower() not in MESH_SUFFIXES:
            raise ValueError(
                f"{file!r} is not a mesh file servoqp reads: {', '.join(MESH_SUFFIXES)}"
            )
        return file

    def solid(self, name: str, base: Path | None = None) -> Solid:
        """The mesh's convex hull, placed (``file`` relative to ``base``).

        Raises:
            ValueError: the file cannot be read as a mesh (see
                :func:`~servoqp.robot.collision.mesh`).
        """
        path = Path(self.file)
        if base is not None and not path.is_absolute():
            path = base / path
        rotation = pin.rpy.rpyToMatrix(*(math.radians(a) for a in self.rpy_deg))
        scale = self.scale if isinstance(self.scale, tuple) else (self.scale,) * 3
        return mesh(name, path, pin.SE3(rotation, np.array(self.position, float)), scale)

    def slice_of(self, body: Solid, z: float) -> ConvexPolygon | None:
        """The hull's section by the plane at height ``z``, or ``None``."""
        corners = convex_slice(body, z)
        return None if corners is None else ConvexPolygon(corners)

    def band_of(self, body: Solid, low: float, high: float) -> ConvexPolygon | None:
        """The hull's part between ``low`` and ``high``, seen from above, or ``None``."""
        corners = convex_band(body, low, high)
        return None if corners is None else ConvexPolygon(corners)


SolidConfig = BoxConfig | SphereConfig | CylinderConfig | MeshConfig
"""An obstacle given as a solid (the laser sees its slice)."""

ObstacleConfig = Annotated[
    CircleConfig | PolygonConfig | BoxConfig | SphereConfig | CylinderConfig | MeshConfig,
    Field(discriminator="type"),
]


class SceneConfig(StrictModel):
    """What is around the robot: obstacles and, for the paper's camera, a target."""

    target: TargetConfig | None = Field(
        None,
        description="The four-point target the camera servoes on (visual_points, pan_centring; "
        "the paper's robot: required; any robot: with sensors.camera).",
    )
    obstacles: list[ObstacleConfig] = Field(
        default_factory=list,
        max_length=MAX_OBSTACLES,
        description="Vertical circles and convex polygons on the world's xy plane (the laser "
        "sees them whole), and solids: boxes, spheres, cylinders from any height, meshes (the "
        "laser sees their slice at its height); at most 1000: each scan casts every beam against "
        "every obstacle.",
    )


class InitialConfig(StrictModel):
    """The initial configuration: a posture, the joints that differ, the base's pose."""

    posture: str | None = Field(
        None,
        description="neutral (zero joint angles), a posture of the SRDF (default, "
        "half_sitting, ...); default: neutral, and on the paper's robot its home (q1 = 90 deg, "
        "the arm forward).",
    )
    x: float | None = Field(None, description="A planar or unicycle base's x, m (default 0).")
    y: float | None = Field(None, description="A planar or unicycle base's y, m (default 0).")
    theta_deg: float | None = Field(
        None, description="A planar or unicycle base's heading, deg (default 0)."
    )
    joints: dict[str, float] = Field(
        default_factory=dict,
        description="Values replacing the posture's, by joint: rad (revolute), m (prismatic).",
    )
    joints_deg: dict[str, float] = Field(
        default_factory=dict,
        description="Values replacing the posture's, by revolute joint, deg (the paper's robot: "
        "q1, q5).",
    )


class Method1Config(StrictModel):
    """Method 1 (sec. 4): pan platform, laws (7), (8) combined by (9).

    The parameters of :class:`~servoqp.controllers.method1.PanPlatformController`, defined
    here only (the law reads them).
    """

    law: Literal["method1"] = "method1"
    lambda2: PositiveFloat = Field(1.0, description="Gain of e1dot = -lambda2 e1, 1/s.")
    lambda_final: PositiveFloat = Field(0.5, description="Gain of the final task (2), 1/s.")
    d_plus: PositiveFloat = Field(5.0, description="Envelope xi_+ (slow-down starts), m.")
    d0: PositiveFloat = Field(3.0, description="Envelope xi_0 (mu starts rising), m.")
    d_minus: PositiveFloat = Field(2.0, description="Envelope xi_- (mu = 1, v = v_sec), m.")
    v_max: PositiveFloat = Field(0.9, description="Free-space linear velocity, m/s.")
    v_sec: PositiveFloat = Field(0.5, description="Security velocity on xi_-, m/s.")
    acceleration_time: PositiveFloat = Field(
        1.0, description="Time constant of the start-up v = v_max (1 - exp(-t/T)), s."
    )
    phi_bar: Literal["bisector", "printed"] = Field(
        "bisector", description="phi_bar = (1 - exp(-t)/2) phi (bisector) or (1 - exp(-t)) phi."
    )
    alpha_bar: Literal["bisector", "printed"] = Field(
        "bisector", description="alpha_bar = alpha (1 - exp(-(t - t0))/2) or (1 - exp(-(t - t0)))."
    )
    phi_end_deg: PositiveFloat = Field(
        3.0, description="|q1 - 90| the arm must exceed before q1 = 90 ends the avoidance, deg."
    )
    final_switch_error: PositiveFloat = Field(
        0.67, description="||C (s - s*)|| below which the full-rank task (2) takes over."
    )

    @model_validator(mode="after")
    def _envelopes(self) -> Method1Config:
        if not self.d_minus < self.d0 < self.d_plus:
            raise ValueError(
                "the envelopes need d_minus < d0 < d_plus (m); got "
                f"{self.d_minus}, {self.d0}, {self.d_plus}"
            )
        if self.v_sec > self.v_max:
            raise ValueError(f"v_sec ({self.v_sec} m/s) must not exceed v_max ({self.v_max} m/s)")
        return self


class Law15Config(StrictModel):
    """Method 2 (sec. 5): mixed task function (14), law (15).

    The parameters of :class:`~servoqp.controllers.law15.MixedTaskController` and of
    ``paper15-qp``, defined here only (the laws read them).
    """

    law: Literal["law15"] = "law15"
    lam: PositiveFloat = Field(0.1, alias="lambda", description="Gain of law (15), 1/s.")
    q5_star_deg: float = Field(0.0, description="q5*, the desired joint-5 angle, deg.")
    d0: PositiveFloat = Field(0.6, description="Envelope xi_0 (followed), m.")
    d_plus: PositiveFloat = Field(0.7, description="Envelope xi_+ (mu starts rising), m.")

    @model_validator(mode="after")
    def _envelopes(self) -> Law15Config:
        if not self.d0 < self.d_plus:
            raise ValueError(
                f"the envelopes need d0 < d_plus (m); got d0 = {self.d0}, d_plus = {self.d_plus}"
            )
        return self


class Law16Config(StrictModel):
    """The redundancy-formalism variant (16), combined by (9).

    The parameters of :class:`~servoqp.controllers.law16.RedundancyController` and of
    ``paper16-qp``, defined here only (the laws read them).
    """

    law: Literal["law16"] = "law16"
    lambda_vs: PositiveFloat = Field(0.1, description="Gain of qdot_VS = -lambda_VS e_VS, 1/s.")
    lambda_av: PositiveFloat = Field(1.0, description="Gain of qdot_AV = -lambda_AV e_AV, 1/s.")
    beta_vs: PositiveFloat = Field(1.0, description="Weight of g_VS (joint centring).")
    beta_av: PositiveFloat = Field(1.0, description="Weight of g_AV (image error).")
    q1_star_deg: float = Field(90.0, description="q1* of h_VS, deg.")
    q5_star_deg: float = Field(0.0, description="q5* of h_VS, deg.")
    d0: PositiveFloat = Field(0.6, description="Envelope xi_0: e_d = d - d0, m.")
    d_minus: PositiveFloat = Field(0.5, description="Envelope xi_- (mu = 1), m.")

    @model_validator(mode="after")
    def _envelopes(self) -> Law16Config:
        if not self.d_minus < self.d0:
            raise ValueError(
                f"the envelopes need d_minus < d0 (m); got d_minus = {self.d_minus}, "
                f"d0 = {self.d0}"
            )
        return self


class Paper15QPConfig(Law15Config):
    """Law (15) posed as a QP over servoqp's tasks (the same command, by a QP backend)."""

    law: Literal["paper15-qp"] = "paper15-qp"  # type: ignore[assignment]
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")


class Paper16QPConfig(Law16Config):
    """The variant (16) as two strict hierarchies blended by (9)."""

    law: Literal["paper16-qp"] = "paper16-qp"  # type: ignore[assignment]
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")


class HQPConfig(StrictModel):
    """The paper's task under a strict hierarchy with hard bounds and the obstacle damper.

    The parameters of the preset :func:`~servoqp.controllers.hqp.hqp`, defined here only; its
    velocity bounds are the scenario's ``bounds``.
    """

    law: Literal["hqp"] = "hqp"
    lam: PositiveFloat = Field(0.1, alias="lambda", description="Gain of the visual task, 1/s.")
    q5_star_deg: float = Field(0.0, description="Target of the joint-5 regularisation, deg.")
    q5_gain: PositiveFloat = Field(0.5, description="Gain of the joint-5 regularisation, 1/s.")
    d_influence: PositiveFloat = Field(0.7, description="The damper acts below this d, m.")
    d_security: PositiveFloat = Field(0.6, description="The distance never crossed, m.")
    xi: PositiveFloat = Field(DAMPER_XI, description="Damper speed, m/s.")
    joint_limit_gain: PositiveFloat = Field(1.0, description="Velocity-level joint limits, 1/s.")
    field_of_view_margin_px: NonNegativeFloat | None = Field(
        None,
        description="Keep every target point this many pixels inside the image, as hard rows "
        "(null: no field-of-view constraint).",
    )
    field_of_view_gain: PositiveFloat = Field(1.0, description="Field-of-view rows' gain, 1/s.")
    detour: HQPDetourParameters | None = Field(
        None,
        description="Go round an obstacle in the way, on one side kept, as a level above the "
        "visual task (null: no detour; {} its defaults).",
    )
    collision: CollisionParameters | None = Field(
        None,
        description="Keep every link from the scene's obstacles and from each other, as hard "
        "rows (the collision_damper constraint's; null: only the base, by its laser).",
    )
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")

    @model_validator(mode="after")
    def _envelopes(self) -> HQPConfig:
        if not self.d_security < self.d_influence:
            raise ValueError(
                f"the damper needs d_security < d_influence (m); got {self.d_security}, "
                f"{self.d_influence}"
            )
        return self


ControllerConfig = Annotated[
    Method1Config
    | Law15Config
    | Law16Config
    | Paper15QPConfig
    | Paper16QPConfig
    | HQPConfig
    | TaskStackConfig,
    Field(discriminator="law"),
]


class SimulationConfig(StrictModel):
    """How to run."""

    dt: PositiveFloat = Field(0.01, description="Control period, s.")
    duration: PositiveFloat = Field(60.0, description="Simulated time, s.")
    integrator: Literal["exact", "euler"] = Field(
        "exact",
        description="exact: the robot's exact motion at the command (the unicycle arc); euler: "
        "first order, the heading held over a period (a planar or unicycle base).",
    )
    saturation: Literal["clip", "scale"] = Field(
        "clip", description="clip: each input at its bound; scale: the whole command."
    )
    stop_on_collision: bool = Field(
        True,
        description="End the run when the base's footprint touches an obstacle (and, where "
        "link_collisions, any link of the robot).",
    )
    link_collisions: bool | None = Field(
        None,
        description="Check each step every link of the robot's collision geometry against "
        "every obstacle in 3-D (a touch ends the run collided); null: where the robot has "
        "collision geometry and the scene a box, sphere, cylinder or mesh; true needs the "
        "geometry.",
    )
    image_noise_px: NonNegativeFloat = Field(
        0.0, description="Gaussian noise on each measured image coordinate, px."
    )
    joint_noise_std: NonNegativeFloat = Field(
        0.0,
        description="Gaussian noise on the measured joint positions of any robot: rad "
        "(revolute), m (prismatic).",
    )
    seed: Annotated[int, Field(ge=0, lt=2**64)] = Field(
        0, description="Seed of the laser, image and joint noise (0 to 2^64 - 1)."
    )
    stop_on_failure: bool = Field(
        True,
        description="End the run when the controller fails (a failed solve); else command "
        "zero and go on (the run still ends solver_failed).",
    )
    latency_steps: Annotated[int, Field(ge=0, le=1000)] = Field(
        0, description="The controller sees the measurements of this many steps before."
    )
    rate_limits: dict[str, PositiveFloat] = Field(
        default_factory=dict,
        description="Actuator rate limits by input name, (m/s)/s or (rad/s)/s: each applied "
        "input changes by at most limit * dt a step (from rest at the start).",
    )
    hold_time_constant_s: PositiveFloat = Field(
        0.5,
        description="On a lost or non-finite measurement the controller is not asked: the "
        "applied command decays to zero with this time constant, s, until the data returns.",
    )
    stall_window_s: PositiveFloat | None = Field(
        20.0,
        description="End the run stalled (a deadlock) when, over this window, its error stays "
        "above stall_error and falls by less than 1 % while the base moves less than "
        "stall_motion, s (null: never).",
    )
    stall_motion: PositiveFloat = Field(
        0.01,
        description="The base's displacement over the window below which it stands still, m "
        "(a robot without a base: every coordinate's, m or rad).",
    )
    stall_error: PositiveFloat = Field(
        0.05,
        description="The error above which a still robot is stalled, not converged: ||s - s*|| "
        "with a camera on a target, else the sum of the logged task errors.",
    )

    @model_validator(mode="after")
    def _steps(self) -> SimulationConfig:
        if self.duration < self.dt:
            raise ValueError(
                f"the duration ({self.duration} s) is shorter than one step (dt = {self.dt} s)"
            )
        steps = self.duration / self.dt
        if steps > MAX_STEPS:
            raise ValueError(
                f"{self.duration} s at dt = {self.dt} s is {steps:.3g} steps; at most "
                f"{MAX_STEPS} (a longer dt, or a shorter duration)"
            )
        return self


class OutputsConfig(StrictModel):
    """What a run writes (``servoqp run``'s options override these)."""

    figures: bool = Field(True, description="Draw the figures (PNG) into figures/.")
    viewer: Literal["none", "html"] = Field(
        "none",
        description="html: also write viewer.html, a self-contained 3-D animation of the run "
        "(meshcat) that opens in a browser without a server.",
    )


# --------------------------------------------------------------------------- any robot
class WheelsConfig(StrictModel):
    """The drive wheels of a unicycle base, as joints of the URDF."""

    left: str = Field(description="The left wheel's joint (turns forward about +axis).")
    right: str = Field(description="The right wheel's joint.")
    radius: float = Field(gt=0.0, description="Wheel radius, m.")
    track: float = Field(gt=0.0, description="Distance between the wheels' contacts, m.")


class AddedFrameConfig(StrictModel):
    """A frame added to the URDF's model, fixed to one of its frames."""

    name: str = Field(description="The new frame's name.")
    parent: str = Field(description="The frame it is fixed to (a link, a joint, a sensor).")
    position: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0), description="Its position in the parent frame, m."
    )
    rpy_deg: tuple[float, float, float] = Field(
        (0.0, 0.0, 0.0),
        description="Its roll, pitch, yaw in the parent frame (R = Rz Ry Rx), deg.",
    )


class URDFRobotConfig(StrictModel):
    """Any robot: a URDF file, or a robot of the example-robot-data package."""

    type: Literal["urdf"] = Field(description="urdf: any robot (paper: the paper's).")
    urdf: str | None = Field(None, description="URDF file, relative to the scenario file.")
    example_robot_data: str | None = Field(
        None,
        description="Instead of urdf: a robot of example-robot-data (panda, ur5, talos, ...).",
    )
    base: Literal["fixed", "floating", "planar", "unicycle"] | None = Field(
        None,
        description="The tree's root: fixed (an arm), floating (a free flyer: a humanoid), "
        "planar (x, y, theta), or unicycle (a wheeled base driven by v and omega: differential "
        "drive; lock its wheel joints with locked_joints). Default: fixed for a URDF, the "
        "package's own for example-robot-data (floating for talos).",
    )
    srdf: str | None = Field(
        None, description="SRDF whose postures (group_state) become named postures."
    )
    locked_joints: dict[str, float] = Field(
        default_factory=dict,
        description="Joints fixed at a position, by name: rad (revolute), m (prismatic).",
    )
    wheels: WheelsConfig | None = Field(
        None,
        description="With base unicycle: the drive wheels the base turns (rolling without "
        "slipping; they are no inputs). Or lock them with locked_joints.",
    )
    frames: list[AddedFrameConfig] = Field(
        default_factory=list,
        description="Frames to add (a camera on a wrist, a laser on a base), each fixed to a "
        "frame of the URDF.",
    )
    equal_limits: Literal["unlimited", "locked"] = Field(
        "unlimited",
        description="A joint whose URDF limits are equal (lower = upper, as some wheels): "
        "unlimited (no position limit) or locked (fixed there); a warning names them.",
    )
    package_dirs: list[str] = Field(
        default_factory=list,
        description="Where package:// meshes are found (the viewer's, the footprint's), "
        "relative to the scenario file; the URDF's own ancestors are always searched.",
    )
    footprint: list[tuple[float, float]] | None = Field(
        None,
        min_length=3,
        description="A planar or unicycle base's outline in its frame (the URDF's root link): "
        "corners [x, y], m, whose convex hull meets the obstacles in the collision test and "
        "the campaigns' scene search. Default: the hull of the collision geometry of the base's "
        "links and wheels, seen from above (none if they have none).",
    )

    @model_validator(mode="after")
    def _one_source(self) -> URDFRobotConfig:
        if (self.urdf is None) == (self.example_robot_data is None):
            raise ValueError("give exactly one of urdf and example_robot_data")
        if self.wheels is not None and self.base != "unicycle":
            raise ValueError("wheels need base: unicycle")
        if self.footprint is not None and self.base not in ("planar", "unicycle"):
            raise ValueError("footprint: the outline of a planar or unicycle base (base: "
                             f"{self.base or 'the default'})")  # fmt: skip
        return self


RobotSpec = Annotated[PaperRobotConfig | URDFRobotConfig, Field(discriminator="type")]
"""The paper's robot (``type: paper``, the default) or any URDF (``type: urdf``)."""


class SensorsConfig(StrictModel):
    """The robot's sensors, each optional (the paper's robot carries both)."""

    camera: CameraConfig | None = Field(
        None,
        description="A pinhole camera on a frame: camera tasks see through it, the "
        "field_of_view constraint keeps points in its image (the paper's robot: its arm's).",
    )
    laser: LaserConfig | None = Field(
        None,
        description="A 2-D laser on a frame: it measures every obstacle of the scene for the "
        "distance task and the obstacle_damper constraint (the paper's robot: its base's).",
    )


PAPER_LAWS = ("method1", "law15", "law16", "paper15-qp", "paper16-qp", "hqp")
"""The laws written for the paper's robot (eq. (1)): they run on any robot of its shape
(:class:`~servoqp.robot.PaperShape`; a pan platform takes ``method1``); any robot runs
``law: qp``."""


class ScenarioConfig(StrictModel):
    """A scenario: a robot, its sensors, what is around it, where it starts, its controller."""

    name: str = Field(description="Short name, used in outputs.")
    description: str = Field("", description="What the scenario shows.")
    outputs: OutputsConfig = Field(
        default_factory=OutputsConfig, description="Figures and the HTML viewer."
    )
    robot: RobotSpec = Field(
        default_factory=PaperRobotConfig,
        description="The paper's robot (type: paper, the default) or any URDF (type: urdf).",
    )
    sensors: SensorsConfig = Field(
        default_factory=SensorsConfig,
        description="A camera and a laser on frames of the robot.",
    )
    scene: SceneConfig = Field(
        default_factory=SceneConfig, description="The obstacles and the paper's target."
    )
    initial: InitialConfig = Field(
        default_factory=InitialConfig, description="The initial configuration."
    )
    controller: ControllerConfig = Field(
        description="The law: a paper law (method1, law15, law16), a QP mode, or qp (tasks)."
    )
    bounds: dict[str, PositiveFloat] = Field(
        default_factory=dict,
        description="Velocity bounds of the inputs, by name (v, m/s; omega, rad/s; the paper's "
        "q1dot, q5dot or any robot's qdot_<joint>, rad/s or m/s): each command saturates there. "
        "Unnamed inputs are unbounded.",
    )
    simulation: SimulationConfig = Field(
        default_factory=SimulationConfig, description="Period, duration, integrator, noise."
    )

    @model_validator(mode="before")
    @classmethod
    def _robot_type(cls, data: object) -> object:
        """A robot without a ``type`` is the paper's; the paper's robot carries both sensors."""
        if not isinstance(data, dict):
            return data
        data = dict(data)
        robot = data.get("robot")
        if robot is None:
            data["robot"] = {"type": "paper"}
        elif isinstance(robot, dict) and "type" not in robot:
            data["robot"] = {"type": "paper", **robot}
        robot = data["robot"]
        if isinstance(robot, dict) and robot.get("type") == "paper":
            sensors = data.get("sensors")
            sensors = dict(sensors) if isinstance(sensors, dict) else {}
            for key in ("camera", "laser"):
                if key not in sensors:
                    sensors[key] = {}
            data["sensors"] = sensors
        return data

    @model_validator(mode="after")
    def _camera_within_the_run(self) -> ScenarioConfig:
        """A camera's frame period is bounded by the run, its rendered image by memory."""
        camera = self.sensors.camera
        if camera is not None and camera.features == "detection":
            i = camera.intrinsics
            if i.width * i.height > MAX_RENDERED_PIXELS:
                raise ValueError(
                    f"sensors.camera.intrinsics: {i.width} x {i.height} px is "
                    f"{i.width * i.height:.3g} px to render each frame (features: detection); "
                    f"at most {MAX_RENDERED_PIXELS} (4096 x 4096)"
                )
        rate = camera.frame_rate_hz if camera is not None else None
        duration = self.simulation.duration
        if rate is not None and 1.0 / rate > duration:
            raise ValueError(
                f"sensors.camera.frame_rate_hz = {rate:.4g} Hz is a frame every "
                f"{1.0 / rate:.4g} s, longer than the run (simulation.duration = {duration:.4g} "
                f"s): the whole run would use its first frame; at least {1.0 / duration:.4g} Hz"
            )
        return self

    @model_validator(mode="after")
    def _fits_the_robot(self) -> ScenarioConfig:
        if isinstance(self.robot, PaperRobotConfig):
            for key, sensor in (("camera", self.sensors.camera), ("laser", self.sensors.laser)):
                if sensor is None:
                    raise ValueError(f"sensors.{key}: the paper's robot carries its {key}")
                if sensor.frame is not None:
                    raise ValueError(
                        f"sensors.{key}.frame: the paper's robot carries its {key} where its "
                        "description puts it (give no frame)"
                    )
            if self.sensors.camera.axes not in (None, "paper"):  # type: ignore[union-attr]
                raise ValueError(
                    "sensors.camera.axes: the paper's robot's camera has the paper's axes "
                    "(x left, y up)"
                )
            if self.sensors.laser.reference_point is not None:  # type: ignore[union-attr]
                raise ValueError(
                    "sensors.laser.reference_point: the paper's robot measures from M or O0, as "
                    "its law asks (give none)"
                )
            if self.scene.target is None:
                raise ValueError("scene.target: the paper's robot servoes on a target; give one")
            return self
        for key, sensor in (("camera", self.sensors.camera), ("laser", self.sensors.laser)):
            if sensor is not None and sensor.frame is None:
                raise ValueError(f"sensors.{key}.frame: the {key}'s frame on the robot is needed")
        if self.scene.target is not None and self.sensors.camera is None:
            raise ValueError("scene.target: a camera sees it: give sensors.camera (its frame)")
        if self.simulation.integrator != "exact" and self.robot.base not in ("planar", "unicycle"):
            raise ValueError(
                "simulation.integrator: euler (first order) is for a planar or unicycle base "
                "(robot.base)"
            )
        return self
