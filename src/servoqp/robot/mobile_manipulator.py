"""The paper's robot: a unicycle base carrying a camera on an arm locked planar.

State ``q = [x, y, theta, q1, q5]`` (m, m, rad, rad, rad), input
``qdot = [v, omega, q1dot, q5dot]`` (m/s, rad/s, rad/s, rad/s). The model is a URDF loaded in
Pinocchio with a planar root joint; the arm's joints other than ``q1`` and ``q5`` are locked at
the planar configuration (``pin.buildReducedModel``). Every Jacobian here comes from Pinocchio's
frame Jacobians, except :meth:`MobileManipulator.paper_jacobian`, which evaluates eq. (1) of the
paper on the model's geometry, as a reference. Conventions: ``docs/conventions.md``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray, as_vector
from servoqp.exceptions import PlanarConfigError, RobotDescriptionError, did_you_mean
from servoqp.robot.description import (
    PlanarConfig,
    load_planar_config,
    planar_config_from_mapping,
    read_urdf,
)
from servoqp.robot.kinematics import PositionLimits
from servoqp.robot.model import RobotModel
from servoqp.robot.unicycle import integrate_unicycle

STATE_NAMES = ("x", "y", "theta", "q1", "q5")
"""Names of the state components, units m, m, rad, rad, rad."""

INPUT_NAMES = ("v", "omega", "q1dot", "q5dot")
"""Names of the input components, units m/s, rad/s, rad/s, rad/s."""

REDUCED_TWIST_ROWS = (0, 2, 4)
"""Rows ``V_xc, V_zc, Omega_yc`` of a 6-D twist ordered linear-then-angular."""

_AXIS_TOL = 1e-9
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class PaperParameters:
    """Geometric parameters of eq. (1), read off the model.

    Attributes:
        Dx: Distance from ``M`` to ``O0`` along ``x_M``, m.
        d1: Distance in the plane from the joint-1 axis to the elbow, m (figure 2).
        d2: Distance in the plane from the elbow to the joint-5 axis, m (figure 2).
        camera_offset: ``(c1, c2)``, coordinates of ``O6C`` in ``F0`` when ``q1 = q5``, m; in
            general ``(alpha1, alpha2) = Rot(q1 - q5) (c1, c2)``.
        camera_height: Height of the optical centre ``C`` above the ground, m.
        laser_position: ``(x, y)`` of the laser in the base frame ``F_M``, m.
        laser_height: Height of the laser scan plane above the ground, m.
        laser_mount: Planar pose ``(x, y, yaw)`` of the laser in ``F_M`` (m, m, rad), as
            :class:`servoqp.sensors.ObstacleExtractor` takes it.
    """

    Dx: float
    d1: float
    d2: float
    camera_offset: tuple[float, float]
    camera_height: float
    laser_position: tuple[float, float]
    laser_height: float
    laser_mount: tuple[float, float, float]


@dataclass(frozen=True)
class JointLimits:
    """Position and velocity limits of the controlled joints ``q1`` and ``q5`` (from the URDF).

    Attributes:
        lower: Lower position limits ``(q1, q5)``, rad.
        upper: Upper position limits ``(q1, q5)``, rad.
        velocity: Velocity limits ``(q1dot, q5dot)``, rad/s.
    """

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray


_POSTURE_ROWS = np.array([[0.0, 0.0, 1.0, 0.0], [0.0, 0.0, 0.0, 1.0]])
"""The rows of ``q1dot`` and ``q5dot`` in ``[v, omega, q1dot, q5dot]``."""


def _rot2(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


class MobileManipulator:
    """Kinematic model of the paper's robot (section 2): a preset of any robot's model.

    Its Pinocchio model is :class:`~servoqp.robot.RobotModel`'s reading of its URDF with
    ``base="unicycle"`` and its planar configuration's locked joints (:attr:`robot_model`),
    and every pose and Jacobian is that model's, at the Pinocchio configuration of the state
    (one ``pin.Data``, the robot model's, and its cache). On top of it: the paper's state
    ``[x, y, theta, q1, q5]``, its sensors' frames and the closed forms of eq. (1). Use
    :func:`load_robot` to build one; it is not meant to be shared between threads.

    Attributes:
        robot_model: The robot as any robot (Pinocchio's configuration, the same model).
        model: Its reduced Pinocchio model (planar root joint, ``q1``, ``q5``).
        data: The robot model's ``pin.Data`` (the kinematics at the last state asked).
        full_model: The unreduced model (all six arm joints).
        config: The planar configuration the model was built with.
        urdf_path: The URDF file.
    """

    nq = 5
    """Size of the state ``[x, y, theta, q1, q5]``."""
    nu = 4
    """Size of the input ``[v, omega, q1dot, q5dot]``."""

    def __init__(self, full_model: pin.Model, config: PlanarConfig) -> None:
        self.full_model = full_model
        self.config = config
        self.urdf_path = config.urdf
        _check_planar(full_model, config)
        self.robot_model = RobotModel.from_urdf(
            config.urdf, base="unicycle", locked_joints=dict(config.locked_joints)
        )
        self.model = self.robot_model.model
        _check_order(self.model, config)
        self.data = self.robot_model.data
        self._camera_id = self._frame_id(config.camera_frame, "frames.camera")
        self._base_id = self._frame_id(config.base_frame, "frames.base")
        self._laser_id = self._frame_id(config.laser_frame, "frames.laser")
        self._q1_id = self.model.getJointId(config.q1_joint)
        self._q5_id = self.model.getJointId(config.q5_joint)
        self._elbow_frame = self._frame_id(config.elbow_joint, "joints.elbow")
        # Pinocchio velocity (vx, vy, omega, q1dot, q5dot) from the inputs: the robot model's
        # (v, omega, then the joints' rates in the chain's order, q1 before q5)
        self._input_map = self.robot_model.input_map
        if self.robot_model.nu != self.nu:  # _check_planar locks every other joint
            raise RobotDescriptionError(
                f"{self.urdf_path}: the paper's robot takes {self.nu} inputs (v, omega, q1dot, "
                f"q5dot); its model has {', '.join(self.robot_model.input_names)}."
            )
        self._input_columns = [int(np.flatnonzero(column)[0]) for column in self._input_map.T]
        # Flat indices (C order) of rows 0, 2, 4 and the input columns of a 6 x nv Jacobian.
        nv = self.model.nv
        self._reduced_inputs = np.array(
            [row * nv + col for row in REDUCED_TWIST_ROWS for col in self._input_columns]
        )
        self._q1_iq = self.model.joints[self._q1_id].idx_q
        self._q5_iq = self.model.joints[self._q5_id].idx_q
        self._q_pin = np.zeros(self.model.nq)  # the buffer of :meth:`_configuration`
        self._state: list[float] | None = None  # the state ``_q_pin`` holds
        _check_conventions(self)
        self._parameters = self._read_parameters()
        # A laser fixed on the base moves with the root joint only: its pose is closed-form.
        self._laser_on_base = self.model.frames[self._laser_id].parentJoint == 1

    # ------------------------------------------------------------------ configuration
    def _frame_id(self, name: str, key: str) -> int:
        if not self.model.existFrame(name):
            names = [frame.name for frame in self.model.frames]
            raise RobotDescriptionError(
                f"{self.urdf_path}: no frame '{name}' (planar configuration key {key}, "
                f"{self.config.where}).{did_you_mean(name, names)} "
                f"Frames in the model: {', '.join(names[1:])}."
            )
        return int(self.model.getFrameId(name))

    def frame_id(self, frame: str) -> int:
        """The index of a frame, by name.

        Raises:
            RobotDescriptionError: with the model's frames.
        """
        return self._frame_id(frame, "frame")

    def check_state(self, q: Any) -> FloatArray:
        """Return ``q`` as a float vector after checking it.

        Raises:
            StateError: unless ``q`` is 5 finite numbers ``[x, y, theta, q1, q5]``.
        """
        return as_vector(q, self.nq, "q = [x, y, theta, q1, q5]")

    def check_input(self, qdot: Any) -> FloatArray:
        """Return ``qdot`` as a float vector after checking it.

        Raises:
            StateError: unless ``qdot`` is 4 finite numbers ``[v, omega, q1dot, q5dot]``.
        """
        return as_vector(qdot, self.nu, "qdot = [v, omega, q1dot, q5dot]")

    def pinocchio_configuration(self, q: Any) -> FloatArray:
        """Pinocchio configuration of the reduced model for the state ``q``.

        The planar joint stores ``(x, y, cos theta, sin theta)``.
        """
        configuration: FloatArray = self._configuration(self.check_state(q).tolist()).copy()
        return configuration

    configuration_names = ("x", "y", "theta", "q1", "q5")
    """A name per coordinate of the state, for logs."""
    input_names = ("v", "omega", "q1dot", "q5dot")
    """A name per input, for logs."""
    base = "unicycle"
    """The base: a unicycle, driven by ``(v, omega)``."""

    @property
    def name(self) -> str:
        """The robot's name (the URDF's)."""
        return str(self.full_model.name)

    @property
    def source(self) -> str:
        """The URDF file."""
        return str(self.urdf_path)

    @property
    def footprint(self) -> FloatArray | None:
        """The base's outline in ``F_M`` (corners, m), or ``None``."""
        corners = self.config.footprint
        return None if corners is None else np.array(corners, dtype=np.float64)

    def base_pose(self, q: Any) -> tuple[float, float, float]:
        """``(x, y, theta)`` of ``M``, the base frame, in the world plane (m, m, rad)."""
        return float(q[0]), float(q[1]), float(q[2])

    def planar_pose(self, q: Any, frame: str) -> tuple[float, float, float]:
        """``(x, y, yaw)`` of a frame in the world plane; the base frame's is the state's."""
        if frame == self.config.base_frame:
            return self.base_pose(self.check_state(q))
        placement = self.frame_placement(q, frame)
        rotation, position = placement.rotation, placement.translation
        return (
            float(position[0]),
            float(position[1]),
            math.atan2(float(rotation[1, 0]), float(rotation[0, 0])),
        )

    def home_configuration(self) -> FloatArray:
        """``[0, 0, 0, pi/2, 0]``: base at the origin, arm and camera pointing forward."""
        return np.array([0.0, 0.0, 0.0, math.pi / 2, 0.0])

    @property
    def input_map(self) -> FloatArray:
        """``S``, ``nv x 4``: Pinocchio velocity ``(vx, vy, omega, q1dot, q5dot)`` from ``qdot``.

        The base block is the unicycle map ``[[1, 0], [0, 0], [0, 1]]`` (``vy = 0``).
        """
        return np.array(self._input_map, copy=True)

    def integrate(self, q: Any, qdot: Any, dt: float) -> FloatArray:
        """State after ``dt`` s at constant input ``qdot`` (exact unicycle arc; joints linear).

        Args:
            q: State ``[x, y, theta, q1, q5]``.
            qdot: Input ``[v, omega, q1dot, q5dot]``.
            dt: Duration, s (may be negative).
        """
        q = self.check_state(q)
        qdot = self.check_input(qdot)
        x, y, theta = integrate_unicycle(q[0], q[1], q[2], qdot[0], qdot[1], float(dt))
        return np.array([x, y, theta, q[3] + dt * qdot[2], q[4] + dt * qdot[3]])

    def integrate_euler(self, q: Any, qdot: Any, dt: float) -> FloatArray:
        """:meth:`integrate` to first order (``theta`` held over ``dt``), for comparison."""
        x, y, theta, q1, q5 = self.check_state(q).tolist()
        v, omega, q1dot, q5dot = self.check_input(qdot).tolist()
        return np.array(
            [
                x + dt * v * math.cos(theta),
                y + dt * v * math.sin(theta),
                theta + dt * omega,
                q1 + dt * q1dot,
                q5 + dt * q5dot,
            ]
        )

    # ------------------------------------------------------------------ kinematics
    def _placements(self, q: Any) -> FloatArray:
        """Bring the robot model's ``data`` to the state ``q``; its Pinocchio configuration.

        The robot model computes the kinematics once per configuration, for every pose and
        Jacobian asked at it.
        """
        return self.robot_model.prepare(self._pinocchio(q))

    def _pinocchio(self, q: Any) -> FloatArray:
        """The Pinocchio configuration of the state ``q`` (checked), in a buffer reused."""
        state = self.check_state(q).tolist()
        if state != self._state:
            self._configuration(state)
            self._state = state
        return self._q_pin

    def _configuration(self, state: list[float]) -> FloatArray:
        """:meth:`pinocchio_configuration` of a checked state, as a list."""
        x, y, theta, q1, q5 = state
        values = self._q_pin
        values[0], values[1], values[2], values[3] = x, y, math.cos(theta), math.sin(theta)
        values[self._q1_iq] = q1
        values[self._q5_iq] = q5
        return values

    def frame_pose(self, q: Any, frame: str) -> FloatArray:
        """4x4 world pose ``T_world_frame`` of any frame of the model."""
        return self.robot_model.frame_pose(self._pinocchio(q), frame)

    def camera_pose(self, q: Any) -> FloatArray:
        """4x4 world pose ``T_world_camera`` of the camera optical frame.

        ``z_c`` is the optical axis (horizontal), ``y_c`` points up, ``x_c = y_c x z_c`` to the
        left of the optical axis; the heading of ``z_c`` is ``theta + q1 - q5 - pi/2``.
        """
        self._placements(q)
        return np.array(self.robot_model.data.oMf[self._camera_id].homogeneous)

    def laser_pose(self, q: Any) -> FloatArray:
        """Planar world pose ``(x, y, yaw)`` of the laser scan frame, m and rad."""
        if self._laser_on_base:
            q = self.check_state(q)
            lx, ly, lyaw = self._parameters.laser_mount
            c, s = math.cos(q[2]), math.sin(q[2])
            return np.array([q[0] + c * lx - s * ly, q[1] + s * lx + c * ly, q[2] + lyaw])
        self._placements(q)
        placement = self.robot_model.data.oMf[self._laser_id]
        rotation = placement.rotation
        return np.array(
            [
                placement.translation[0],
                placement.translation[1],
                math.atan2(rotation[1, 0], rotation[0, 0]),
            ]
        )

    def arm_base_position(self, q: Any) -> FloatArray:
        """``O0 = M + Dx x_M``, the foot of the joint-1 axis, in the world plane, m (2,)."""
        self._placements(q)
        return np.array(self.robot_model.data.oMi[self._q1_id].translation[:2])

    def camera_twist_jacobian(self, q: Any) -> FloatArray:
        """6x4 map from ``qdot`` to the camera twist ``(V, Omega)`` expressed in ``F_C``.

        Pinocchio's LOCAL frame Jacobian of the camera frame (linear first, angular second)
        times the input map.
        """
        return self.robot_model.frame_jacobian(self._pinocchio(q), self.config.camera_frame)

    def camera_jacobian(self, q: Any) -> FloatArray:
        """``J_arm``, 3x4: ``T_red = [V_xc, V_zc, Omega_yc] = J_arm qdot``, from Pinocchio.

        Rows 0, 2, 4 of :meth:`camera_twist_jacobian`; columns ``v, omega, q1dot, q5dot``. Equal
        to eq. (1) of the paper (:meth:`paper_jacobian`) under the conventions of
        docs/conventions.md.
        """
        self._placements(q)
        local = pin.getFrameJacobian(self.model, self.robot_model.data, self._camera_id, pin.LOCAL)
        # The input map's columns are unit vectors: (vx, omega, q1dot, q5dot) of the velocity.
        if not local.flags.c_contiguous:
            local = np.ascontiguousarray(local)
        return np.asarray(local.take(self._reduced_inputs).reshape(3, 4))

    def point_position(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """World position (3,) of a point given by its coordinates ``point`` in ``frame``, m."""
        return self.robot_model.point_position(self._pinocchio(q), frame, point)

    def point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0, 0.0)) -> FloatArray:
        """3x4 map from ``qdot`` to the world velocity of a point rigidly attached to ``frame``.

        Args:
            q: State ``[x, y, theta, q1, q5]``.
            frame: Name of a frame of the model (the point moves with this frame's body).
            point: Coordinates of the point in ``frame``, m.

        Returns:
            ``J_p`` with ``pdot = J_p qdot`` in world coordinates, m/s per input.
        """
        return self.robot_model.point_jacobian(self._pinocchio(q), frame, point)

    def planar_point_jacobian(self, q: Any, frame: str, point: Any = (0.0, 0.0)) -> FloatArray:
        """2x4 map from ``qdot`` to the planar velocity of a point ``(x, y)`` fixed in ``frame``.

        In the frame's own axes (:meth:`RobotModel.planar_point_jacobian`); on the base frame
        ``M`` in closed form, the unicycle's ``[[1, -y, 0, 0], [0, x, 0, 0]]``.
        """
        if frame != self.config.base_frame:
            return self.robot_model.planar_point_jacobian(self._pinocchio(q), frame, point)
        self.check_state(q)
        x, y = as_vector(point, 2, "point").tolist()
        return np.array([[1.0, -y, 0.0, 0.0], [0.0, x, 0.0, 0.0]])

    # ------------------------------------------------------------------ Kinematics protocol
    def frame_placement(self, q: Any, frame: str) -> pin.SE3:
        """``T_world_frame`` of any frame of the model, as a ``pin.SE3`` (a copy)."""
        return self.robot_model.frame_placement(self._pinocchio(q), frame)

    def frame_jacobian(self, q: Any, frame: str, reference: str = "local") -> FloatArray:
        """6x4 map from ``qdot = [v, omega, q1dot, q5dot]`` to the frame's twist ``(v, omega)``.

        Pinocchio's frame Jacobian in ``reference`` (``local``, ``world`` or
        ``local_world_aligned``) over the unicycle's inputs.
        """
        return self.robot_model.frame_jacobian(self._pinocchio(q), frame, reference)

    def prepare(self, q: Any) -> FloatArray:
        """Check the state ``q`` (the kinematics are computed when first asked).

        Raises:
            StateError: unless ``q`` is 5 finite numbers ``[x, y, theta, q1, q5]``.
        """
        return self.check_state(q)

    def frame_kinematics(self, q: Any, frame: str) -> tuple[pin.SE3, FloatArray]:
        """``T_world_frame`` and the LOCAL frame Jacobian over the inputs (6x4), in one call.

        The placement is Pinocchio's own, valid until the next state: read it, do not keep it.
        """
        return self.robot_model.frame_kinematics(self._pinocchio(q), frame)

    def posture_error(self, q: Any, q_ref: Any) -> tuple[FloatArray, FloatArray]:
        """``(q1 - q1_ref, q5 - q5_ref)`` and its Jacobian, the rows of ``q1dot`` and ``q5dot``.

        The base pose is not a posture: a posture task leaves ``v`` and ``omega`` free.
        """
        q = self.check_state(q)
        q_ref = self.check_state(q_ref)
        return q[3:5] - q_ref[3:5], _POSTURE_ROWS.copy()

    def joint_input(self, joint: str) -> tuple[int, int]:
        """``q1`` (or its URDF joint): (3, 2); ``q5``: (4, 3): its state and input indices.

        Raises:
            RobotDescriptionError: for any other name.
        """
        index = self.configuration_index(joint)
        return index, index - 1

    def configuration_index(self, joint: str) -> int:
        """The index of ``q1`` (3) or ``q5`` (4) in the state (or of their URDF joints).

        Raises:
            RobotDescriptionError: for any other name.
        """
        indices = {"q1": 3, "q5": 4, self.config.q1_joint: 3, self.config.q5_joint: 4}
        if joint not in indices:
            raise RobotDescriptionError(
                f"no joint '{joint}' in the state; the joints are q1 and q5 "
                f"({self.config.q1_joint}, {self.config.q5_joint}).{did_you_mean(joint, indices)}"
            )
        return indices[joint]

    def position_limits(self) -> PositionLimits:
        """The URDF limits of ``q1`` (state index 3, input 2) and ``q5`` (4, 3)."""
        limits = self.joint_limits()
        return PositionLimits(
            configuration_indices=np.array([3, 4]),
            input_indices=np.array([2, 3]),
            lower=limits.lower,
            upper=limits.upper,
            names=(self.config.q1_joint, self.config.q5_joint),
        )

    def velocity_limits(self) -> FloatArray:
        """``(inf, inf, q1dot_max, q5dot_max)``: the URDF bounds the joints, not the wheels."""
        return np.array([np.inf, np.inf, *self.joint_limits().velocity])

    # ------------------------------------------------------------------ eq. (1)
    def paper_parameters(self) -> dict[str, Any]:
        """Parameters of eq. (1) read off the model: ``Dx``, ``d1``, ``d2`` and more (m).

        See :class:`PaperParameters` for the keys.
        """
        p = self._parameters
        return {
            "Dx": p.Dx,
            "d1": p.d1,
            "d2": p.d2,
            "camera_offset": p.camera_offset,
            "camera_height": p.camera_height,
            "laser_position": p.laser_position,
            "laser_height": p.laser_height,
            "laser_mount": p.laser_mount,
        }

    @property
    def parameters(self) -> PaperParameters:
        """The parameters of eq. (1) as a typed value."""
        return self._parameters

    def camera_offset_in_f0(self, q: Any) -> FloatArray:
        """``(alpha1, alpha2)``: coordinates of ``O6C`` in ``F0`` (m), functions of ``q1 - q5``."""
        q = self.check_state(q)
        return np.asarray(_rot2(q[3] - q[4]) @ np.asarray(self._parameters.camera_offset))

    def paper_jacobian(self, q: Any) -> FloatArray:
        """``J_arm`` from eq. (1) of the paper, with the ``alpha_i`` of the model's geometry.

        ``[[cos(q1-q5), a4, a5, a6], [sin(q1-q5), a7, a8, a9], [0, 1, 1, -1]]``; a reference for
        :meth:`camera_jacobian`, which is computed by Pinocchio.
        """
        q = self.check_state(q)
        q1, q5 = q[3], q[4]
        a1, a2 = self.camera_offset_in_f0(q)
        Dx = self._parameters.Dx
        L = self._parameters.d1 + self._parameters.d2
        s, c = math.sin(q1 - q5), math.cos(q1 - q5)
        a4 = (Dx + a2) * s + a1 * c + L * math.cos(q5)
        a5 = L * math.cos(q5) + a1 * c + a2 * s
        a6 = -a2 * s - a1 * c
        a7 = -(Dx + a2) * c + a1 * s - L * math.sin(q5)
        a8 = -L * math.sin(q5) + a1 * s - a2 * c
        a9 = a2 * c - a1 * s
        return np.array([[c, a4, a5, a6], [s, a7, a8, a9], [0.0, 1.0, 1.0, -1.0]])

    def _check_pan_state(self, q: Any) -> FloatArray:
        q = self.check_state(q)
        if abs(q[4]) > 1e-12:
            raise PlanarConfigError(
                f"The pan-platform variant (sec. 4) locks q5 at 0; got q5 = {q[4]!r} rad. "
                "Pass a state whose last component is 0."
            )
        return np.asarray(q, dtype=np.float64)

    def pan_jacobian(self, q: Any) -> FloatArray:
        """``J_p1`` (3x3) of the pan platform of sec. 4, from Pinocchio.

        ``q5`` is locked at 0; the columns are ``v, omega, q1dot``.

        Raises:
            PlanarConfigError: if ``q5 != 0``.
        """
        return self.camera_jacobian(self._check_pan_state(q))[:, :3]

    def paper_pan_jacobian(self, q: Any) -> FloatArray:
        """``J_p1`` from eq. (1): the fourth column removed and ``q5 = 0`` in the ``alpha_i``."""
        return self.paper_jacobian(self._check_pan_state(q))[:, :3]

    def joint_limits(self) -> JointLimits:
        """Position and velocity limits of ``q1`` and ``q5`` read from the URDF."""
        iq = [self._q1_iq, self._q5_iq]
        iv = [self.model.joints[self._q1_id].idx_v, self.model.joints[self._q5_id].idx_v]
        return JointLimits(
            lower=np.array(self.model.lowerPositionLimit[iq]),
            upper=np.array(self.model.upperPositionLimit[iq]),
            velocity=np.array(self.model.velocityLimit[iv]),
        )

    def _read_parameters(self) -> PaperParameters:
        # Reference state: base at the origin, q1 = q5 = 0 so that the world frame is F_M and
        # the F0 coordinates of a world vector w are Rot(pi/2) w.
        self._placements(np.zeros(5))
        data = self.robot_model.data
        o0 = data.oMi[self._q1_id].translation
        o5 = data.oMi[self._q5_id].translation
        elbow = data.oMf[self._elbow_frame].translation
        camera = data.oMf[self._camera_id].translation
        laser = data.oMf[self._laser_id].translation
        laser_rotation = data.oMf[self._laser_id].rotation
        base = data.oMf[self._base_id].translation
        to_f0 = _rot2(math.pi / 2)
        offset = to_f0 @ (camera - o5)[:2]
        return PaperParameters(
            Dx=float(o0[0]),
            d1=float(np.linalg.norm((elbow - o0)[:2])),
            d2=float(np.linalg.norm((o5 - elbow)[:2])),
            camera_offset=(float(offset[0]), float(offset[1])),
            camera_height=float(camera[2] - base[2]),
            laser_position=(float(laser[0]), float(laser[1])),
            laser_height=float(laser[2] - base[2]),
            laser_mount=(
                float(laser[0]),
                float(laser[1]),
                math.atan2(laser_rotation[1, 0], laser_rotation[0, 0]),
            ),
        )


def _check_planar(full_model: pin.Model, config: PlanarConfig) -> None:
    """Check that the planar configuration locks every arm joint but q1 and q5, within limits.

    Raises:
        PlanarConfigError: naming the configuration's key and what is wrong.
    """
    where = config.where
    names = list(full_model.names)
    for joint, value in config.locked_joints.items():
        if not full_model.existJointName(joint):
            raise PlanarConfigError(
                f"{where}: locked_joints.{joint}: no joint '{joint}' in {config.urdf}."
                f"{did_you_mean(joint, names)} Joints: {', '.join(names[1:])}."
            )
        joint_id = full_model.getJointId(joint)
        joint_model = full_model.joints[joint_id]
        if joint_model.nq != 1:
            raise PlanarConfigError(
                f"{where}: locked_joints.{joint} is a joint with {joint_model.nq} configuration "
                "variables; only 1-dof joints (revolute, prismatic) can be locked to one value."
            )
        lower = full_model.lowerPositionLimit[joint_model.idx_q]
        upper = full_model.upperPositionLimit[joint_model.idx_q]
        if not lower - 1e-9 <= value <= upper + 1e-9:
            raise PlanarConfigError(
                f"{where}: locked_joints.{joint} = {value} rad is outside the joint's limits "
                f"[{lower}, {upper}] rad in {config.urdf}."
            )

    for key, joint in (("q1", config.q1_joint), ("q5", config.q5_joint)):
        if not full_model.existJointName(joint):
            raise PlanarConfigError(
                f"{where}: joints.{key}: no joint '{joint}' in {config.urdf}."
                f"{did_you_mean(joint, names)} Joints: {', '.join(names[1:])}."
            )
        if joint in config.locked_joints:
            raise PlanarConfigError(
                f"{where}: joints.{key} = '{joint}' is also in locked_joints; a controlled joint "
                "cannot be locked."
            )
        joint_model = full_model.joints[full_model.getJointId(joint)]
        if joint_model.nq != 1 or joint_model.nv != 1:
            raise PlanarConfigError(
                f"{where}: joints.{key} = '{joint}' must be a revolute joint with limits "
                f"(1 configuration variable), got {joint_model.shortname()}."
            )
    if not full_model.existJointName(config.elbow_joint):
        raise PlanarConfigError(
            f"{where}: joints.elbow: no joint '{config.elbow_joint}' in {config.urdf}."
            f"{did_you_mean(config.elbow_joint, names)}"
        )

    free = [
        name
        for name in names[2:]
        if name not in config.locked_joints and name not in (config.q1_joint, config.q5_joint)
    ]
    if free:
        raise PlanarConfigError(
            f"{where}: joints {', '.join(free)} are neither locked nor controlled; add them to "
            "locked_joints (the paper's robot is controlled through q1 and q5 only)."
        )


def _check_order(reduced: pin.Model, config: PlanarConfig) -> None:
    """q1 before q5 in the chain (the columns of eq. (1))."""
    order = [reduced.getJointId(config.q1_joint), reduced.getJointId(config.q5_joint)]
    if order[0] > order[1]:
        raise PlanarConfigError(
            f"{config.where}: joint q1 = '{config.q1_joint}' must come before q5 = "
            f"'{config.q5_joint}' in the kinematic chain."
        )


def _joint_axis_world(robot: MobileManipulator, joint_id: int, q: FloatArray) -> FloatArray:
    """Unit rotation axis of a revolute joint in world coordinates."""
    model, data = robot.model, robot.robot_model.data
    robot._placements(q)
    column = pin.getJointJacobian(model, data, joint_id, pin.LOCAL_WORLD_ALIGNED)[
        3:, model.joints[joint_id].idx_v
    ]
    return np.asarray(column / np.linalg.norm(column))


def _check_conventions(robot: MobileManipulator) -> None:
    """Check the frame conventions (docs/conventions.md) on sample states.

    Raises with what was measured and what is expected.
    """
    config = robot.config
    locked = ", ".join(f"{name} = {value:g}" for name, value in config.locked_joints.items())
    rng = np.random.default_rng(0)
    samples = [np.zeros(5), robot.home_configuration()]
    samples += [
        rng.uniform([-3, -3, -math.pi, -1.0, -1.0], [3, 3, math.pi, 1.0, 1.0]) for _ in range(3)
    ]
    for q in samples:
        axis1 = _joint_axis_world(robot, robot._q1_id, q)
        axis5 = _joint_axis_world(robot, robot._q5_id, q)
        if np.linalg.norm(axis1 - _Z) > 1e-6:
            raise PlanarConfigError(
                f"{config.where}: with locked joints ({locked}) the joint-1 axis "
                f"'{config.q1_joint}' is {np.round(axis1, 6).tolist()} in the world frame at "
                f"q = {np.round(q, 3).tolist()}; it must be the upward vertical [0, 0, 1]."
            )
        if np.linalg.norm(axis5 + _Z) > 1e-6:
            raise PlanarConfigError(
                f"{config.where}: with locked joints ({locked}) the joint-5 axis "
                f"'{config.q5_joint}' is {np.round(axis5, 6).tolist()} in the world frame at "
                f"q = {np.round(q, 3).tolist()}; it must be the downward vertical [0, 0, -1] "
                "(docs/conventions.md). Change the locked values so that joints 1 and 5 are "
                "vertical."
            )
        pose = robot.camera_pose(q)
        y_c, z_c = pose[:3, 1], pose[:3, 2]
        if np.linalg.norm(y_c - _Z) > 1e-6 or abs(z_c[2]) > 1e-6:
            raise PlanarConfigError(
                f"{config.where}: the camera frame '{config.camera_frame}' must have its optical "
                f"axis z_c horizontal and y_c pointing up; got z_c = {np.round(z_c, 6).tolist()}, "
                f"y_c = {np.round(y_c, 6).tolist()} with locked joints ({locked})."
            )
        heading = math.atan2(z_c[1], z_c[0])
        expected = q[2] + q[3] - q[4] - math.pi / 2
        if abs(math.remainder(heading - expected, 2 * math.pi)) > 1e-6:
            raise RobotDescriptionError(
                f"{robot.urdf_path}: the camera heading is {heading:.6f} rad at "
                f"q = {np.round(q, 3).tolist()}; the paper's conventions need "
                f"theta + q1 - q5 - pi/2 = {expected:.6f} rad (z_c along x1 when q5 = 0, x1 at "
                "q1 - pi/2 from x_M)."
            )
        robot._placements(q)
        o0 = robot.robot_model.data.oMi[robot._q1_id].translation
        o5 = robot.robot_model.data.oMi[robot._q5_id].translation
        arm = o5[:2] - o0[:2]
        phi = q[2] + q[3] - math.pi / 2
        lateral = -math.sin(phi) * arm[0] + math.cos(phi) * arm[1]
        if abs(lateral) > 1e-9 or arm @ np.array([math.cos(phi), math.sin(phi)]) <= 0:
            raise RobotDescriptionError(
                f"{robot.urdf_path}: the joint-5 axis must lie on x1, ahead of O1 (x1 at angle "
                f"q1 - pi/2 from x_M); it is {lateral:.6g} m to the side of x1 at "
                f"q = {np.round(q, 3).tolist()}."
            )
        base = robot.robot_model.data.oMf[robot._base_id]
        o0_base = base.actInv(o0)
        if abs(o0_base[1]) > 1e-9:
            raise RobotDescriptionError(
                f"{robot.urdf_path}: O0 (joint '{config.q1_joint}') must lie on the x_M axis of "
                f"'{config.base_frame}'; it is {o0_base[1]:.6g} m to the side."
            )
        if abs(o0_base[0]) < 1e-6:
            raise RobotDescriptionError(
                f"{robot.urdf_path}: O0 (joint '{config.q1_joint}') is at M; the paper's model "
                "needs Dx != 0 (O0 must be a holonomic point of the base, det(J_VS) = -Dx)."
            )


def load_robot(
    urdf: str | Path | None = None,
    planar_config: str | Path | Mapping[str, Any] | PlanarConfig | None = None,
) -> MobileManipulator:
    """Load the paper's robot (default: the bundled ``robot_description/``).

    Args:
        urdf: URDF file; overrides the ``urdf`` key of the planar configuration.
        planar_config: A planar-configuration YAML file, an equivalent mapping, or a
            :class:`PlanarConfig` (default: ``robot_description/planar_config.yaml``).

    Returns:
        The robot, with its model reduced to the planar configuration.

    Raises:
        RobotDescriptionError: the URDF is missing or malformed, or lacks a required frame.
        PlanarConfigError: the planar configuration is invalid or breaks the frame conventions
            (docs/conventions.md).
    """
    if isinstance(planar_config, PlanarConfig):
        config = planar_config
    elif isinstance(planar_config, Mapping):
        data = dict(planar_config)
        if urdf is not None:
            data.setdefault("urdf", str(urdf))
        config = planar_config_from_mapping(data, base_dir=Path.cwd())
    else:
        config = load_planar_config(planar_config)
    if urdf is not None:
        config = dataclasses.replace(config, urdf=Path(urdf))
    return MobileManipulator(read_urdf(config.urdf, pin.JointModelPlanar()), config)
