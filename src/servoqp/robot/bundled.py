"""The paper's robot, a robot description bundled with servoqp (``robot_description/``).

It is a URDF read like any other (:class:`~servoqp.robot.RobotModel`, ``base="unicycle"``), and
a YAML file (``planar_config.yaml``) that says how: the joints locked so that the 6-dof arm is
planar, the short names of the two it drives (``q1``, ``q5``), the frames of its sensors, its
footprint and its home posture. :func:`load_robot` reads both; its configuration is
Pinocchio's, ``[x, y, cos theta, sin theta, q1, q5]``, its inputs ``[v, omega, q1dot, q5dot]``.
The closed forms of the paper read its geometry through :class:`~servoqp.robot.PaperShape`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
import pinocchio as pin

from servoqp.exceptions import PlanarConfigError, RobotDescriptionError, did_you_mean
from servoqp.robot.description import (
    PlanarConfig,
    load_planar_config,
    planar_config_from_mapping,
    read_urdf,
)
from servoqp.robot.model import RobotModel
from servoqp.robot.paper_shape import PaperShape, ShapeFrames

HOME_Q1 = math.pi / 2
"""The home posture's ``q1``, rad: the arm and the camera pointing forward."""


def load_robot(
    urdf: str | Path | None = None,
    planar_config: str | Path | Mapping[str, Any] | PlanarConfig | None = None,
) -> RobotModel:
    """Load the paper's robot (default: the bundled ``robot_description/``).

    Args:
        urdf: URDF file; overrides the ``urdf`` key of the planar configuration.
        planar_config: A planar-configuration YAML file, an equivalent mapping, or a
            :class:`PlanarConfig` (default: ``robot_description/planar_config.yaml``).

    Returns:
        The robot: a unicycle base, the arm locked planar, ``q1`` and ``q5`` its joints (by
        those names too), its sensors' frames in :attr:`RobotModel.named_frames`, its
        footprint, and the posture ``home`` (``q1 = 90 deg``) it starts from.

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
    _check_planar(read_urdf(config.urdf, pin.JointModelPlanar()), config)
    robot = RobotModel.from_urdf(
        config.urdf, base="unicycle", locked_joints=dict(config.locked_joints)
    )
    robot.name_joints({"q1": config.q1_joint, "q5": config.q5_joint})
    robot.named_frames = {
        "q1": config.q1_joint, "q5": config.q5_joint, "elbow": config.elbow_joint,
        "base": config.base_frame, "camera": config.camera_frame, "laser": config.laser_frame,
    }  # fmt: skip
    robot.camera_axes = "paper"
    robot.description_file = config.source
    if config.footprint is not None:
        robot.footprint = np.array(config.footprint, dtype=np.float64)
    for role in ("base", "camera", "laser", "elbow"):
        name = robot.named_frames[role]
        if not robot.model.existFrame(name):
            _missing_frame(robot, config, role, name)
    PaperShape(robot, ShapeFrames.of(robot), config.where)  # its conventions, checked
    home = robot.neutral()
    home[robot.configuration_index("q1")] = HOME_Q1
    robot.reference_configurations["home"] = home
    robot.default_posture = "home"
    return robot


def _missing_frame(robot: RobotModel, config: PlanarConfig, role: str, name: str) -> None:
    names = [frame.name for frame in robot.model.frames]
    key = "joints.elbow" if role == "elbow" else f"frames.{role}"
    raise RobotDescriptionError(
        f"{config.urdf}: no frame '{name}' (planar configuration key {key}, {config.where})."
        f"{did_you_mean(name, names)} Frames in the model: {', '.join(names[1:])}."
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
