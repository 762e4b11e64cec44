"""Any robot Pinocchio can load: a fixed-base arm, a humanoid on a free flyer, ...

:class:`RobotModel` is the generic kinematic model the tasks, constraints and QPs work on. Its
base is chosen when it is read (:data:`Base`): fixed, a free flyer, a planar joint, or a
unicycle (a planar joint driven by ``(v, omega)``: differential drive, no sideways motion). Its
inputs are the model's generalised velocity (``nu = nv``; a free flyer's six velocities, in its
LOCAL frame, first), but for a unicycle: ``v = S u`` with ``S`` the unicycle map on the base and
the identity on the joints (``nu = nv - 1``), so that every Jacobian over the inputs is
``J S``. The paper's wheeled robot is one of them, read from its bundled description
(:func:`~servoqp.robot.load_robot`); the closed-form laws read its geometry through
:class:`~servoqp.robot.PaperShape`.
"""

from __future__ import annotations

import importlib
import math
import os
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray, as_vector, index_or_slice
from servoqp.exceptions import RobotDescriptionError, ServoqpWarning, StateError, did_you_mean
from servoqp.robot.description import read_urdf
from servoqp.robot.footprint import collision_footprint, outline
from servoqp.robot.kinematics import REFERENCE_FRAMES, PositionLimits
from servoqp.robot.unicycle import UNICYCLE_INPUT_MAP, Wheels

_FLOAT64 = np.dtype(np.float64)

_UNBOUNDED = 1e300
"""URDF importers write ``DBL_MAX`` for "no limit"; anything beyond this is infinite."""

Base = Literal["fixed", "floating", "planar", "unicycle"]
"""The root of a URDF's tree: fixed to the world, a free flyer (6 velocities), a planar joint
(``x, y, theta``; velocities ``vx, vy, omega`` in the base's axes), or a unicycle (the planar
joint with inputs ``v, omega``: ``vy = 0``)."""

_ROOT_JOINTS = {"floating": pin.JointModelFreeFlyer, "planar": pin.JointModelPlanar,
                "unicycle": pin.JointModelPlanar}  # fmt: skip

EqualLimits = Literal["unlimited", "locked"]
"""What a joint whose URDF limits are equal (``lower == upper``) becomes."""


@dataclass(frozen=True)
class AddedFrame:
    """A frame added to a URDF's model: a camera or a laser mounted where the URDF has none.

    Attributes:
        name: The new frame's name (not one of the model's).
        parent: The frame it is fixed to (any frame of the model: a link, a joint, a sensor).
        placement: Its pose in ``parent`` (``T_parent_frame``).
    """

    name: str
    parent: str
    placement: pin.SE3


class EqualLimitsWarning(ServoqpWarning):
    """Joints of a URDF have equal lower and upper position limits (said once, at load)."""


class FootprintWarning(ServoqpWarning):
    """A mobile base's collision geometry cannot be read, so it has no footprint.

    Its collisions are not tested; the warning, given at load, says what to do.
    """


def _equal_limit_joints(model: pin.Model) -> dict[str, float]:
    """The 1-dof joints whose finite URDF position limits are equal, with that position."""
    lower = _finite_or_inf(model.lowerPositionLimit)
    upper = _finite_or_inf(model.upperPositionLimit)
    found = {}
    for joint_id in range(1, model.njoints):
        joint = model.joints[joint_id]
        if (
            joint.nq == 1
            and math.isfinite(lower[joint.idx_q])
            and lower[joint.idx_q] == upper[joint.idx_q]
        ):
            found[str(model.names[joint_id])] = float(lower[joint.idx_q])
    return found


def _finite_or_inf(values: Any) -> FloatArray:
    array = np.array(values, dtype=np.float64)
    array[array > _UNBOUNDED] = np.inf
    array[array < -_UNBOUNDED] = -np.inf
    return array


class RobotModel:
    """A Pinocchio model with its data, a kinematics cache and named frames.

    Build one with :meth:`from_urdf` or :meth:`from_example_robot_data`. The object keeps one
    ``pin.Data``; it is not meant to be shared between threads.

    Args:
        model: The Pinocchio model (kinematics only).
        name: A label (the robot's name).
        source: Where the model came from, for error messages (a URDF path).
        reference_configurations: Named configurations (``nq``,), e.g. from an SRDF.

    Attributes:
        model: The Pinocchio model.
        data: Its ``pin.Data``.
    """

    def __init__(
        self,
        model: pin.Model,
        *,
        name: str = "",
        source: str = "",
        reference_configurations: Mapping[str, FloatArray] | None = None,
        unicycle: bool = False,
        wheels: Wheels | None = None,
    ) -> None:
        self.model = model
        self.data = model.createData()
        self._oMf = self.data.oMf  # Pinocchio's frame placements (a view, kept: cheaper to index)
        self.name = name or model.name
        self.source = source or self.name
        self.nq = int(model.nq)
        self.nv = int(model.nv)
        root = model.joints[1] if model.njoints > 1 else None
        self.floating_base = root is not None and root.nv == 6 and root.nq == 7
        planar = root is not None and root.shortname() == "JointModelPlanar"
        if unicycle and not planar:
            raise RobotDescriptionError(
                f"{source or name}: a unicycle base needs a planar root joint (read the URDF "
                "with base='unicycle')."
            )
        self.base: Base = (
            "floating" if self.floating_base
            else "unicycle" if unicycle else "planar" if planar else "fixed"
        )  # fmt: skip
        """The root (:data:`Base`)."""
        if wheels is not None and not unicycle:
            raise RobotDescriptionError(f"{source or name}: wheels need a unicycle base.")
        self.wheels = wheels
        """The drive wheels the base turns, if they are joints of the model."""
        driven = self._driven_wheels(wheels) if wheels is not None else {}
        # S, nv x nu: the generalised velocity of the inputs.
        self._input_columns: np.ndarray | None = None  # S selects these velocities (or None)
        self._input_matrix: FloatArray | None = None  # S where it mixes them (wheels)
        self._input_of_velocity = {v: v for v in range(self.nv)}  # a velocity that is an input
        if unicycle:  # v and omega drive vx and omega; vy is none of the inputs
            base_columns = [int(np.flatnonzero(column)[0]) for column in UNICYCLE_INPUT_MAP.T]
            joints = [v for v in range(3, self.nv) if v not in driven]
            columns = base_columns + joints
            self._input_of_velocity = {v: i for i, v in enumerate(columns)}
            if driven:
                S = np.eye(self.nv)[:, columns]
                for velocity, rates in driven.items():  # the wheels turn with (v, omega)
                    S[velocity, :2] = rates
                self._input_matrix = S
            else:
                self._input_columns = np.array(columns, dtype=int)
        self.nu = self.nv - (1 + len(driven) if unicycle else 0)
        self._configuration_label = f"configuration of {self.name} (nq = {self.nq})"
        self._input_label = f"input of {self.name} (nu = {self.nu})"
        self.reference_configurations = {
            key: np.array(value, dtype=np.float64)
            for key, value in (reference_configurations or {}).items()
        }
        self._placed: bytes | None = None
        self._planar_poses: dict[int, tuple[float, float, float]] = {}
        self._frame_ids: dict[str, int] = {}
        self._gathers: dict[tuple[int, ...], np.ndarray] = {}  # of frame_jacobian_rows
        self._posture_v = self._joint_velocity_indices()
        self._posture_iv = np.array([v for _, v, _ in self._posture_v], dtype=int)
        posture_inputs = [self._input_of_velocity[v] for _, v, _ in self._posture_v]
        self._posture_J = np.zeros((len(self._posture_iv), self.nu))
        self._posture_J[np.arange(len(self._posture_iv)), posture_inputs] = 1.0
        self._posture_J.flags.writeable = False
        self._posture_index = index_or_slice(self._posture_iv)
        self._reference_checked: bytes | None = None
        self.urdf_path: Path | None = None
        """The URDF the model was read from (set by :meth:`from_urdf`), for the viewer."""
        self.srdf_path: Path | None = None
        """The SRDF read with it, if any: its ``disable_collisions`` pairs are not kept apart."""
        self.description_file: Path | None = None
        """The YAML file that says how the URDF was read, if any (the paper robot's)."""
        self.locked_joints: dict[str, float] = {}
        """The joints fixed when it was read, by name."""
        self.joint_aliases: dict[str, str] = {}
        """Short names of joints, by short name (``q1: arm_joint_1``): what the robot's
        description calls them; the logs and the inputs use them (``q1``, ``q1dot``)."""
        self.named_frames: dict[str, str] = {}
        """Frames (and joints) by their role in the robot's description (``camera``,
        ``laser``, ``base``, ...): where its sensors are unless a scenario says otherwise."""
        self.camera_axes = "opencv"
        """The axes of the ``camera`` of :attr:`named_frames`: ``paper`` (x left, y up) or
        ``opencv``."""
        self.default_posture = "neutral"
        """The posture a scenario starts from unless it names one."""
        self.footprint: FloatArray | None = None
        """The base's outline in its frame (corners, m) for collision checks, if known."""

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_urdf(
        cls,
        path: str | Path,
        *,
        base: Base = "fixed",
        locked_joints: Mapping[str, float] | None = None,
        srdf: str | Path | None = None,
        name: str = "",
        equal_limits: EqualLimits = "unlimited",
        wheels: Wheels | None = None,
        frames: Sequence[AddedFrame] = (),
        footprint: Sequence[Sequence[float]] | None = None,
        package_dirs: Sequence[Path] = (),
    ) -> RobotModel:
        """Load the kinematic tree of a URDF (no visual meshes are read).

        Args:
            path: The URDF file.
            base: The tree's root (:data:`Base`): ``fixed`` to the world (an arm), on a
                ``floating`` free flyer (a humanoid, a quadruped), a ``planar`` joint, or a
                ``unicycle`` (a wheeled base driven by ``v, omega``; lock or drop its wheel
                joints with ``locked_joints``).
            locked_joints: Joints to fix, by name, at the given position (rad or m), e.g. a
                gripper's fingers.
            srdf: An SRDF whose ``group_state`` entries become :attr:`reference_configurations`.
            name: A label (default: the URDF's robot name).
            wheels: A unicycle's drive wheels, joints of the URDF that the base then turns
                (rolling without slipping; they are no inputs); or lock them.
            frames: Frames to add, each fixed to a frame of the model (a camera on a wrist, a
                laser on a base the URDF has none on).
            footprint: A planar or unicycle base's outline in its frame, corners ``(x, y)``
                in m (their convex hull); default: the hull of the collision geometry of the
                base's links and wheels, seen from above
                (:func:`~servoqp.robot.footprint.collision_footprint`), None if they have none
                (or it cannot be read: a :class:`FootprintWarning` says why).
            package_dirs: Where that geometry's ``package://`` meshes are, besides the
                URDF's ancestors.
            equal_limits: What a 1-dof joint whose URDF limits are equal becomes (a wheel
                written ``lower = upper = 0``, as centauro's, or a pendulum's joints):
                ``unlimited`` (no position limit, as Pink reads it) or ``locked`` (fixed at
                that position). One :class:`EqualLimitsWarning` names them; a joint in
                ``locked_joints`` is locked where it says, and not named.

        Raises:
            RobotDescriptionError: if the file is missing or unreadable, a locked joint is
                not in it, or ``equal_limits`` is neither choice.
        """
        if base not in ("fixed", *_ROOT_JOINTS):
            raise RobotDescriptionError(
                f"base must be one of fixed, floating, planar, unicycle; got {base!r}."
            )
        if equal_limits not in ("unlimited", "locked"):
            raise RobotDescriptionError(
                f"equal_limits must be 'unlimited' or 'locked', got {equal_limits!r}."
            )
        urdf = Path(path)
        model = read_urdf(urdf, _ROOT_JOINTS[base]() if base in _ROOT_JOINTS else None)
        references: dict[str, FloatArray] = {}
        if srdf is not None:
            if not Path(srdf).is_file():
                raise RobotDescriptionError(f"SRDF not found: {srdf}.")
            try:
                pin.loadReferenceConfigurations(model, str(srdf), False)
            except (RuntimeError, ValueError) as exc:
                raise RobotDescriptionError(
                    f"{srdf}: not an SRDF Pinocchio can read: {str(exc).strip()}."
                ) from None
            references = {
                entry.key(): np.array(entry.data()) for entry in model.referenceConfigurations
            }
        locked = dict(locked_joints or {})
        equal = {k: v for k, v in _equal_limit_joints(model).items() if k not in locked}
        if equal:
            names = ", ".join(f"{joint} ({position:g})" for joint, position in equal.items())
            if equal_limits == "locked":
                locked.update(equal)
                what = "they are locked there"
            else:
                what = "they are treated as unlimited (equal_limits: locked fixes them there)"
            warnings.warn(
                f"{urdf}: {len(equal)} joint(s) with equal lower and upper position limits: "
                f"{names}; {what}.",
                EqualLimitsWarning,
                stacklevel=2,
            )
        if locked:
            model, references = _lock(model, locked, references, str(urdf))
        for frame in frames:
            _add_frame(model, frame, str(urdf))
        robot = cls(
            model,
            name=name,
            source=str(urdf),
            reference_configurations=references,
            unicycle=base == "unicycle",
            wheels=wheels,
        )
        robot.urdf_path = urdf
        robot.srdf_path = Path(srdf) if srdf is not None else None
        robot.locked_joints = locked
        if footprint is not None and base not in ("planar", "unicycle"):
            raise RobotDescriptionError(
                f"{urdf}: a footprint is the outline of a planar or unicycle base (base: {base})."
            )
        if footprint is not None:
            corners = np.asarray(footprint, dtype=np.float64)
            robot.footprint = outline(corners, f"{urdf}: footprint")
        elif base in ("planar", "unicycle"):
            drive = () if wheels is None else (wheels.left, wheels.right)
            try:
                robot.footprint = collision_footprint(urdf, drive, package_dirs)
            except RobotDescriptionError as exc:  # the kinematics load without it
                warnings.warn(
                    f"{exc} The base has no footprint: its collisions with the obstacles are "
                    "not tested.",
                    FootprintWarning,
                    stacklevel=2,
                )
        return robot

    @classmethod
    def from_example_robot_data(
        cls,
        robot: str,
        *,
        locked_joints: Mapping[str, float] | None = None,
        equal_limits: EqualLimits = "unlimited",
        base: Base | None = None,
        wheels: Wheels | None = None,
        frames: Sequence[AddedFrame] = (),
        footprint: Sequence[Sequence[float]] | None = None,
    ) -> RobotModel:
        """Load a robot shipped by the ``example-robot-data`` package, from the installed files.

        Only the kinematic tree is read (no meshes, no network). The SRDF's reference postures
        (``half_sitting`` for talos, ``default`` for panda) are kept.

        Args:
            robot: The package's name for it: ``panda``, ``ur5``, ``talos``, ...
            locked_joints: Joints to fix, by name (see :meth:`from_urdf`).
            equal_limits: Joints with equal URDF limits: ``unlimited`` or ``locked`` (see
                :meth:`from_urdf`).
            base: The root (see :meth:`from_urdf`); default the package's own (a free flyer
                for talos, fixed for panda).
            wheels: A unicycle's drive wheels (see :meth:`from_urdf`).
            frames: Frames to add (see :meth:`from_urdf`).
            footprint: A planar or unicycle base's outline (see :meth:`from_urdf`); default
                its collision geometry's.

        Raises:
            RobotDescriptionError: if the package is not installed (with the install command)
                or does not know ``robot``.
        """
        try:
            loaders = importlib.import_module("example_robot_data.robots_loader")
            paths = importlib.import_module("example_robot_data.utils")
        except ImportError as exc:
            raise RobotDescriptionError(
                "example-robot-data is not installed: make install, or pip install -e '.[robots]' "
                "from the repository (or pip install example-robot-data-loaders)."
            ) from exc
        known: dict[str, Any] = loaders.ROBOTS
        if robot not in known:
            raise RobotDescriptionError(
                f"example-robot-data has no robot '{robot}'.{did_you_mean(robot, known)} "
                f"Known: {', '.join(sorted(known))}."
            )
        loader = known[robot]
        relative = Path(loader.path) / loader.urdf_subpath / loader.urdf_filename
        root = Path(os.path.normpath(paths.getModelPath(str(relative))))  # no site-packages/../..
        srdf = None
        if loader.srdf_filename:
            srdf = root / loader.path / loader.srdf_subpath / loader.srdf_filename
        return cls.from_urdf(
            root / relative,
            base=base if base is not None else ("floating" if loader.free_flyer else "fixed"),
            locked_joints=locked_joints,
            srdf=srdf if srdf is not None and srdf.is_file() else None,
            name=robot,
            equal_limits=equal_limits,
            wheels=wheels,
            frames=frames,
            footprint=footprint,
        )

    # ------------------------------------------------------------------ configurations
    def check_configuration(self, q: Any) -> FloatArray:
        """Return ``q`` (``nq`` finite numbers) as a float vector.

        Raises:
            StateError: naming the expected size.
        """
        return as_vector(q, self.nq, self._configuration_label)

    def check_input(self, u: Any) -> FloatArray:
        """Return ``u`` (``nu`` finite numbers) as a float vector.

        Raises:
            StateError: naming the expected size.
        """
        return as_vector(u, self.nu, self._input_label)

    def neutral(self) -> FloatArray:
        """Pinocchio's neutral configuration (zero joint angles, identity base)."""
        return np.asarray(pin.neutral(self.model))

    def posture_names(self) -> list[str]:
        """The postures a scenario or a posture task may name.

        ``neutral`` (Pinocchio's neutral configuration) and the SRDF's (``default``,
        ``half_sitting``, ...); a posture task also takes ``initial``.
        """
        return ["neutral", *sorted(set(self.reference_configurations) - {"neutral"})]

    def reference_configuration(self, key: str) -> FloatArray:
        """A named posture: ``neutral``, or one from the SRDF (e.g. ``half_sitting``).

        Raises:
            StateError: listing the known names (:meth:`posture_names`).
        """
        if key == "neutral" and key not in self.reference_configurations:
            return self.neutral()
        if key not in self.reference_configurations:
            known = self.posture_names()
            raise StateError(
                f"{self.source}: no posture '{key}'.{did_you_mean(key, known)} "
                f"Known: {', '.join(known)}."
            )
        reference: FloatArray = self.reference_configurations[key].copy()
        return reference

    def random_configuration(self, rng: np.random.Generator, margin: float = 0.0) -> FloatArray:
        """A configuration drawn uniformly within the joint limits, ``margin`` inside them.

        Unbounded coordinates (a free flyer's or a planar base's position) are drawn in
        ``[-1, 1]`` m; a free flyer's orientation and a planar base's heading uniformly.
        """
        q = self.neutral()
        limits = self.position_limits()
        span = limits.upper - limits.lower
        q[limits.configuration_indices] = (
            limits.lower + margin * span + (1.0 - 2.0 * margin) * span * rng.random(len(span))
        )
        if self.floating_base:
            q[0:3] = rng.uniform(-1.0, 1.0, 3)
            quaternion = rng.normal(size=4)
            q[3:7] = quaternion / np.linalg.norm(quaternion)
        elif self.base in ("planar", "unicycle"):
            q[0:2] = rng.uniform(-1.0, 1.0, 2)
            heading = rng.uniform(-math.pi, math.pi)
            q[2:4] = math.cos(heading), math.sin(heading)
        return q

    def integrate(self, q: Any, u: Any, dt: float) -> FloatArray:
        """Configuration after ``dt`` s at constant input ``u``.

        ``pin.integrate`` of ``S u dt``: exact on the Lie group of every joint (a unicycle's
        arc of circle, on its planar joint).
        """
        return self.advance(self.check_configuration(q), self.check_input(u), dt)

    def advance(self, q: FloatArray, u: FloatArray, dt: float) -> FloatArray:
        """:meth:`integrate` of a configuration and an input already checked (the simulator's).

        ``q`` must be ``nq`` finite floats and ``u`` ``nu``: nothing is checked again.
        """
        return np.asarray(pin.integrate(self.model, q, self._generalised(u) * dt))

    def integrate_euler(self, q: Any, u: Any, dt: float) -> FloatArray:
        """:meth:`integrate` to first order on a planar or unicycle base, for comparison.

        The heading is held over ``dt`` (``x += dt (vx cos theta - vy sin theta)``, ...); the
        joints move as in :meth:`integrate`.

        Raises:
            StateError: on any other base.
        """
        if self.base not in ("planar", "unicycle"):
            raise StateError(
                f"{self.source}: the first-order (euler) integrator is for a planar or unicycle "
                f"base; this robot's base is {self.base}."
            )
        return self.advance_euler(self.check_configuration(q), self.check_input(u), dt)

    def advance_euler(self, q: FloatArray, u: FloatArray, dt: float) -> FloatArray:
        """:meth:`integrate_euler` of a configuration and an input already checked."""
        step = self._generalised(u) * dt
        moved = np.asarray(pin.integrate(self.model, q, step))
        c, s = float(q[2]), float(q[3])
        vx, vy, turn = step[:3].tolist()
        theta = math.atan2(s, c) + turn
        moved[0] = q[0] + c * vx - s * vy
        moved[1] = q[1] + s * vx + c * vy
        moved[2], moved[3] = math.cos(theta), math.sin(theta)
        return moved

    def velocity(self, u: Any) -> FloatArray:
        """The generalised velocity ``S u`` (``nv``,) of the inputs ``u`` (``nu``,)."""
        return self._generalised(self.check_input(u))

    def _generalised(self, checked: FloatArray) -> FloatArray:
        """:meth:`velocity` of inputs already checked."""
        if self._input_matrix is not None:
            mixed: FloatArray = self._input_matrix @ checked
            return mixed
        if self._input_columns is None:
            return checked
        v: FloatArray = np.zeros(self.nv)
        v[self._input_columns] = checked
        return v

    @property
    def input_map(self) -> FloatArray:
        """``S`` (``nv x nu``): the generalised velocity of the inputs.

        The identity, but for a unicycle, whose base block is ``[[1, 0], [0, 0], [0, 1]]``
        (and whose wheels' rows, if they are joints, are their rates: :class:`Wheels`).
        """
        if self._input_matrix is not None:
            copy: FloatArray = self._input_matrix.copy()
            return copy
        if self._input_columns is None:
            return np.eye(self.nv)
        return np.eye(self.nv)[:, self._input_columns]

    def difference(self, q0: Any, q1: Any) -> FloatArray:
        """``q1 - q0`` on the configuration manifold (``nv``,, a generalised velocity).

        The constant generalised velocity that takes ``q0`` to ``q1`` in 1 s (for a unicycle,
        no input may: it cannot slide sideways).
        """
        return np.asarray(
            pin.difference(self.model, self.check_configuration(q0), self.check_configuration(q1))
        )

    # ------------------------------------------------------------------ kinematics
    def frame_id(self, frame: str) -> int:
        """The index of a frame, by name.

        Raises:
            RobotDescriptionError: with a "did you mean" among the model's frames.
        """
        if frame not in self._frame_ids:
            if not self.model.existFrame(frame):
                names = [f.name for f in self.model.frames]
                raise RobotDescriptionError(
                    f"{self.source}: no frame '{frame}'.{did_you_mean(frame, names)}"
                )
            self._frame_ids[frame] = int(self.model.getFrameId(frame))
        return self._frame_ids[frame]

    def prepare(self, q: Any) -> FloatArray:
        """Check ``q`` and compute its kinematics once, for every task of a control step.

        Returns:
            ``q`` as checked (``nq`` finite floats).

        Raises:
            StateError: naming the expected size.
        """
        return self._placements(q)

    def _placements(self, q: Any) -> FloatArray:
        """Bring ``data`` (placements and joint Jacobians) to ``q``, once per configuration.

        A configuration is checked when it is new, so that asking several frames at the same
        configuration costs one check and one ``computeJointJacobians``. Returns ``q`` as
        checked.
        """
        if type(q) is np.ndarray and q.dtype is _FLOAT64 and q.tobytes() == self._placed:
            known: FloatArray = q
            return known
        checked = self.check_configuration(q)
        pin.computeJointJacobians(self.model, self.data, checked)
        pin.updateFramePlacements(self.model, self.data)
        self._placed = checked.tobytes()
        self._planar_poses.clear()
        return checked

    def frame_placement(self, q: Any, frame: str) -> pin.SE3:
        """``T_world_frame`` of any frame, as a ``pin.SE3`` (a copy)."""
        frame_id = self.frame_id(frame)
        self._placements(q)
        return pin.SE3(self.data.oMf[frame_id])

    def planar_pose(self, q: Any, frame: str) -> tuple[float, float, float]:
        """``(x, y, yaw)`` of a frame in the world plane (m, m, rad).

        Kept until the configuration changes (the laser and the log ask for the same frame).
        """
        frame_id = self.frame_id(frame)
        self._placements(q)
        pose = self._planar_poses.get(frame_id)
        if pose is None:
            # one conversion of the placement (its 4x4 matrix) instead of two
            (c, _, _, x), (s, _, _, y), _, _ = self._oMf[frame_id].homogeneous.tolist()
            pose = self._planar_poses[frame_id] = (x, y, math.atan2(s, c))
        return pose

    def base_pose(self, q: Any) -> tuple[float, float, float] | None:
        """``(x, y, theta)`` of a planar or unicycle base, from ``q``; ``None`` for others."""
        if self.base not in ("planar", "unicycle"):
            return None
        return float(q[0]), float(q[1]), math.atan2(float(q[3]), float(q[2]))

    def frame_pose(self, q: Any, frame: str) -> FloatArray:
        """``T_world_frame`` as a 4x4 homogeneous matrix (a new array)."""
        frame_id = self.frame_id(frame)
        self._placements(q)
        return np.asarray(self._oMf[frame_id].homogeneous)

    def frame_kinematics(self, q: Any, frame: str) -> tuple[pin.SE3, FloatArray]:
        """``T_world_frame`` and the LOCAL frame Jacobian (6 x nu), in one call.

        The placement is Pinocchio's own, valid until the next configuration: read it, do not
        keep it (:meth:`frame_placement` returns a copy).
        """
        frame_id = self.frame_id(frame)
        self._placements(q)
        return self._oMf[frame_id], self._frame_jacobian(frame_id, pin.LOCAL)

    def _frame_jacobian(self, frame_id: int, reference: Any) -> FloatArray:
        """Pinocchio's frame Jacobian over the inputs, ``J S`` (6 x nu).

        (eigenpy returns one column as a vector.)
        """
        return self._over_inputs(pin.getFrameJacobian(self.model, self.data, frame_id, reference))

    def _over_inputs(self, jacobian: FloatArray) -> FloatArray:
        """A Jacobian over Pinocchio's velocity (6 x nv) as one over the inputs, ``J S``."""
        if self.nv == 1:
            return jacobian.reshape(6, 1)
        if self._input_matrix is not None:
            mixed: FloatArray = jacobian @ self._input_matrix
            return mixed
        return jacobian if self._input_columns is None else jacobian[:, self._input_columns]

    def joint_jacobian_world(self, q: Any, joint: int) -> tuple[FloatArray, FloatArray]:
        """A joint's Jacobian over the inputs in world axes: its origin's velocity and ``omega``.

        (``LOCAL_WORLD_ALIGNED``: each 3 x nu.) A point ``p`` moving with the joint has the
        velocity ``v_O + omega x (p - O)``, ``O`` the joint's origin (``data.oMi[joint]``).
        """
        self._placements(q)
        jacobian = self._over_inputs(
            pin.getJointJacobian(self.model, self.data, joint, pin.LOCAL_WORLD_ALIGNED)
        )
        return jacobian[:3], jacobian[3:]

    def frame_jacobian(self, q: Any, frame: str, reference: str = "local") -> FloatArray:
        """6 x nu map from the inputs to the frame's twist ``(v, omega)``.

        Args:
            q: Configuration (``nq``,).
            frame: A frame of the model.
            reference: ``local`` (twist in the frame), ``world`` (spatial twist in the world
                frame) or ``local_world_aligned`` (the frame origin's velocity and the angular
                velocity, in world axes).
        """
        frame_id = self.frame_id(frame)
        self._placements(q)
        return np.asarray(self._frame_jacobian(frame_id, REFERENCE_FRAMES[reference]))

    def frame_jacobian_rows(self, q: Any, frame: str, rows: tuple[int, ...]) -> FloatArray:
        """``rows`` of the LOCAL frame Jacobian over the inputs (``len(rows) x nu``).

        A camera's ``(V_x, V_z, Omega_y)`` (rows 0, 2, 4) at every control step: the entries are
        taken from Pinocchio's Jacobian in one gather (indices kept per rows), not by selecting
        columns then rows.
        """
        frame_id = self.frame_id(frame)
        self._placements(q)
        if self._input_matrix is not None or self.nv == 1:  # the wheels mix the velocities
            return np.asarray(self._frame_jacobian(frame_id, pin.LOCAL)[list(rows)])
        flat = self._gathers.get(rows)
        if flat is None:
            columns = range(self.nv) if self._input_columns is None else self._input_columns
            flat = np.array([row * self.nv + int(c) for row in rows for c in columns])
            self._gathers[rows] = flat
        local = pin.getFrameJacobian(self.model, self.data, frame_id, pin.LOCAL)
        if not local.flags.c_contiguous:
            local = np.ascontiguousarray(local)
        return np.asarray(local.take(flat).reshape(len(rows), self.nu))

    def point_position(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """World position (3,) of a point given by its coordinates ``point`` in ``frame``, m."""
        frame_id = self.frame_id(frame)
        offset = as_vector(point, 3, "point")
        self._placements(q)
        return np.asarray(self._oMf[frame_id].act(offset))

    def point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """3 x nu map from the inputs to the world velocity of a point fixed in ``frame``.

        ``R (J_v - [p]x J_w)`` from the frame's LOCAL Jacobian, ``p`` the point in the frame.
        """
        frame_id = self.frame_id(frame)
        offset = as_vector(point, 3, "point")
        self._placements(q)
        local = self._frame_jacobian(frame_id, pin.LOCAL)
        rotation = self._oMf[frame_id].rotation
        return np.asarray(rotation @ (local[:3] - pin.skew(offset) @ local[3:]))

    def planar_point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0)) -> FloatArray:
        """2 x nu map from the inputs to the velocity in the plane of a point fixed in ``frame``.

        The point is ``(x, y)`` in ``frame``; its velocity is expressed in the frame's own axes
        (its ``x``, ``y`` turned by the frame's yaw): what a laser on that frame sees its
        reference point move by. :meth:`point_jacobian`'s first two rows, turned by the yaw.
        """
        x, y = as_vector(point, 2, "point").tolist()
        world = self.point_jacobian(q, frame, np.array([x, y, 0.0]))[:2]
        _, _, yaw = self.planar_pose(q, frame)
        c, s = math.cos(yaw), math.sin(yaw)
        return np.asarray(np.array([[c, s], [-s, c]]) @ world)

    # ------------------------------------------------------------------ joints
    def _joint_velocity_indices(self) -> list[tuple[int, int, str]]:
        """``(idx_q, idx_v, name)`` of every 1-dof joint below the root.

        Revolute, prismatic and continuous joints; any other below the root is refused.
        """
        indices = []
        first = 1 if self.base == "fixed" else 2  # below a free flyer or a planar root
        for joint_id in range(first, self.model.njoints):
            joint = self.model.joints[joint_id]
            if joint.nv == 0 or int(joint.idx_v) not in self._input_of_velocity:
                continue  # no velocity, or a wheel the base turns
            if joint.nv != 1:
                raise RobotDescriptionError(
                    f"{self.source}: joint '{self.model.names[joint_id]}' has {joint.nv} degrees "
                    "of freedom; only 1-dof joints (revolute, prismatic, continuous) are "
                    "supported below the root."
                )
            indices.append((int(joint.idx_q), int(joint.idx_v), str(self.model.names[joint_id])))
        return indices

    @property
    def configuration_names(self) -> list[str]:
        """A name per coordinate of ``q``, for logs: the base's, then ``q_<joint>``.

        A free flyer: ``x y z qx qy qz qw``; a planar or unicycle base: ``x y cos_theta
        sin_theta``; a continuous joint: ``q_<joint>_cos``, ``q_<joint>_sin``.
        """
        names = {
            "fixed": [], "floating": ["x", "y", "z", "qx", "qy", "qz", "qw"],
            "planar": ["x", "y", "cos_theta", "sin_theta"],
            "unicycle": ["x", "y", "cos_theta", "sin_theta"],
        }[self.base]  # fmt: skip
        first = 1 if self.base == "fixed" else 2
        for joint_id in range(first, self.model.njoints):
            joint, name = self.model.joints[joint_id], str(self.model.names[joint_id])
            if name in self._alias_of:
                names.append(self._alias_of[name])
                continue
            names += [f"q_{name}"] if joint.nq == 1 else [f"q_{name}_cos", f"q_{name}_sin"]
        return names

    @property
    def input_names(self) -> list[str]:
        """A name per input, for logs: the base's, then ``qdot_<joint>``.

        A free flyer: ``vx vy vz wx wy wz`` (LOCAL); planar: ``vx vy omega``; unicycle:
        ``v omega`` (its driven wheels are no inputs).
        """
        names = {
            "fixed": [], "floating": ["vx", "vy", "vz", "wx", "wy", "wz"],
            "planar": ["vx", "vy", "omega"], "unicycle": ["v", "omega"],
        }[self.base]  # fmt: skip
        alias = self._alias_of
        joints = [name for _, _, name in self._posture_v]
        return names + [f"{alias[n]}dot" if n in alias else f"qdot_{n}" for n in joints]

    @property
    def _alias_of(self) -> dict[str, str]:
        """The short name of each aliased joint, by joint."""
        return {joint: alias for alias, joint in self.joint_aliases.items()}

    def name_joints(self, aliases: Mapping[str, str]) -> None:
        """Give joints short names (:attr:`joint_aliases`), e.g. ``{"q1": "arm_joint_1"}``.

        Raises:
            RobotDescriptionError: for a joint that is not one of :attr:`joint_names`, or a
                short name that is another joint's name.
        """
        for alias, joint in aliases.items():
            if joint not in self.joint_names:
                raise RobotDescriptionError(
                    f"{self.source}: joints.{alias}: no joint '{joint}' among the inputs."
                    f"{did_you_mean(joint, self.joint_names)}"
                )
            if alias in self.joint_names and alias != joint:
                raise RobotDescriptionError(
                    f"{self.source}: joints.{alias}: '{alias}' is the name of another joint."
                )
        self.joint_aliases = dict(aliases)

    def _joint(self, joint: str) -> str:
        """The joint a name or a short name (:attr:`joint_aliases`) names."""
        return self.joint_aliases.get(joint, joint)

    def _driven_wheels(self, wheels: Wheels) -> dict[int, FloatArray]:
        """The velocity index of each wheel joint, with its rates per ``(v, omega)``."""
        driven = {}
        for name, rates in zip((wheels.left, wheels.right), wheels.rates(), strict=True):
            if not self.model.existJointName(name):
                names = list(self.model.names)[1:]
                raise RobotDescriptionError(
                    f"{self.source}: wheels: no joint '{name}'.{did_you_mean(name, names)}"
                )
            joint = self.model.joints[self.model.getJointId(name)]
            if joint.nv != 1:
                raise RobotDescriptionError(
                    f"{self.source}: wheels: '{name}' is not a 1-dof joint."
                )
            driven[int(joint.idx_v)] = rates
        return driven

    @property
    def joint_names(self) -> list[str]:
        """The 1-dof joints below the root, in velocity order."""
        return [name for _, _, name in self._posture_v]

    def configuration_index(self, joint: str) -> int:
        """The index of a 1-dof joint below the root in ``q``.

        Raises:
            RobotDescriptionError: with a "did you mean" among :attr:`joint_names`.
        """
        wanted = self._joint(joint)
        for index, _, name in self._posture_v:
            if name == wanted:
                return index
        known = [*self.joint_names, *self.joint_aliases]
        raise RobotDescriptionError(
            f"{self.source}: no joint '{joint}' below the root.{did_you_mean(joint, known)} "
            f"Joints: {self._joint_list()}."
        )

    def joint_input(self, joint: str) -> tuple[int, int]:
        """A revolute or prismatic joint's index in ``q`` and in the inputs.

        Raises:
            RobotDescriptionError: for a joint that is not an input (a "did you mean"), or a
                continuous one (its angle is a point on a circle: use a posture task).
        """
        wanted = self._joint(joint)
        for iq, iv, name in self._posture_v:
            if name == wanted:
                if self.model.joints[self.model.getJointId(name)].nq != 1:
                    raise RobotDescriptionError(
                        f"{self.source}: '{joint}' is a continuous joint; a joint task needs "
                        "a revolute or prismatic one (a posture task takes any)."
                    )
                return iq, self._input_of_velocity[iv]
        known = [*self.joint_names, *self.joint_aliases]
        raise RobotDescriptionError(
            f"{self.source}: no joint '{joint}' among the inputs.{did_you_mean(joint, known)} "
            f"Joints: {self._joint_list()}."
        )

    def _joint_list(self) -> str:
        """The joints below the root, each with its short name if it has one."""
        alias = self._alias_of
        return (
            ", ".join(
                f"{alias[name]} ({name})" if name in alias else name for name in self.joint_names
            )
            or "none"
        )

    def posture_error(self, q: Any, q_ref: Any) -> tuple[FloatArray, FloatArray]:
        """``q ⊖ q_ref`` on the joints below the root, and its Jacobian over the inputs.

        Returns:
            ``e`` (k,), rad or m, and ``J`` (k x nu, read-only), the rows of the joints'
            velocities (``de/dt = J u`` exactly; a continuous joint's angle is wrapped to
            ``(-pi, pi]``).
        """
        if not (type(q) is np.ndarray and q.dtype is _FLOAT64 and q.tobytes() == self._placed):
            q = self.check_configuration(q)
        if not (
            type(q_ref) is np.ndarray
            and q_ref.dtype is _FLOAT64
            and q_ref.tobytes() == self._reference_checked
        ):
            q_ref = self.check_configuration(q_ref)
            self._reference_checked = q_ref.tobytes()  # the same bytes are not checked again
        full = pin.difference(self.model, q_ref, q)
        return full[self._posture_index], self._posture_J

    def position_limits(self) -> PositionLimits:
        """The finite position limits of the URDF, per 1-dof joint.

        Continuous joints have none; nor have joints whose limits are equal (see
        :meth:`from_urdf`: those not locked are unlimited).
        """
        lower = _finite_or_inf(self.model.lowerPositionLimit)
        upper = _finite_or_inf(self.model.upperPositionLimit)
        rows = [
            (iq, self._input_of_velocity[iv], name)
            for iq, iv, name in self._posture_v
            if self.model.nqs[self.model.getJointId(name)] == 1
            and math.isfinite(lower[iq])
            and math.isfinite(upper[iq])
            and lower[iq] != upper[iq]
        ]
        return PositionLimits(
            configuration_indices=np.array([iq for iq, _, _ in rows], dtype=int),
            input_indices=np.array([iv for _, iv, _ in rows], dtype=int),
            lower=np.array([lower[iq] for iq, _, _ in rows]),
            upper=np.array([upper[iq] for iq, _, _ in rows]),
            names=tuple(name for _, _, name in rows),
        )

    def velocity_limits(self) -> FloatArray:
        """``|u_i| <=`` the URDF's velocity limit (``inf`` where none, e.g. a free flyer)."""
        limits = _finite_or_inf(self.model.velocityLimit)
        limits[limits <= 0.0] = np.inf  # a URDF without a limit tag gives 0
        if self._input_columns is None and self._input_matrix is None:
            return limits
        inputs = np.full(self.nu, np.inf)  # the unicycle's (v, omega): none of the URDF's
        for _, velocity, _ in self._posture_v:  # each joint's input
            inputs[self._input_of_velocity[velocity]] = limits[velocity]
        return inputs


def _add_frame(model: pin.Model, frame: AddedFrame, source: str) -> None:
    """Add ``frame`` to ``model`` (an operational frame on its parent's joint).

    Raises:
        RobotDescriptionError: for a name the model has, or a parent it has not.
    """
    names = [f.name for f in model.frames]
    if model.existFrame(frame.name):
        raise RobotDescriptionError(f"{source}: frames: '{frame.name}' is already a frame.")
    if not model.existFrame(frame.parent):
        raise RobotDescriptionError(
            f"{source}: frames: {frame.name}: no parent frame '{frame.parent}'."
            f"{did_you_mean(frame.parent, names)}"
        )
    parent_id = model.getFrameId(frame.parent)
    parent = model.frames[parent_id]
    model.addFrame(
        pin.Frame(
            frame.name, parent.parentJoint, parent_id, parent.placement * frame.placement,
            pin.FrameType.OP_FRAME,
        )
    )  # fmt: skip


def _lock(
    model: pin.Model,
    locked: dict[str, float],
    references: dict[str, FloatArray],
    source: str,
) -> tuple[pin.Model, dict[str, FloatArray]]:
    """Fix joints at given positions (``pin.buildReducedModel``), and shorten the references."""
    q = pin.neutral(model)
    ids = []
    for name, position in locked.items():
        if not model.existJointName(name):
            names = list(model.names)[1:]
            raise RobotDescriptionError(
                f"{source}: no joint '{name}' to lock.{did_you_mean(name, names)}"
            )
        joint_id = model.getJointId(name)
        joint = model.joints[joint_id]
        if joint.nq != 1:
            raise RobotDescriptionError(
                f"{source}: only 1-dof joints can be locked, not '{name}'."
            )
        q[joint.idx_q] = float(position)
        ids.append(joint_id)
    reduced = pin.buildReducedModel(model, ids, q)
    kept = [i for i in range(1, model.njoints) if i not in ids]
    shortened: dict[str, FloatArray] = {}
    for key, value in references.items():
        parts = [
            value[model.joints[i].idx_q : model.joints[i].idx_q + model.joints[i].nq] for i in kept
        ]
        shortened[key] = np.concatenate(parts) if parts else np.zeros(0)
    return reduced, shortened
