"""Schema of a scenario YAML: robot, sensors, scene, initial state, controller, bounds, simulation.

Every key has a unit in its description; angles are in degrees where the key ends in ``_deg``,
lengths in m, times in s. Unknown keys are errors. :func:`servoqp.config.load_scenario` reads a
file against this schema and reports every error with the file, the key path and what is allowed.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, PositiveFloat, model_validator

from servoqp.config.stack import TaskStackConfig

NonNegativeFloat = Annotated[float, Field(ge=0.0)]
Point2 = tuple[float, float]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True)


class RobotConfig(_Strict):
    """The paper's robot: its description (default: the bundled ``robot_description/``)."""

    type: Literal["paper"] = Field(
        "paper", description="paper: the wheeled base with the camera arm; urdf: any robot."
    )
    urdf: str | None = Field(None, description="URDF file, relative to the scenario file.")
    planar_config: str | None = Field(
        None, description="Planar-configuration YAML, relative to the scenario file."
    )


class IntrinsicsConfig(_Strict):
    """Pinhole intrinsics, px."""

    fx: PositiveFloat = Field(600.0, description="Horizontal focal length, px.")
    fy: PositiveFloat = Field(600.0, description="Vertical focal length, px.")
    cx: float = Field(320.0, description="Principal point, horizontal, px.")
    cy: float = Field(240.0, description="Principal point, vertical, px.")
    width: Annotated[int, Field(gt=0)] = Field(640, description="Image width, px.")
    height: Annotated[int, Field(gt=0)] = Field(480, description="Image height, px.")


class CameraConfig(_Strict):
    """The camera on the arm."""

    intrinsics: IntrinsicsConfig = Field(
        default_factory=IntrinsicsConfig,
        description="Focal lengths, principal point, image size, px.",
    )
    interaction: Literal["desired", "current", "mean"] = Field(
        "desired",
        description="Interaction matrix: L_red(s*) (the paper), L_red(s, Z), or their mean.",
    )


class LaserConfig(_Strict):
    """The 2-D laser range finder on the base."""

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


class TargetConfig(_Strict):
    """A vertical square of four points, seen straight on at the desired pose."""

    center: Point2 = Field(description="Centre of the square in the world plane (x, y), m.")
    height: float | None = Field(
        None, description="Height of the centre, m; default: the camera's height."
    )
    facing_deg: float = Field(
        description="Heading of the square's normal, on the side the camera looks from, deg."
    )
    side: PositiveFloat = Field(0.5, description="Side of the square, m.")
    desired_distance: PositiveFloat = Field(
        1.0, description="Distance from the centre to the desired camera pose (Z*), m."
    )


class CircleConfig(_Strict):
    """A vertical cylinder."""

    type: Literal["circle"]
    center: Point2 = Field(description="Centre (x, y), m.")
    radius: PositiveFloat = Field(description="Radius, m.")
    height: PositiveFloat = Field(0.35, description="Height, m (drawing only).")


class PolygonConfig(_Strict):
    """A vertical prism on a convex polygon."""

    type: Literal["polygon"]
    vertices: list[Point2] = Field(min_length=3, description="Corners (x, y) in order, m.")
    height: PositiveFloat = Field(0.35, description="Height, m (drawing only).")


ObstacleConfig = Annotated[CircleConfig | PolygonConfig, Field(discriminator="type")]


class SceneConfig(_Strict):
    """What the sensors see."""

    target: TargetConfig = Field(description="The four-point target the camera servoes on.")
    obstacles: list[ObstacleConfig] = Field(
        default_factory=list, description="Circles and convex polygons the laser sees."
    )


class InitialStateConfig(_Strict):
    """Initial state q = [x, y, theta, q1, q5]."""

    x: float = Field(0.0, description="Position of M, m.")
    y: float = Field(0.0, description="Position of M, m.")
    theta_deg: float = Field(0.0, description="Heading of the base, deg.")
    q1_deg: float = Field(90.0, description="Joint 1, deg (90: arm forward).")
    q5_deg: float = Field(0.0, description="Joint 5, deg.")


class Method1Config(_Strict):
    """Method 1 (sec. 4): pan platform, laws (7), (8) combined by (9)."""

    law: Literal["method1"]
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


class Law15Config(_Strict):
    """Method 2 (sec. 5): mixed task function (14), law (15)."""

    law: Literal["law15"]
    lam: PositiveFloat = Field(0.1, alias="lambda", description="Gain of law (15), 1/s.")
    q5_star_deg: float = Field(0.0, description="q5*, the desired joint-5 angle, deg.")
    d0: PositiveFloat = Field(0.6, description="Envelope xi_0 (followed), m.")
    d_plus: PositiveFloat = Field(0.7, description="Envelope xi_+ (mu starts rising), m.")


class Law16Config(_Strict):
    """The redundancy-formalism variant (16), combined by (9)."""

    law: Literal["law16"]
    lambda_vs: PositiveFloat = Field(0.1, description="Gain of qdot_VS = -lambda_VS e_VS, 1/s.")
    lambda_av: PositiveFloat = Field(1.0, description="Gain of qdot_AV = -lambda_AV e_AV, 1/s.")
    beta_vs: PositiveFloat = Field(1.0, description="Weight of g_VS (joint centring).")
    beta_av: PositiveFloat = Field(1.0, description="Weight of g_AV (image error).")
    q1_star_deg: float = Field(90.0, description="q1* of h_VS, deg.")
    q5_star_deg: float = Field(0.0, description="q5* of h_VS, deg.")
    d0: PositiveFloat = Field(0.6, description="Envelope xi_0: e_d = d - d0, m.")
    d_minus: PositiveFloat = Field(0.5, description="Envelope xi_- (mu = 1), m.")


class Paper15QPConfig(Law15Config):
    """Law (15) posed as a QP over servoqp's tasks (the same command, by a QP backend)."""

    law: Literal["paper15-qp"]  # type: ignore[assignment]
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")


class Paper16QPConfig(Law16Config):
    """The variant (16) as two strict hierarchies blended by (9)."""

    law: Literal["paper16-qp"]  # type: ignore[assignment]
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")


class HQPConfig(_Strict):
    """The paper's task under a strict hierarchy with hard bounds and the obstacle damper."""

    law: Literal["hqp"]
    lam: PositiveFloat = Field(0.1, alias="lambda", description="Gain of the visual task, 1/s.")
    q5_star_deg: float = Field(0.0, description="Target of the joint-5 regularisation, deg.")
    q5_gain: PositiveFloat = Field(0.5, description="Gain of the joint-5 regularisation, 1/s.")
    d_influence: PositiveFloat = Field(0.7, description="The damper acts below this d, m.")
    d_security: PositiveFloat = Field(0.6, description="The distance never crossed, m.")
    xi: PositiveFloat = Field(0.05, description="Damper speed, m/s.")
    joint_limit_gain: PositiveFloat = Field(1.0, description="Velocity-level joint limits, 1/s.")
    field_of_view_margin_px: NonNegativeFloat | None = Field(
        None,
        description="Keep every target point this many pixels inside the image, as hard rows "
        "(null: no field-of-view constraint).",
    )
    field_of_view_gain: PositiveFloat = Field(1.0, description="Field-of-view rows' gain, 1/s.")
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")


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


class BoundsConfig(_Strict):
    """Actuator velocity bounds; null for none."""

    v: PositiveFloat | None = Field(None, description="|v| bound, m/s.")
    omega: PositiveFloat | None = Field(None, description="|omega| bound, rad/s.")
    q1dot: PositiveFloat | None = Field(None, description="|q1dot| bound, rad/s.")
    q5dot: PositiveFloat | None = Field(None, description="|q5dot| bound, rad/s.")


class SimulationConfig(_Strict):
    """How to run."""

    dt: PositiveFloat = Field(0.01, description="Control period, s.")
    duration: PositiveFloat = Field(60.0, description="Simulated time, s.")
    integrator: Literal["exact", "euler"] = Field(
        "exact", description="exact: the unicycle arc; euler: first order."
    )
    saturation: Literal["clip", "scale"] = Field(
        "clip", description="clip: each actuator at its bound; scale: the whole command."
    )
    stop_on_collision: bool = Field(True, description="End the run when the base touches.")
    image_noise_px: NonNegativeFloat = Field(
        0.0, description="Gaussian noise on each measured image coordinate, px."
    )
    seed: int = Field(0, description="Seed of the laser and image noise.")
    stop_on_failure: bool = Field(
        True,
        description="End the run when the controller fails (a failed solve); else command "
        "zero and go on (the run still ends solver_failed).",
    )


class OutputsConfig(_Strict):
    """What a run writes (``servoqp run``'s options override these)."""

    figures: bool = Field(True, description="Draw the figures (PNG) into figures/.")
    viewer: Literal["none", "html"] = Field(
        "none",
        description="html: also write viewer.html, a self-contained 3-D animation of the run "
        "(meshcat) that opens in a browser without a server.",
    )


class _ScenarioBase(_Strict):
    """What every scenario has."""

    name: str = Field(description="Short name, used in outputs.")
    description: str = Field("", description="What the scenario shows.")
    outputs: OutputsConfig = Field(
        default_factory=OutputsConfig, description="Figures and the HTML viewer."
    )


class ScenarioConfig(_ScenarioBase):
    """A scenario of the paper's robot."""

    robot: RobotConfig = Field(
        default_factory=RobotConfig, description="The robot's description files."
    )
    camera: CameraConfig = Field(
        default_factory=CameraConfig, description="The camera: intrinsics, interaction matrix."
    )
    laser: LaserConfig = Field(
        default_factory=LaserConfig, description="The laser: field of view, beams, range, noise."
    )
    scene: SceneConfig = Field(description="The target and the obstacles.")
    initial_state: InitialStateConfig = Field(
        default_factory=InitialStateConfig, description="q(0) = [x, y, theta, q1, q5]."
    )
    controller: ControllerConfig = Field(
        description="The law: a paper law (method1, law15, law16), a QP mode, or qp (tasks)."
    )
    bounds: BoundsConfig = Field(
        default_factory=BoundsConfig, description="Actuator velocity bounds."
    )
    simulation: SimulationConfig = Field(
        default_factory=SimulationConfig, description="Period, duration, integrator, noise."
    )


# --------------------------------------------------------------------------- any robot
class WheelsConfig(_Strict):
    """The drive wheels of a unicycle base, as joints of the URDF."""

    left: str = Field(description="The left wheel's joint (turns forward about +axis).")
    right: str = Field(description="The right wheel's joint.")
    radius: float = Field(gt=0.0, description="Wheel radius, m.")
    track: float = Field(gt=0.0, description="Distance between the wheels' contacts, m.")


class AddedFrameConfig(_Strict):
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


class URDFRobotConfig(_Strict):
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
        description="Where package:// meshes are found (viewer only), relative to the scenario "
        "file; the URDF's own ancestors are always searched.",
    )

    @model_validator(mode="after")
    def _one_source(self) -> URDFRobotConfig:
        if (self.urdf is None) == (self.example_robot_data is None):
            raise ValueError("give exactly one of urdf and example_robot_data")
        if self.wheels is not None and self.base != "unicycle":
            raise ValueError("wheels need base: unicycle")
        return self


class InitialConfigurationConfig(_Strict):
    """The initial configuration of any robot."""

    posture: str = Field(
        "neutral",
        description="neutral (zero joint angles, the base at the origin) or a posture of the "
        "SRDF (default, half_sitting, ...).",
    )
    joints: dict[str, float] = Field(
        default_factory=dict,
        description="Values replacing the posture's, by joint: rad (revolute), m (prismatic).",
    )
    base_pose: tuple[float, float, float] | None = Field(
        None,
        description="[x, y, theta] of a planar or unicycle base, m and rad (default: the "
        "origin, heading along x).",
    )


class RobotSceneConfig(_Strict):
    """Obstacles around any robot (for obstacle_distance tasks and the viewer)."""

    obstacles: list[ObstacleConfig] = Field(
        default_factory=list,
        description="Vertical circles and convex polygons, on the world's xy plane.",
    )


class MountedLaserConfig(LaserConfig):
    """A 2-D laser on a frame of any robot; it scans the frame's level xy plane."""

    frame: str = Field(description="The laser's frame (its z axis up, x the centre beam).")
    reference_point: tuple[float, float] = Field(
        (0.0, 0.0), description="The point distances are measured from, (x, y) in the frame, m."
    )


class MountedCameraConfig(_Strict):
    """A pinhole camera on a frame of any robot (its z axis the optical axis)."""

    frame: str = Field(description="The camera's frame, z forward.")
    axes: Literal["opencv", "paper"] = Field(
        "opencv",
        description="The frame's x and y: opencv (x right, y down: u = cx + fx X) or paper "
        "(x left, y up: u = cx - fx X).",
    )
    intrinsics: IntrinsicsConfig = Field(
        default_factory=IntrinsicsConfig, description="Focal lengths, principal point, size."
    )


class RobotSensorsConfig(_Strict):
    """The sensors of any robot (each optional)."""

    camera: MountedCameraConfig | None = Field(
        None,
        description="A pinhole camera on a frame: the field_of_view constraint keeps points "
        "in its image.",
    )
    laser: MountedLaserConfig | None = Field(
        None,
        description="A 2-D laser on a frame: it measures every obstacle of the scene for the "
        "distance task and the obstacle_damper constraint.",
    )


class RobotSimulationConfig(_Strict):
    """How to run any robot: its configuration integrated at the commanded velocity."""

    dt: PositiveFloat = Field(0.01, description="Control period, s.")
    duration: PositiveFloat = Field(5.0, description="Simulated time, s.")
    joint_noise_std: NonNegativeFloat = Field(
        0.0,
        description="Gaussian noise on the measured joint positions: rad (revolute), m "
        "(prismatic).",
    )
    seed: int = Field(0, description="Seed of the noise.")
    stop_on_failure: bool = Field(
        True,
        description="End the run when the controller fails (a failed solve); else command "
        "zero and go on (the run still ends solver_failed).",
    )


class RobotScenarioConfig(_ScenarioBase):
    """A scenario of any robot: a URDF, your tasks and constraints."""

    robot: URDFRobotConfig = Field(description="The robot's description.")
    initial: InitialConfigurationConfig = Field(
        default_factory=InitialConfigurationConfig, description="The initial configuration."
    )
    scene: RobotSceneConfig = Field(
        default_factory=RobotSceneConfig, description="What is around the robot."
    )
    sensors: RobotSensorsConfig = Field(
        default_factory=RobotSensorsConfig, description="A laser on a frame (optional)."
    )
    controller: TaskStackConfig = Field(description="Tasks and constraints (law: qp).")
    simulation: RobotSimulationConfig = Field(
        default_factory=RobotSimulationConfig, description="Period, duration, noise."
    )


AnyScenarioConfig = ScenarioConfig | RobotScenarioConfig
"""A scenario of the paper's robot (``robot.type: paper``, the default) or of any robot."""
