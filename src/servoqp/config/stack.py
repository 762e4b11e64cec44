"""Tasks and constraints in YAML: one spec per registered type, and what builds it.

A spec names its type (``type: frame``), the task's ``gain`` (1/s), ``weight`` and ``priority``
(a level of the hierarchy, 0 the highest) and the type's parameters, each with its unit. The
task types are those of :data:`servoqp.tasks.TASKS` (every registered type has a spec here but
``gradient``, whose gradient is a Python function); the constraint types those of
:data:`servoqp.constraints.CONSTRAINTS`. :meth:`TaskSpecBase.build` and
:meth:`ConstraintSpecBase.build` turn a spec into the object, through the registry, with what
the scene supplies (:class:`BuildEnvironment`).
"""

from __future__ import annotations

import builtins
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Annotated, Any, Literal, NamedTuple

import numpy as np
import pinocchio as pin
from pydantic import (
    ConfigDict,
    Discriminator,
    Field,
    NonNegativeInt,
    PositiveFloat,
    Tag,
    model_validator,
)

from servoqp._validation import FloatArray
from servoqp.config import plugins
from servoqp.config.base import DAMPER_XI, StrictModel
from servoqp.constraints import CONSTRAINTS, CollisionDamper
from servoqp.constraints.field_of_view import FieldOfView, FrameFieldOfView
from servoqp.exceptions import ConfigError, RobotDescriptionError, ServoqpError
from servoqp.qp.sources import BoundsSource, InequalitySource
from servoqp.robot.collision import CollisionGeometry, Solid
from servoqp.robot.kinematics import in_paper_axes
from servoqp.sensors.camera import CameraIntrinsics
from servoqp.sensors.laser import Circle, ConvexPolygon
from servoqp.sensors.visual import InteractionModel
from servoqp.tasks import TASKS, Task
from servoqp.tasks.registry import NEEDS

NonNegativeFloat = Annotated[float, Field(ge=0.0)]
Point3 = tuple[float, float, float]

PYTHON_ONLY_TASKS = frozenset({"gradient"})
"""Registered task types that take a Python function and so have no YAML form."""


@dataclass
class BuildEnvironment:
    """What a spec may need from the scenario to build its task or constraint.

    Attributes:
        robot: The robot (its frames, limits).
        q0: The initial configuration (``posture: initial``).
        obstacles: The scene's obstacles, by index.
        solids: Every obstacle in 3-D (what the collision damper keeps the links from).
        interaction: The paper robot's ``s*`` and ``C`` (``None`` on another robot).
        intrinsics: The camera's (``None`` without the paper's camera).
        target_points: The scene's target points (world, n x 3), if any.
        desired_camera_pose: ``T_world_camera`` at the desired image, if any.
        velocity_limits: The scenario's input bounds (``inf`` where none), if it sets some.
        dt: The control period, s.
        laser: Whether a laser measures the obstacles (the paper robot's, or one on a frame
            of any robot).
        laser_frame: The frame the laser's measurements are in (its obstacles' points), if
            there is a laser.
        laser_reference: The point ``P`` its distances are measured from, ``(x, y)`` in
            ``laser_frame``, m.
        camera: A camera on a frame of any robot: its frame, intrinsics and axes.
        target_camera: On any robot with a camera and a scene target: the camera's frame and
            its axes, which the visual tasks read.
    """

    robot: Any
    q0: FloatArray
    obstacles: list[Circle | ConvexPolygon] = field(default_factory=list)
    solids: list[Solid] = field(default_factory=list)
    interaction: InteractionModel | None = None
    intrinsics: CameraIntrinsics | None = None
    target_points: FloatArray | None = None
    desired_camera_pose: FloatArray | None = None
    velocity_limits: FloatArray | None = None
    dt: float = 0.01
    laser: bool = False
    laser_frame: str | None = None
    laser_reference: tuple[float, float] = (0.0, 0.0)
    camera: tuple[str, CameraIntrinsics, str] | None = None
    target_camera: tuple[str, str] | None = None

    def provides(self, need: str) -> bool:
        """Whether the scenario has what ``need`` names (a key of :data:`NEEDS`)."""
        if need == "laser":
            return self.laser
        if need == "target":
            return self.interaction is not None
        if need == "camera":
            return self.camera is not None or self.intrinsics is not None
        raise ConfigError(f"unknown need '{need}'.")  # pragma: no cover (the registry checks)

    def check(self, needs: tuple[str, ...], spec: Any) -> None:
        """Refuse a spec whose needs the scenario does not meet.

        ``frame`` and ``joint`` are the spec's own keys, checked against the robot's frames and
        joints; the others are the scenario's sensors.

        Raises:
            ConfigError: naming the key or what is missing and how to give it.
        """
        for need in needs:
            if need in ("frame", "joint"):
                name = getattr(spec, need)
                try:
                    if need == "frame":
                        self.robot.frame_id(name)
                    else:
                        self.robot.joint_input(name)
                except ServoqpError as exc:
                    raise ConfigError(f"{need}: {exc}") from None
            elif not self.provides(need):
                raise ConfigError(f"needs {NEEDS[need]}.")


class PoseConfig(StrictModel):
    """A pose in the world: position, then roll-pitch-yaw (``R = Rz(yaw) Ry(pitch) Rx(roll)``)."""

    position: Point3 = Field(description="Position (x, y, z) in the world, m.")
    rpy_deg: Point3 = Field(
        (0.0, 0.0, 0.0), description="Roll, pitch, yaw about the world's fixed x, y, z, deg."
    )

    def placement(self) -> pin.SE3:
        """The pose as a ``pin.SE3``."""
        rotation = pin.rpy.rpyToMatrix(*(math.radians(a) for a in self.rpy_deg))
        return pin.SE3(rotation, np.array(self.position))


class TaskSpecBase(StrictModel):
    """What every task has."""

    type: str
    name: str | None = Field(None, description="A label for logs and plots (default: the type).")
    gain: PositiveFloat = Field(1.0, description="lambda of edot = -lambda e, 1/s.")
    weight: PositiveFloat = Field(1.0, description="Weight of the task's cost (unitless).")
    priority: NonNegativeInt = Field(
        0, description="Level in a strict hierarchy, 0 the highest (mode: hierarchy)."
    )
    during: str | None = Field(
        None, description="Live only while the stack's task of this name is active (null: "
        "always): e.g. a pan_centring below a detour, centring only while it goes round.",
    )  # fmt: skip

    def common(self) -> dict[str, Any]:
        """The keyword arguments of :class:`~servoqp.tasks.Task`."""
        return {"gain": self.gain, "weight": self.weight, "priority": self.priority,
                "name": self.name}  # fmt: skip

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The type's own constructor arguments."""
        return {}

    def needs(self) -> tuple[str, ...]:
        """What this task needs from the scenario: its type's (the registry's)."""
        return TASKS.needs(self.type)

    def build(self, env: BuildEnvironment) -> Task:
        """The task, through the registry, once the scenario is checked to meet its needs."""
        env.check(self.needs(), self)
        cls = TASKS.get(self.type)
        task: Task = cls(**self.parameters(env), **self.common())
        return task


class VisualPointsSpec(TaskSpecBase):
    """The paper's visual task (2): ``C (s - s*)`` of the four target points (paper robot)."""

    type: Literal["visual_points"]

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        frame, axes = env.target_camera or (None, "paper")
        return {"interaction": env.interaction, "frame": frame, "axes": axes}  # its need: a target


class PanCentringSpec(TaskSpecBase):
    """``e1`` of (3): the target's centre on the optical axis.

    The paper robot's target, or a camera task's points on any robot.
    """

    type: Literal["pan_centring"]
    of: CameraPointsSpec | None = Field(
        None,
        description="On any robot: the camera task whose points are centred. The paper robot's "
        "are its target's.",
    )

    def needs(self) -> tuple[str, ...]:
        """The scene's target, unless it centres a camera task's points (``of``)."""
        return () if self.of is not None else TASKS.needs(self.type)

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        if self.of is not None:
            return {"camera": _build_nested(self.of, env, "of")}
        frame, axes = env.target_camera or (None, "paper")
        return {"interaction": env.interaction, "frame": frame, "axes": axes}  # its need: a target


class JointSpec(TaskSpecBase):
    """One joint to a target: q1 or q5 on the paper robot, a URDF joint on any robot."""

    type: Literal["joint"]
    joint: str = Field(description="The joint: q1 or q5 (paper robot), else a URDF joint's name.")
    target_deg: float | None = Field(None, description="Target angle of a revolute joint, deg.")
    target: float | None = Field(None, description="Or the target in rad (revolute) or m.")

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        if (self.target_deg is None) == (self.target is None):
            raise ConfigError("give exactly one of target_deg and target.")
        target = math.radians(self.target_deg) if self.target_deg is not None else self.target
        return {"joint": self.joint, "target": target}


class DistanceSpec(TaskSpecBase):
    """``d - d0``, ``d`` the laser distance to the closest obstacle (any robot with a laser)."""

    type: Literal["distance"]
    d0: PositiveFloat = Field(description="Distance to keep, m.")

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        return {"d0": self.d0}


class ObstacleDistanceSpec(TaskSpecBase):
    """``d - d0`` from geometry: a point of any robot to an obstacle of the scene."""

    type: Literal["obstacle_distance"]
    obstacle: NonNegativeInt = Field(description="Index of the obstacle in scene.obstacles.")
    d0: PositiveFloat = Field(description="Distance to keep, m.")
    frame: str = Field(description="The robot's frame the point is fixed in.")
    point: Point3 = Field((0.0, 0.0, 0.0), description="The point in that frame, m.")

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        if self.obstacle >= len(env.obstacles):
            raise ConfigError(
                f"obstacle {self.obstacle}: the scene has {len(env.obstacles)} obstacle(s) "
                f"(indices from 0)."
            )
        return {"obstacle": env.obstacles[self.obstacle], "d0": self.d0, "frame": self.frame,
                "point": self.point}  # fmt: skip


class DetourParameters(StrictModel):
    """How the detour task goes round an obstacle in the way (docs/qp.md, "Detour")."""

    d_engage: PositiveFloat = Field(
        0.7, description="An obstacle closer than this, in the way to the target, starts a "
        "detour, m.",
    )  # fmt: skip
    d_follow: PositiveFloat = Field(
        0.65, description="The distance kept from the obstacle while going round it, m."
    )
    speed: PositiveFloat = Field(
        0.3, description="The laser's reference point's speed along the envelope, m/s."
    )
    normal_gain: NonNegativeFloat = Field(
        5.0, description="The pull back onto d_follow: the direction t + normal_gain (d_follow - "
        "d) n, 1/m.",
    )  # fmt: skip
    engage_angle_deg: NonNegativeFloat = Field(
        5.0, lt=90.0, description="A detour starts on an obstacle in the way by more than this: "
        "the target's direction this far into it (an obstacle the target only grazes, beside "
        "the way, is left to the damper), deg.",
    )  # fmt: skip
    leave_angle_deg: NonNegativeFloat = Field(
        10.0, lt=90.0, description="The detour ends once the target is this far on the free side "
        "of every obstacle within d_release, deg.",
    )  # fmt: skip
    d_release: PositiveFloat = Field(
        1.2, description="A detour under way goes on while an obstacle within this distance "
        "blocks the target, m.",
    )  # fmt: skip

    def arguments(self) -> dict[str, Any]:
        """The constructor arguments of :class:`~servoqp.tasks.DetourTask`."""
        return {name: getattr(self, name) for name in DetourParameters.model_fields}


class HQPDetourParameters(DetourParameters):
    """The ``hqp`` preset's detour: its path, and the target's centring one level below it."""

    centring_gain: PositiveFloat = Field(
        1.0, description="Gain of the target's centring in the image by the arm during a "
        "detour, the level below the detour's path, 1/s.",
    )  # fmt: skip


class DetourSpec(DetourParameters, TaskSpecBase):
    """Go round an obstacle in the way on one side kept.

    On a base that moves in the plane, with a laser, a camera and its target.
    """

    type: Literal["detour"]

    @model_validator(mode="before")
    @classmethod
    def _centring_is_its_own_level(cls, data: Any) -> Any:
        if isinstance(data, dict) and "centring_gain" in data:
            raise ValueError(
                "centring_gain: the detour task holds the path alone; the target's centring "
                "is a level of its own below it, {type: pan_centring, gain: 1.0} (with "
                "during: <the detour's name> to centre only while it goes round)"
            )
        return data

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        base = getattr(env.robot, "base", "fixed")
        if base not in ("unicycle", "planar"):
            raise ConfigError(
                f"the detour task drives a base that moves in the plane (robot.base: unicycle "
                f"or planar); this robot's base is {base}."
            )
        assert env.interaction is not None  # its needs
        assert env.target_camera is not None
        assert env.laser_frame is not None
        J_P = env.robot.planar_point_jacobian(env.q0, env.laser_frame, env.laser_reference)
        if np.linalg.matrix_rank(J_P, tol=1e-9) < 2:
            x, y = env.laser_reference
            raise ConfigError(
                f"the detour task steers the laser's point P = ({x:g}, {y:g}) m of frame "
                f"'{env.laser_frame}', which cannot move sideways (it is on the wheels' axis); "
                "choose sensors.laser.reference_point ahead of the axle (the paper's O0 is Dx "
                "ahead of M)."
            )
        frame, axes = env.target_camera
        return self.arguments() | {
            "laser_frame": env.laser_frame, "camera_frame": frame, "camera_axes": axes,
        }  # fmt: skip


Axis = Literal["x", "y", "z", "rx", "ry", "rz"]


class FrameSpec(TaskSpecBase):
    """A frame of the robot to a pose, in SE(3) or on a subset of its axes."""

    type: Literal["frame"]
    frame: str = Field(description="A frame of the robot's model.")
    target: PoseConfig | Literal["initial"] = Field(
        description="The target pose, or 'initial': the frame's pose at the initial state."
    )
    axes: Literal["all"] | list[Axis] = Field(
        "all", description="The error's components: all, or some of x y z (m), rx ry rz (rad)."
    )

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        target = (
            env.robot.frame_placement(env.q0, self.frame)
            if self.target == "initial"
            else self.target.placement()
        )
        return {"frame": self.frame, "target": target, "axes": self.axes}


class PostureSpec(TaskSpecBase):
    """Every joint (not the base) to a posture."""

    type: Literal["posture"]
    target: str = Field(
        "initial",
        description="'initial' (the initial state), 'neutral' (Pinocchio's neutral "
        "configuration) or a posture of the robot's SRDF (default, half_sitting, ...).",
    )
    joints: dict[str, float] = Field(
        default_factory=dict,
        description="Values replacing the posture's for some joints: rad (revolute), m "
        "(prismatic), as in the URDF.",
    )

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        robot = env.robot
        if self.target == "initial":
            q = np.array(env.q0, dtype=np.float64)
        else:
            names = robot.posture_names() if hasattr(robot, "posture_names") else []
            if self.target not in names:
                known = ", ".join(["initial", *names])
                raise ConfigError(f"target: no posture '{self.target}'; known: {known}.")
            q = np.array(robot.reference_configuration(self.target), dtype=np.float64)
        for joint, value in self.joints.items():
            q[robot.configuration_index(joint)] = value
        return {"target": q}


class DampingSpec(TaskSpecBase):
    """``||qdot||^2``: the least motion (a regularisation)."""

    type: Literal["damping"]


class CameraPointsSpec(TaskSpecBase):
    """Image points seen by a camera on any frame (image-based visual servoing)."""

    type: Literal["camera_points"]
    frame: str = Field(description="The camera's frame (z: the optical axis).")
    points: list[Point3] | Literal["target"] = Field(
        "target",
        description="The points in the world, m, or 'target': the scene's target points.",
    )
    desired_pose: PoseConfig | Literal["target"] = Field(
        "target",
        description="T_world_camera at the desired image, or 'target': the scene's desired "
        "camera pose (in the axes of sensors.camera when this is its frame).",
    )
    interaction: Literal["desired", "current", "mean"] = Field(
        "desired", description="Interaction matrix: L(s*, Z*), L(s, Z), or their mean."
    )

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        if self.points == "target":
            if env.target_points is None:
                raise ConfigError("points: 'target' needs a scene target.")
            points: Any = env.target_points
        else:
            points = self.points
        if self.desired_pose == "target":
            if env.desired_camera_pose is None:
                raise ConfigError("desired_pose: 'target' needs a scene target.")
            desired: Any = env.desired_camera_pose  # in the paper's axes (x left, y up)
            if env.camera is not None and env.camera[0] == self.frame:
                desired = in_paper_axes(desired, env.camera[2])  # the camera's own axes
        else:
            desired = self.desired_pose.placement()
        return {"frame": self.frame, "points": points, "desired_pose": desired,
                "interaction": self.interaction}  # fmt: skip


class StackSpec(TaskSpecBase):
    """Several tasks as one (errors and Jacobians stacked), e.g. ``e_VS = [visual; q5 - q5*]``."""

    type: Literal["stack"]
    tasks: list[TaskSpec] = Field(min_length=1, description="The tasks, stacked in order.")

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        return {"tasks": [_build_nested(spec, env, f"tasks[{i}]") for i, spec in
                          enumerate(self.tasks)]}  # fmt: skip


class BlendSpec(TaskSpecBase):
    """``(1 - mu(d)) a + mu(d) b`` with the ``J_mu`` term of (15); ``d`` from the laser."""

    type: Literal["blend"]
    a: TaskSpec = Field(description="The task far from obstacles (mu = 0).")
    b: TaskSpec = Field(description="The task near them (mu = 1); the same size as a.")
    d_start: PositiveFloat = Field(description="mu = 0 beyond this distance, m (d+ of (15)).")
    d_end: PositiveFloat = Field(description="mu = 1 below this distance, m (d0 of (15)).")

    def parameters(self, env: BuildEnvironment) -> dict[str, Any]:
        """The constructor arguments of this type."""
        if not self.d_end < self.d_start:
            raise ConfigError(f"d_end ({self.d_end} m) must be < d_start ({self.d_start} m).")
        return {"task_a": _build_nested(self.a, env, "a"),
                "task_b": _build_nested(self.b, env, "b"),
                "d_start": self.d_start, "d_end": self.d_end}  # fmt: skip


def _build_nested(spec: TaskSpecBase, env: BuildEnvironment, where: str) -> Task:
    if spec.during is not None:
        raise ConfigError(
            f"{where}.during: only a task of the stack's own list may be gated on another "
            "(a part of a stack or blend is evaluated by it)."
        )
    try:
        return spec.build(env)
    except ConfigError as exc:
        raise ConfigError(
            f"{where}.{exc}" if str(exc)[:1].isalpha() else f"{where}{exc}"
        ) from None


_BUILT_IN_TASKS = (VisualPointsSpec, PanCentringSpec, JointSpec, DistanceSpec,
                   ObstacleDistanceSpec, FrameSpec, PostureSpec, DampingSpec, DetourSpec,
                   CameraPointsSpec, StackSpec, BlendSpec)  # fmt: skip

TASK_SPECS: dict[str, type[TaskSpecBase]] = {
    cls.model_fields["type"].annotation.__args__[0]: cls  # type: ignore[union-attr]
    for cls in _BUILT_IN_TASKS
}
"""The spec of each built-in YAML task type, by its registry name."""


class PluginTaskSpec(TaskSpecBase):
    """Your own task: ``type: package.module:Class``, or an entry point of ``servoqp.tasks``.

    The class is a :class:`~servoqp.tasks.Task`; the entry's other keys are its constructor's
    arguments, checked against its signature. docs/qp.md, "Your own task in YAML".
    """

    model_config = ConfigDict(extra="allow")
    type: str = Field(
        description="package.module:Class (a Task subclass), or the name of an entry point of "
        "the group servoqp.tasks; the entry's other keys are its constructor's arguments.",
        json_schema_extra={"not": {"enum": list(TASK_SPECS)}},  # one member per type
    )

    def task_class(self) -> builtins.type[Task]:
        """The class the type names, which must be a :class:`~servoqp.tasks.Task`."""
        cls = plugins.load_class(self.type, plugins.TASK_GROUP)
        if not issubclass(cls, Task):
            raise ConfigError(
                f"type = '{self.type}': {cls.__name__} is not a task (a subclass of "
                "servoqp.tasks.Task, with an evaluate(context) method)."
            )
        return cls

    def needs(self) -> tuple[str, ...]:
        """The class's ``needs`` (keys of :data:`~servoqp.tasks.registry.NEEDS`), if any."""
        return plugins.needs_of(self.task_class(), self.type, NEEDS)

    def build(self, env: BuildEnvironment) -> Task:
        """The task, its arguments checked against its constructor."""
        env.check(self.needs(), self)
        cls = self.task_class()
        given = plugins.arguments(cls, self.model_extra or {}, TASK_KEYS)
        task: Task = cls(**given, **self.common())
        if task.type_name == Task.type_name:  # not registered: its logs name the YAML type
            task.type_name = self.type.rpartition(":")[2]
            if self.name is None:
                task.name = task.type_name
        return task


TASK_KEYS = frozenset(TaskSpecBase.model_fields) - {"type"}
"""The keys every task has, which servoqp reads (not constructor arguments of your own)."""


def _type_of(value: Any, built_in: Mapping[str, Any], group: str, plugin: str) -> Any:
    """The union member a YAML entry's ``type`` picks: a built-in, or your own class."""
    kind = value.get("type") if isinstance(value, Mapping) else getattr(value, "type", None)
    if isinstance(kind, str) and kind not in built_in and plugins.is_plugin(kind, group):
        return plugin
    return kind


def _task_type(value: Any) -> Any:
    return _type_of(value, TASK_SPECS, plugins.TASK_GROUP, PluginTaskSpec.__name__)


TaskSpec = Annotated[
    Annotated[VisualPointsSpec, Tag("visual_points")]
    | Annotated[PanCentringSpec, Tag("pan_centring")]
    | Annotated[JointSpec, Tag("joint")]
    | Annotated[DistanceSpec, Tag("distance")]
    | Annotated[ObstacleDistanceSpec, Tag("obstacle_distance")]
    | Annotated[FrameSpec, Tag("frame")]
    | Annotated[PostureSpec, Tag("posture")]
    | Annotated[DampingSpec, Tag("damping")]
    | Annotated[DetourSpec, Tag("detour")]
    | Annotated[CameraPointsSpec, Tag("camera_points")]
    | Annotated[StackSpec, Tag("stack")]
    | Annotated[BlendSpec, Tag("blend")]
    | Annotated[PluginTaskSpec, Tag(PluginTaskSpec.__name__)],
    Discriminator(_task_type),
]
"""A task in YAML: the ``type`` key picks the spec."""

StackSpec.model_rebuild()
BlendSpec.model_rebuild()


# --------------------------------------------------------------------------- constraints
class BuiltConstraint(NamedTuple):
    """What a constraint spec gives the controller.

    Attributes:
        bounds: Hard bounds on the inputs, as a function of the context, or ``None``.
        rows: Inequality rows, as a function of the context, or ``None``.
        priority: ``None``: the rows are hard; ``k``: rows of level ``k``.
        recorder: A constraint to tell of each command sent (acceleration bounds).
        all_obstacles: Whether the laser must report every obstacle it sees.
        obstacle_reach: With ``all_obstacles``: the farthest obstacle the constraint reads, m.
        envelopes: The distances to the obstacles it acts at, by name (``d+``, ``d0``), m.
    """

    bounds: BoundsSource | None = None
    rows: InequalitySource | None = None
    priority: int | None = None
    recorder: Any = None
    all_obstacles: bool = False
    obstacle_reach: float = math.inf
    envelopes: Mapping[str, float] = MappingProxyType({})


class ConstraintSpecBase(StrictModel):
    """What every constraint has."""

    type: str

    def constraint_class(self) -> Any:
        """The registered class (:data:`servoqp.constraints.CONSTRAINTS`)."""
        return CONSTRAINTS.get(self.type)

    def needs(self) -> tuple[str, ...]:
        """What this constraint needs from the scenario: its type's (the registry's)."""
        return CONSTRAINTS.needs(self.type)

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """The constraint, through the registry."""
        raise NotImplementedError  # pragma: no cover (every spec below implements it)


class LevelConstraintSpecBase(ConstraintSpecBase):
    """A constraint that is hard, or rows of a level of the hierarchy."""

    priority: NonNegativeInt | None = Field(
        None, description="null: hard; k: rows of level k, met as well as possible."
    )


class VelocityBoundsSpec(ConstraintSpecBase):
    """``|u_i| <= limit_i`` as hard bounds."""

    type: Literal["velocity_bounds"]
    limits: list[PositiveFloat] | None = Field(
        None,
        description="One bound per input (m/s, rad/s); null: the scenario's bounds section on "
        "the paper robot, the URDF velocity limits on another robot.",
    )
    scale: PositiveFloat = Field(1.0, description="Factor applied to the limits (unitless).")

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """Bounds from ``limits``, the scenario's bounds, or the URDF's."""
        cls = self.constraint_class()
        limits = self.limits if self.limits is not None else env.velocity_limits
        if limits is None:
            source = cls.from_robot(env.robot, self.scale)
        else:
            source = cls(np.asarray(limits, dtype=np.float64) * self.scale)
        if len(source.limits) != env.robot.nu:
            raise ConfigError(f"limits: one per input ({env.robot.nu}), got {len(source.limits)}.")
        return BuiltConstraint(bounds=source.bounds)


class JointLimitsSpec(ConstraintSpecBase):
    """URDF position limits at velocity level: ``gain (q_min - q) <= qdot <= gain (q_max - q)``."""

    type: Literal["joint_limits"]
    gain: PositiveFloat = Field(1.0, description="How fast a limit may be approached, 1/s.")

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """The robot's URDF limits."""
        return BuiltConstraint(
            bounds=self.constraint_class().from_robot(env.robot, self.gain).bounds
        )


class ObstacleDamperSpec(LevelConstraintSpecBase):
    """The velocity damper on every obstacle the laser sees (any robot with a laser)."""

    type: Literal["obstacle_damper"]
    d_influence: PositiveFloat = Field(description="The damper acts below this d, m.")
    d_security: PositiveFloat = Field(description="The distance never crossed, m.")
    xi: PositiveFloat = Field(DAMPER_XI, description="Damper speed, m/s.")

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """One row per obstacle within ``d_influence``, from the laser."""
        damper = self.constraint_class()(self.d_influence, self.d_security, self.xi)
        return BuiltConstraint(
            rows=damper.inequality, priority=self.priority, all_obstacles=True,
            obstacle_reach=damper.obstacle_reach,
            envelopes={"d_influence": self.d_influence, "d_security": self.d_security},
        )  # fmt: skip


class CollisionParameters(StrictModel):
    """The collision damper's envelopes and pairs (:class:`CollisionDamperSpec`, ``hqp``'s)."""

    d_influence: PositiveFloat = Field(description="A pair gets a row below this distance, m.")
    d_security: NonNegativeFloat = Field(description="The distance never crossed, m.")
    xi: PositiveFloat = Field(DAMPER_XI, description="Damper speed, m/s.")
    obstacles: bool = Field(
        True, description="Keep every link from the scene's obstacles (solids of their heights)."
    )
    self_collision: bool = Field(True, description="Keep the links from each other.")

    def damper(self, env: BuildEnvironment, cls: Any = None) -> Any:
        """The :class:`~servoqp.constraints.CollisionDamper` (or ``cls``) on the geometry.

        Raises:
            ConfigError: the robot has no collision geometry, or no pair is left to keep apart.
        """
        try:
            geometry = CollisionGeometry.from_robot(env.robot)
        except RobotDescriptionError as exc:
            raise ConfigError(
                f"{exc} The collision damper needs the robot's collision geometry "
                "(servoqp info ROBOT says what a robot has)."
            ) from None
        solids = env.solids if self.obstacles else []
        geometry = geometry.with_obstacles(solids, self_collision=self.self_collision)
        if not geometry.pairs:
            raise ConfigError(
                "collision_damper: no pair to keep apart (no obstacle in the scene, and "
                "self_collision false or no self-collision pair)."
            )
        damper = CollisionDamper if cls is None else cls
        return damper(geometry, self.d_influence, self.d_security, self.xi)


class CollisionDamperSpec(CollisionParameters, LevelConstraintSpecBase):
    """The velocity damper on every pair of links and obstacles, and of links with each other.

    From the robot's URDF collision geometry (any robot that has one): see
    :class:`~servoqp.constraints.CollisionDamper`.
    """

    type: Literal["collision_damper"]

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """One row per pair within ``d_influence`` (and a face's corners), from the geometry."""
        damper = self.damper(env, self.constraint_class())
        return BuiltConstraint(
            rows=damper.inequality, priority=self.priority,
            envelopes={"d_influence": self.d_influence, "d_security": self.d_security},
        )  # fmt: skip


class FieldOfViewSpec(LevelConstraintSpecBase):
    """Every target point ``margin_px`` inside the image.

    The paper robot's camera, or ``sensors.camera`` on any robot.
    """

    type: Literal["field_of_view"]
    margin_px: NonNegativeFloat = Field(20.0, description="Margin to the image's edges, px.")
    gain: PositiveFloat = Field(1.0, description="How fast an edge may be approached, 1/s.")

    points: list[Point3] | None = Field(
        None,
        description="On any robot: the world points kept in view (those of its camera_points "
        "task), m. The paper robot's are its target's.",
    )

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """Two rows per image coordinate, from the camera."""
        if env.camera is not None:
            points = self.points if self.points else env.target_points
            if points is None or not len(points):
                raise ConfigError(
                    "points: on any robot, the world points to keep in view (m), e.g. those of "
                    "the camera_points task (default: the scene's target)."
                )
            frame, intrinsics, axes = env.camera
            view: FieldOfView = FrameFieldOfView(
                intrinsics, frame, np.array(points), self.margin_px, self.gain, axes
            )
        else:
            assert env.intrinsics is not None  # its need: a camera (the paper robot's)
            view = FieldOfView(env.intrinsics, self.margin_px, self.gain)
        return BuiltConstraint(rows=view.inequality, priority=self.priority)


class AccelerationBoundsSpec(LevelConstraintSpecBase):
    """``|u_i - u_i_prev| <= a_i dt`` between two steps."""

    type: Literal["acceleration_bounds"]
    limits: list[PositiveFloat] = Field(
        min_length=1,
        description="One bound per input, m/s^2 or rad/s^2 (a single value: the same for all).",
    )

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """Bounds (or rows) centred on the last command."""
        nu = env.robot.nu
        values = list(self.limits) * (nu if len(self.limits) == 1 else 1)
        if len(values) != nu:
            raise ConfigError(
                f"limits: one per input ({nu}) or a single one, got {len(self.limits)}."
            )
        constraint = self.constraint_class()(values, env.dt)
        if self.priority is None:
            return BuiltConstraint(bounds=constraint.bounds, recorder=constraint)
        return BuiltConstraint(
            rows=constraint.inequality, priority=self.priority, recorder=constraint
        )


CONSTRAINT_SPECS: dict[str, type[ConstraintSpecBase]] = {
    cls.model_fields["type"].annotation.__args__[0]: cls  # type: ignore[union-attr]
    for cls in (VelocityBoundsSpec, JointLimitsSpec, ObstacleDamperSpec, CollisionDamperSpec,
                FieldOfViewSpec, AccelerationBoundsSpec)
}  # fmt: skip
"""The spec of each built-in YAML constraint type, by its registry name."""


class PluginConstraintSpec(LevelConstraintSpecBase):
    """Your own constraint: ``type: package.module:Class``, or an entry of ``servoqp.constraints``.

    The class has ``bounds(context) -> Bounds | None`` (hard bounds on the inputs) or
    ``inequality(context) -> Inequality | None`` (rows ``G u <= h``), or both; the entry's other
    keys are its constructor's arguments, checked against its signature.
    """

    model_config = ConfigDict(extra="allow")
    type: str = Field(
        description="package.module:Class (with bounds(context) or inequality(context)), or the "
        "name of an entry point of the group servoqp.constraints; the entry's other keys are its "
        "constructor's arguments.",
        json_schema_extra={"not": {"enum": list(CONSTRAINT_SPECS)}},  # one member per type
    )

    def constraint_class(self) -> Any:
        """The class the type names."""
        cls = plugins.load_class(self.type, plugins.CONSTRAINT_GROUP)
        if not any(callable(getattr(cls, method, None)) for method in ("bounds", "inequality")):
            raise ConfigError(
                f"type = '{self.type}': {cls.__name__} is not a constraint: it has neither "
                "bounds(context) nor inequality(context)."
            )
        return cls

    def needs(self) -> tuple[str, ...]:
        """The class's ``needs`` (keys of :data:`~servoqp.tasks.registry.NEEDS`), if any."""
        return plugins.needs_of(self.constraint_class(), self.type, NEEDS)

    def build(self, env: BuildEnvironment) -> BuiltConstraint:
        """Its bounds (hard) and rows (hard, or of level ``priority``)."""
        cls = self.constraint_class()
        constraint = cls(**plugins.arguments(cls, self.model_extra or {}, CONSTRAINT_KEYS))
        rows = getattr(constraint, "inequality", None)
        if self.priority is not None and not callable(rows):
            raise ConfigError(
                "priority: a level holds rows, and this constraint has only bounds(context); "
                "give it inequality(context), or leave priority null (hard)."
            )
        bounds = getattr(constraint, "bounds", None)
        return BuiltConstraint(
            bounds=bounds if callable(bounds) else None,
            rows=rows if callable(rows) else None,
            priority=self.priority,
            all_obstacles=bool(getattr(constraint, "all_obstacles", False)),
            obstacle_reach=float(getattr(constraint, "obstacle_reach", math.inf)),
        )


CONSTRAINT_KEYS = frozenset(LevelConstraintSpecBase.model_fields) - {"type"}
"""The keys every constraint has, which servoqp reads (not constructor arguments)."""


def _constraint_type(value: Any) -> Any:
    return _type_of(
        value, CONSTRAINT_SPECS, plugins.CONSTRAINT_GROUP, PluginConstraintSpec.__name__
    )


ConstraintSpec = Annotated[
    Annotated[VelocityBoundsSpec, Tag("velocity_bounds")]
    | Annotated[JointLimitsSpec, Tag("joint_limits")]
    | Annotated[ObstacleDamperSpec, Tag("obstacle_damper")]
    | Annotated[CollisionDamperSpec, Tag("collision_damper")]
    | Annotated[FieldOfViewSpec, Tag("field_of_view")]
    | Annotated[AccelerationBoundsSpec, Tag("acceleration_bounds")]
    | Annotated[PluginConstraintSpec, Tag(PluginConstraintSpec.__name__)],
    Discriminator(_constraint_type),
]
"""A constraint in YAML: the ``type`` key picks the spec."""


class TaskStackConfig(StrictModel):
    """Your own controller: tasks and constraints of the registry, weighted or prioritised."""

    law: Literal["qp"]
    mode: Literal["hierarchy", "weighted"] = Field(
        "hierarchy",
        description="hierarchy: strict priorities (each task's priority); weighted: one cost.",
    )
    solver: str = Field("daqp", description="QP backend (qpsolvers name: daqp, proxqp, osqp).")
    damping: NonNegativeFloat = Field(
        1e-9,
        description="Weighted mode: weight of ||qdot||^2 / 2 (keeps the cost strictly convex). "
        "Hierarchy: the regularisation of each level.",
    )
    distance_from: Literal["O0", "M"] = Field(
        "O0",
        description="The base point the laser distance is measured from, on the paper robot; "
        "a laser on any robot measures from its own reference_point.",
    )
    tasks: list[TaskSpec] = Field(min_length=1, description="The tasks.")
    constraints: list[ConstraintSpec] = Field(
        default_factory=list, description="The constraints, hard unless a priority is given."
    )
