"""The paper's shape of robot, read off any robot model that has it (section 2, eq. (1)).

The closed-form laws of the paper (method 1, law (15), the variant (16)) need a unicycle base
carrying, ahead of its wheels' axle, a joint ``q1`` whose axis is the upward vertical at ``O0``,
then a joint ``q5`` whose axis is the downward vertical at ``O5``, then a camera whose optical
axis is horizontal, ``y_c`` up (docs/conventions.md). :class:`PaperShape` checks that a
:class:`~servoqp.robot.RobotModel` is such a robot, reads the geometry of eq. (1) off it
(``Dx``, ``d1``, ``d2``, the camera's offset) and gives the laws their terms at a Pinocchio
configuration: the paper's coordinates ``(x, y, theta, q1, q5)``, ``J_arm`` from Pinocchio, and
eq. (1) itself, as a reference. The robot's inputs are ``[v, omega, q1dot, q5dot]``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray, as_vector
from servoqp.exceptions import PlanarConfigError, RobotDescriptionError
from servoqp.robot.kinematics import REDUCED_SIGNS, in_paper_axes
from servoqp.robot.model import RobotModel

PAPER_COORDINATES = ("x", "y", "theta", "q1", "q5")
"""The paper's coordinates of the robot, m, m, rad, rad, rad."""

REDUCED_TWIST_ROWS = (0, 2, 4)
"""Rows ``V_xc, V_zc, Omega_yc`` of a 6-D twist ordered linear-then-angular."""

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
    """Position and velocity limits of ``q1`` and ``q5`` (from the URDF).

    Attributes:
        lower: Lower position limits ``(q1, q5)``, rad.
        upper: Upper position limits ``(q1, q5)``, rad.
        velocity: Velocity limits ``(q1dot, q5dot)``, rad/s.
    """

    lower: FloatArray
    upper: FloatArray
    velocity: FloatArray


@dataclass(frozen=True)
class ShapeFrames:
    """The names a :class:`PaperShape` reads a robot by (its description's: no defaults).

    Attributes:
        q1: Joint 1 (upward vertical axis at ``O0``).
        q5: Joint 5 (downward vertical axis at ``O5``), or ``None``: a pan platform (sec. 4),
            the camera on joint 1.
        elbow: The frame between ``d1`` and ``d2`` (figure 2; a locked joint's frame), or
            ``None`` (``d1`` the whole arm, ``d2 = 0``).
        base: The frame at ``M``, the middle of the drive-wheel axle.
        camera: The camera's optical frame (``z_c`` the optical axis).
        laser: The laser's frame (its scan plane), or ``None``.
        camera_axes: The camera frame's axes, ``paper`` (x left, y up) or ``opencv`` (x right,
            y down).
    """

    q1: str
    q5: str | None
    elbow: str | None
    base: str
    camera: str
    laser: str | None
    camera_axes: str = "paper"

    @classmethod
    def of(
        cls, robot: RobotModel, camera: str | None = None, camera_axes: str | None = None
    ) -> ShapeFrames:
        """The names the robot's description gives, or those found on the robot.

        A description (:attr:`RobotModel.named_frames`) names them. On any other robot: its
        base's frame (the root joint's body), its first joint ``q1``, its second (if any)
        ``q5``, and ``camera`` (a frame of the robot, in ``camera_axes``, default ``opencv``).

        Raises:
            RobotDescriptionError: no camera named, or a robot of more than two joints.
        """
        _check_unicycle(robot)
        named = robot.named_frames
        if "q1" in named and camera in (None, named.get("camera")):
            return cls(
                named["q1"], named.get("q5"), named.get("elbow"), named["base"],
                named["camera"], named.get("laser"), robot.camera_axes,
            )  # fmt: skip
        if camera is None:
            raise RobotDescriptionError(
                f"{robot.source}: the paper's laws servo a camera; this robot names none "
                "(sensors.camera.frame)."
            )
        joints = list(robot.joint_names)
        if not 1 <= len(joints) <= 2:
            raise RobotDescriptionError(
                f"{robot.source}: the paper's laws drive a pan joint q1 and, for law (15) and "
                f"(16), a joint q5 between it and the camera; this robot's joints are "
                f"{', '.join(joints) or 'none'} (lock the others with locked_joints)."
            )
        base = next(
            (f.name for f in robot.model.frames if f.parentJoint == 1 and f.type == pin.BODY),
            robot.model.frames[1].name,
        )
        return cls(
            joints[0], joints[1] if len(joints) == 2 else None, None, base, camera, None,
            camera_axes or "opencv",
        )  # fmt: skip


def _check_unicycle(robot: RobotModel) -> None:
    """Refuse a robot whose base is not a unicycle, naming its base."""
    if robot.base != "unicycle":
        raise RobotDescriptionError(
            f"{robot.source}: the paper's laws need a unicycle base (v, omega); this robot's "
            f"base is {robot.base}."
        )


def _rot2(angle: float) -> FloatArray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s], [s, c]])


class PaperShape:
    """A robot of the paper's shape, and the closed forms of eq. (1) on it.

    The shape: a unicycle base; a joint ``q1`` about the upward vertical at ``O0``, ahead of
    the axle on ``x_M``; optionally a joint ``q5`` about the downward vertical at ``O5`` on the
    arm ``x1``; a camera whose optical axis is horizontal, its ``y`` up in the paper's axes.
    Without ``q5`` it is the pan platform of sec. 4 (method 1's robot). ``q1`` is the paper's
    angle: the joint's own, plus the offset that makes the camera's heading ``theta + q1 - q5 -
    pi/2`` (0 on the paper's robot; ``pi/2`` on a pan head whose zero looks forward).

    Args:
        robot: The robot model.
        frames: The names of its joints and frames (default: :meth:`ShapeFrames.of`).
        where: Where the names came from, for error messages.

    Raises:
        RobotDescriptionError, PlanarConfigError: the robot is not of that shape, naming what
            is missing or what breaks the conventions.

    Attributes:
        robot: The robot model.
        frames: The names it is read by.
        parameters: The geometry of eq. (1).
        nu: Its inputs: 4 (``v, omega, q1dot, q5dot``), or 3 without ``q5``.
        q1_offset: The paper's ``q1`` minus the joint's angle, rad.
    """

    def __init__(
        self, robot: RobotModel, frames: ShapeFrames | None = None, where: str = ""
    ) -> None:
        self.robot = robot
        self.frames = frames if frames is not None else ShapeFrames.of(robot)
        self.where = where or robot.source
        f = self.frames
        model = robot.model
        _check_unicycle(robot)
        names = list(robot.joint_names)
        wanted = [f.q1] if f.q5 is None else [f.q1, f.q5]
        for role, joint in zip(("q1", "q5"), wanted, strict=False):
            if joint not in names:
                raise RobotDescriptionError(
                    f"{robot.source}: the paper's laws need joint {role} ('{joint}') among the "
                    f"robot's joints; they are {', '.join(names) or 'none'}."
                )
        if len(names) != len(wanted):
            raise PlanarConfigError(
                f"{self.where}: the paper's laws drive {' and '.join(('q1', 'q5')[: len(wanted)])}"
                f" only; joints {', '.join(n for n in names if n not in wanted)} are neither "
                "locked nor controlled (lock them with locked_joints)."
            )
        self.nu = robot.nu
        if self.nu != 2 + len(wanted):  # pragma: no cover (a unicycle without wheel inputs)
            raise RobotDescriptionError(f"{robot.source}: the paper's robot takes v, omega, q1.")
        if f.camera_axes not in REDUCED_SIGNS:
            raise RobotDescriptionError(
                f"{robot.source}: camera axes must be paper or opencv, got {f.camera_axes!r}."
            )
        self._q1_id = int(model.getJointId(f.q1))
        self._q5_id = int(model.getJointId(f.q5)) if f.q5 is not None else None
        if self._q5_id is not None and self._q1_id > self._q5_id:
            raise PlanarConfigError(
                f"{self.where}: joint q1 = '{f.q1}' must come before q5 = '{f.q5}' in the "
                "kinematic chain."
            )
        self._camera_id = robot.frame_id(f.camera)
        self._base_id = robot.frame_id(f.base)
        self._laser_id = robot.frame_id(f.laser) if f.laser is not None else self._base_id
        self._elbow_id = robot.frame_id(f.elbow) if f.elbow is not None else None
        self._iq1 = int(model.joints[self._q1_id].idx_q)
        self._iq5 = int(model.joints[self._q5_id].idx_q) if self._q5_id is not None else None
        self.q1_index = self._iq1
        """The index of ``q1`` in the configuration."""
        self.q5_index = self._iq5
        """The index of ``q5`` in the configuration (``None`` on a pan platform)."""
        self._signs = REDUCED_SIGNS[f.camera_axes][:, None]
        self._paper_axes = f.camera_axes == "paper"
        self.q1_offset = self._heading_offset()
        self._check_conventions()
        self.parameters = self._read_parameters()

    # ------------------------------------------------------------------ coordinates
    @property
    def has_q5(self) -> bool:
        """Whether the robot has the joint ``q5`` (law (15) and (16) need it)."""
        return self._iq5 is not None

    def require_q5(self, law: str) -> int:
        """The index of ``q5`` in the configuration, for a law that drives it.

        Raises:
            RobotDescriptionError: on a pan platform, saying which law it takes.
        """
        if self._iq5 is None:
            raise RobotDescriptionError(
                f"{self.robot.source}: {law} drives a joint q5 between q1 and the camera (the "
                f"last row of e_VS, eq. (10)); this robot has q1 ('{self.frames.q1}') only: a "
                "pan platform takes method1."
            )
        return self._iq5

    def configuration(self, state: Any) -> FloatArray:
        """The Pinocchio configuration of the paper's coordinates ``[x, y, theta, q1, q5]``.

        Raises:
            PlanarConfigError: a ``q5 != 0`` on a pan platform.
        """
        x, y, theta, q1, q5 = as_vector(state, 5, "[x, y, theta, q1, q5]").tolist()
        q = self.robot.neutral()
        q[0], q[1], q[2], q[3] = x, y, math.cos(theta), math.sin(theta)
        q[self._iq1] = q1 - self.q1_offset
        if self._iq5 is not None:
            q[self._iq5] = q5
        elif q5 != 0.0:
            raise PlanarConfigError(f"{self.where}: a pan platform has no q5; got q5 = {q5}.")
        return q

    def state(self, q: Any) -> FloatArray:
        """``[x, y, theta, q1, q5]`` of a configuration (``theta`` in ``(-pi, pi]``)."""
        q = self.robot.check_configuration(q)
        q5 = q[self._iq5] if self._iq5 is not None else 0.0
        theta = math.atan2(q[3], q[2])
        return np.array([q[0], q[1], theta, q[self._iq1] + self.q1_offset, q5], dtype=np.float64)

    def q1(self, q: FloatArray) -> float:
        """The paper's joint-1 angle, rad."""
        return float(q[self._iq1]) + self.q1_offset

    def q5(self, q: FloatArray) -> float:
        """Joint 5's angle, rad (0 on a pan platform)."""
        return float(q[self._iq5]) if self._iq5 is not None else 0.0

    def home(self) -> FloatArray:
        """``[0, 0, 0, pi/2, 0]``: base at the origin, arm and camera pointing forward."""
        return self.configuration([0.0, 0.0, 0.0, math.pi / 2, 0.0])

    # ------------------------------------------------------------------ kinematics
    def camera_pose(self, q: Any) -> FloatArray:
        """4x4 ``T_world_camera`` in the paper's axes; ``z_c`` heads ``theta + q1 - q5 - pi/2``."""
        pose = self.robot.frame_pose(q, self.frames.camera)
        return pose if self._paper_axes else in_paper_axes(pose, self.frames.camera_axes)

    def arm_base_position(self, q: Any) -> FloatArray:
        """``O0 = M + Dx x_M``, the foot of the joint-1 axis, in the world plane, m (2,)."""
        self.robot.prepare(q)
        return np.array(self.robot.data.oMi[self._q1_id].translation[:2])

    def laser_pose(self, q: Any) -> FloatArray:
        """Planar world pose ``(x, y, yaw)`` of the laser's frame, m and rad."""
        frame = self.frames.laser if self.frames.laser is not None else self.frames.base
        return np.array(self.robot.planar_pose(q, frame))

    def camera_jacobian(self, q: Any) -> FloatArray:
        """``J_arm``, 3 x nu: ``T_red = [V_xc, V_zc, Omega_yc] = J_arm qdot``, from Pinocchio.

        Rows 0, 2, 4 of the camera frame's LOCAL Jacobian over the inputs (``v, omega, q1dot,
        q5dot``), in the paper's camera axes; equal to eq. (1) (:meth:`paper_jacobian`) under
        docs/conventions.md.
        """
        reduced = self.robot.frame_jacobian_rows(q, self.frames.camera, REDUCED_TWIST_ROWS)
        return reduced if self._paper_axes else np.asarray(self._signs * reduced)

    def pan_jacobian(self, q: Any) -> FloatArray:
        """``J_p1`` (3x3) of the pan platform of sec. 4 (``q5 = 0``), from Pinocchio.

        Raises:
            PlanarConfigError: if ``q5 != 0``.
        """
        return self.camera_jacobian(self._pan_configuration(q))[:, :3]

    # ------------------------------------------------------------------ eq. (1)
    def paper_parameters(self) -> dict[str, Any]:
        """The parameters of eq. (1) as a mapping (:class:`PaperParameters`'s fields)."""
        p = self.parameters
        return {field: getattr(p, field) for field in PaperParameters.__dataclass_fields__}

    def camera_offset_in_f0(self, q: Any) -> FloatArray:
        """``(alpha1, alpha2)``: coordinates of ``O6C`` in ``F0`` (m), functions of ``q1 - q5``."""
        q = self.robot.check_configuration(q)
        angle = self.q1(q) - self.q5(q)
        return np.asarray(_rot2(angle) @ np.asarray(self.parameters.camera_offset))

    def paper_jacobian(self, q: Any) -> FloatArray:
        """``J_arm`` from eq. (1) of the paper, with the ``alpha_i`` of the model's geometry.

        ``[[cos(q1-q5), a4, a5, a6], [sin(q1-q5), a7, a8, a9], [0, 1, 1, -1]]`` (its first three
        columns on a pan platform); a reference for :meth:`camera_jacobian`, which Pinocchio
        computes.
        """
        q = self.robot.check_configuration(q)
        q1, q5 = self.q1(q), self.q5(q)
        a1, a2 = self.camera_offset_in_f0(q)
        Dx = self.parameters.Dx
        L = self.parameters.d1 + self.parameters.d2
        s, c = math.sin(q1 - q5), math.cos(q1 - q5)
        a4 = (Dx + a2) * s + a1 * c + L * math.cos(q5)
        a5 = L * math.cos(q5) + a1 * c + a2 * s
        a6 = -a2 * s - a1 * c
        a7 = -(Dx + a2) * c + a1 * s - L * math.sin(q5)
        a8 = -L * math.sin(q5) + a1 * s - a2 * c
        a9 = a2 * c - a1 * s
        full = np.array([[c, a4, a5, a6], [s, a7, a8, a9], [0.0, 1.0, 1.0, -1.0]])
        return full[:, : self.nu]

    def paper_pan_jacobian(self, q: Any) -> FloatArray:
        """``J_p1`` from eq. (1): the fourth column removed and ``q5 = 0`` in the ``alpha_i``."""
        return self.paper_jacobian(self._pan_configuration(q))[:, :3]

    def _pan_configuration(self, q: Any) -> FloatArray:
        q = self.robot.check_configuration(q)
        if abs(self.q5(q)) > 1e-12:
            raise PlanarConfigError(
                f"The pan-platform variant (sec. 4) locks q5 at 0; got q5 = {self.q5(q)!r} rad."
            )
        checked: FloatArray = q
        return checked

    def joint_limits(self) -> JointLimits:
        """Position and velocity limits of ``q1`` and ``q5`` read from the URDF.

        ``q1``'s in the paper's angle; none for ``q5`` on a pan platform.
        """
        model = self.robot.model
        ids = [self._q1_id] + ([self._q5_id] if self._q5_id is not None else [])
        iq = [model.joints[i].idx_q for i in ids]
        iv = [model.joints[i].idx_v for i in ids]
        offsets = np.array([self.q1_offset, 0.0][: len(ids)])
        return JointLimits(
            lower=np.array(model.lowerPositionLimit[iq]) + offsets,
            upper=np.array(model.upperPositionLimit[iq]) + offsets,
            velocity=np.array(model.velocityLimit[iv]),
        )

    # ------------------------------------------------------------------ reading the robot
    def _heading_offset(self) -> float:
        """The paper's ``q1`` minus the joint's: the camera heads ``q1 - pi/2`` at theta = 0."""
        q = self.robot.neutral()
        q[2], q[3] = 1.0, 0.0
        self.robot.prepare(q)
        z_c = self.robot.data.oMf[self._camera_id].rotation[:, 2]
        offset = math.remainder(math.atan2(z_c[1], z_c[0]) + math.pi / 2, 2 * math.pi)
        quarter = round(offset / (math.pi / 2))
        if abs(offset - quarter * math.pi / 2) < 1e-9:  # a quarter turn, as written
            offset = quarter * math.pi / 2 if quarter else 0.0
        return offset

    def _read_parameters(self) -> PaperParameters:
        # Base at the origin, q1 = q5 = 0 (the paper's): the world frame is F_M and the F0
        # coordinates of a world vector w are Rot(pi/2) w.
        robot = self.robot
        robot.prepare(self.configuration(np.zeros(5)))
        data = robot.data
        o0 = data.oMi[self._q1_id].translation
        o5 = data.oMi[self._q5_id].translation if self._q5_id is not None else o0
        elbow = data.oMf[self._elbow_id].translation if self._elbow_id is not None else o5
        camera = data.oMf[self._camera_id].translation
        laser = data.oMf[self._laser_id].translation
        laser_rotation = data.oMf[self._laser_id].rotation
        base = data.oMf[self._base_id].translation
        offset = _rot2(math.pi / 2) @ (camera - o5)[:2]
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

    def _joint_axis(self, joint_id: int) -> FloatArray:
        """Unit rotation axis of a revolute joint in world coordinates (data at the last q)."""
        model, data = self.robot.model, self.robot.data
        column = pin.getJointJacobian(model, data, joint_id, pin.LOCAL_WORLD_ALIGNED)[
            3:, model.joints[joint_id].idx_v
        ]
        return np.asarray(column / np.linalg.norm(column))

    def _check_conventions(self) -> None:
        """Check the frame conventions (docs/conventions.md) on sample configurations.

        Raises with what was measured and what is expected.
        """
        robot, f = self.robot, self.frames
        locked = ", ".join(f"{name} = {value:g}" for name, value in robot.locked_joints.items())
        locked = f" with locked joints ({locked})" if locked else ""
        rng = np.random.default_rng(0)
        samples = [np.zeros(5), np.array([0.0, 0.0, 0.0, math.pi / 2, 0.0])]
        samples += [
            rng.uniform([-3, -3, -math.pi, -1.0, -1.0], [3, 3, math.pi, 1.0, 1.0])
            for _ in range(3)
        ]
        for state in samples:
            if self._iq5 is None:
                state[4] = 0.0
            at = np.round(state, 3).tolist()
            q = self.configuration(state)
            robot.prepare(q)
            axis1 = self._joint_axis(self._q1_id)
            if np.linalg.norm(axis1 - _Z) > 1e-6:
                raise PlanarConfigError(
                    f"{self.where}:{locked} the joint-1 axis '{f.q1}' is "
                    f"{np.round(axis1, 6).tolist()} in the world frame at q = {at}; it must be "
                    "the upward vertical [0, 0, 1]."
                )
            if self._q5_id is not None:
                axis5 = self._joint_axis(self._q5_id)
                if np.linalg.norm(axis5 + _Z) > 1e-6:
                    raise PlanarConfigError(
                        f"{self.where}:{locked} the joint-5 axis '{f.q5}' is "
                        f"{np.round(axis5, 6).tolist()} in the world frame at q = {at}; it must "
                        "be the downward vertical [0, 0, -1] (docs/conventions.md). Change the "
                        "locked values so that joints 1 and 5 are vertical."
                    )
            pose = in_paper_axes(robot.data.oMf[self._camera_id].homogeneous, f.camera_axes)
            y_c, z_c = pose[:3, 1], pose[:3, 2]
            if np.linalg.norm(y_c - _Z) > 1e-6 or abs(z_c[2]) > 1e-6:
                raise PlanarConfigError(
                    f"{self.where}: the camera frame '{f.camera}' ({f.camera_axes} axes) must "
                    "have its optical axis z_c horizontal and, in the paper's axes, y_c "
                    f"pointing up; got z_c = {np.round(z_c, 6).tolist()}, y_c = "
                    f"{np.round(y_c, 6).tolist()}{locked}."
                )
            heading = math.atan2(z_c[1], z_c[0])
            expected = state[2] + state[3] - state[4] - math.pi / 2
            if abs(math.remainder(heading - expected, 2 * math.pi)) > 1e-6:
                raise RobotDescriptionError(
                    f"{robot.source}: the camera heading is {heading:.6f} rad at q = {at}; the "
                    f"paper's conventions need theta + q1 - q5 - pi/2 = {expected:.6f} rad (z_c "
                    "along x1 when q5 = 0, x1 at q1 - pi/2 from x_M)."
                )
            o0 = robot.data.oMi[self._q1_id].translation
            if self._q5_id is not None:
                o5 = robot.data.oMi[self._q5_id].translation
                arm = o5[:2] - o0[:2]
                phi = state[2] + state[3] - math.pi / 2
                lateral = -math.sin(phi) * arm[0] + math.cos(phi) * arm[1]
                if abs(lateral) > 1e-9 or arm @ np.array([math.cos(phi), math.sin(phi)]) <= 0:
                    raise RobotDescriptionError(
                        f"{robot.source}: the joint-5 axis must lie on x1, ahead of O1 (x1 at "
                        f"angle q1 - pi/2 from x_M); it is {lateral:.6g} m to the side of x1 at "
                        f"q = {at}."
                    )
            o0_base = robot.data.oMf[self._base_id].actInv(o0)
            if abs(o0_base[1]) > 1e-9:
                raise RobotDescriptionError(
                    f"{robot.source}: O0 (joint '{f.q1}') must lie on the x_M axis of "
                    f"'{f.base}'; it is {o0_base[1]:.6g} m to the side."
                )
            if abs(o0_base[0]) < 1e-6:
                raise RobotDescriptionError(
                    f"{robot.source}: O0 (joint '{f.q1}') is at M; the paper's model needs "
                    "Dx != 0 (O0 must be a holonomic point of the base, det(J_VS) = -Dx)."
                )


def laser_references(shape: PaperShape) -> Mapping[str, tuple[float, float]]:
    """The points the paper's laws measure ``d`` from, in ``F_M``: ``M`` and ``O0``."""
    return {"M": (0.0, 0.0), "O0": (shape.parameters.Dx, 0.0)}
