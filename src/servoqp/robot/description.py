"""Robot-description files: the URDF and the planar-configuration YAML (docs/conventions.md).

The planar configuration (``robot_description/planar_config.yaml``) names the URDF, the locked
joints with their values, the two controlled joints ``q1`` and ``q5`` (and the elbow that splits
``d1`` and ``d2``), and the frames the sensors use. :func:`load_planar_config` reads and checks it;
every error names the file and the key.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pinocchio as pin
import yaml

from servoqp._console import captured
from servoqp.exceptions import (
    PlanarConfigError,
    RobotDescriptionError,
    ServoqpWarning,
    did_you_mean,
)

DESCRIPTION_DIR = (Path(__file__).resolve().parent.parent / "robot_description").resolve()
"""Directory of the bundled robot description (``robot_description/`` of the repository)."""

DEFAULT_PLANAR_CONFIG = DESCRIPTION_DIR / "planar_config.yaml"
"""The bundled planar configuration of the paper's robot."""

_TOP_KEYS = ("urdf", "locked_joints", "joints", "frames", "footprint")
_JOINT_KEYS = ("q1", "q5", "elbow")
_FRAME_KEYS = ("base", "camera", "laser")


@dataclass(frozen=True)
class PlanarConfig:
    """The locked arm configuration and the names servoqp needs from the URDF.

    Attributes:
        urdf: Path of the URDF file.
        locked_joints: Locked joint names and values (rad).
        q1_joint: URDF name of joint 1 (vertical axis at ``O0``).
        q5_joint: URDF name of joint 5 (downward vertical axis at ``O5``).
        elbow_joint: URDF name of the joint between ``d1`` and ``d2`` (figure 2 of the paper).
        base_frame: Frame at ``M``, the middle of the drive-wheel axle.
        camera_frame: Camera optical frame (``z_c`` optical axis, ``y_c`` up).
        laser_frame: Frame of the laser scan plane.
        footprint: The base's outline in ``F_M``, corners ``(x, y)`` in m, for collision checks;
            ``None``: no outline is known.
        source: File the configuration was read from, if any (used in error messages).
    """

    urdf: Path
    locked_joints: Mapping[str, float]
    q1_joint: str = "arm_joint_1"
    q5_joint: str = "arm_joint_5"
    elbow_joint: str = "arm_joint_3"
    base_frame: str = "base_link"
    camera_frame: str = "camera_optical_frame"
    laser_frame: str = "laser_frame"
    footprint: tuple[tuple[float, float], ...] | None = None
    source: Path | None = field(default=None, compare=False)

    @property
    def where(self) -> str:
        """Human-readable origin of this configuration, for error messages."""
        return str(self.source) if self.source is not None else "the planar configuration"


def _check_keys(section: Mapping[str, Any], allowed: tuple[str, ...], where: str) -> None:
    for key in section:
        if key not in allowed:
            raise PlanarConfigError(
                f"{where}: unknown key '{key}'.{did_you_mean(str(key), allowed)} "
                f"Allowed keys: {', '.join(allowed)}."
            )


def _mapping(value: Any, where: str) -> Mapping[str, Any]:
    if not isinstance(value, Mapping):
        raise PlanarConfigError(f"{where} must be a mapping, got {type(value).__name__}.")
    return value


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str) or not value:
        raise PlanarConfigError(f"{where} must be a non-empty name, got {value!r}.")
    return value


def planar_config_from_mapping(
    data: Mapping[str, Any], *, base_dir: Path, source: Path | None = None
) -> PlanarConfig:
    """Build a :class:`PlanarConfig` from a parsed YAML mapping.

    Args:
        data: The mapping (keys ``urdf``, ``locked_joints``, ``joints``, ``frames``).
        base_dir: Directory a relative ``urdf`` path is resolved against.
        source: File the mapping was read from, for error messages.

    Raises:
        PlanarConfigError: on an unknown key, a missing key or a value of the wrong type.
    """
    where = str(source) if source is not None else "planar configuration"
    data = _mapping(data, where)
    _check_keys(data, _TOP_KEYS, where)
    if "urdf" not in data:
        raise PlanarConfigError(f"{where}: missing key 'urdf' (path of the URDF file).")
    if "locked_joints" not in data:
        raise PlanarConfigError(
            f"{where}: missing key 'locked_joints' (joint name -> locked value in rad)."
        )
    urdf = Path(_name(data["urdf"], f"{where}: urdf"))
    if not urdf.is_absolute():
        urdf = base_dir / urdf

    locked: dict[str, float] = {}
    for joint, value in _mapping(data["locked_joints"], f"{where}: locked_joints").items():
        key = f"{where}: locked_joints.{joint}"
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise PlanarConfigError(f"{key} must be a joint angle in rad, got {value!r}.")
        if not math.isfinite(float(value)):
            raise PlanarConfigError(f"{key} must be a finite joint angle in rad, got {value!r}.")
        locked[str(joint)] = float(value)

    joints = _mapping(data.get("joints", {}), f"{where}: joints")
    _check_keys(joints, _JOINT_KEYS, f"{where}: joints")
    frames = _mapping(data.get("frames", {}), f"{where}: frames")
    _check_keys(frames, _FRAME_KEYS, f"{where}: frames")
    names: dict[str, str] = {}
    for key, attr in (("q1", "q1_joint"), ("q5", "q5_joint"), ("elbow", "elbow_joint")):
        if key in joints:
            names[attr] = _name(joints[key], f"{where}: joints.{key}")
    for key in _FRAME_KEYS:
        if key in frames:
            names[f"{key}_frame"] = _name(frames[key], f"{where}: frames.{key}")
    footprint = None
    if data.get("footprint") is not None:
        corners = data["footprint"]
        valid = isinstance(corners, list) and len(corners) >= 3
        valid = valid and all(
            isinstance(c, list)
            and len(c) == 2
            and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in c)
            for c in corners
        )
        if not valid:
            raise PlanarConfigError(
                f"{where}: footprint must be a list of at least 3 corners [x, y] in m (in the "
                f"base frame, in order), got {corners!r}."
            )
        footprint = tuple((float(x), float(y)) for x, y in corners)
    return PlanarConfig(
        urdf=urdf, locked_joints=locked, footprint=footprint, source=source, **names
    )


def load_planar_config(path: str | Path | None = None) -> PlanarConfig:
    """Read a planar-configuration YAML file (default: the bundled one).

    Raises:
        PlanarConfigError: if the file is missing, is not valid YAML, or its content is invalid.
    """
    file = Path(path) if path is not None else DEFAULT_PLANAR_CONFIG
    if not file.is_file():
        raise PlanarConfigError(
            f"Planar configuration file not found: {file}. Pass the path of a YAML file with "
            f"keys {', '.join(_TOP_KEYS)} (see {DEFAULT_PLANAR_CONFIG})."
        )
    try:
        data = yaml.safe_load(file.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise PlanarConfigError(f"{file}: not valid YAML: {exc}") from exc
    return planar_config_from_mapping(data or {}, base_dir=file.parent, source=file)


def check_urdf_file(path: Path) -> None:
    """Check that ``path`` is a readable, well-formed URDF before Pinocchio parses it.

    Raises:
        RobotDescriptionError: naming the file, and the line and column of an XML error.
    """
    if not path.is_file():
        raise RobotDescriptionError(f"URDF file not found: {path}.")
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as exc:
        line, column = exc.position
        raise RobotDescriptionError(
            f"{path}: malformed URDF (XML error at line {line}, column {column}): {exc}."
        ) from exc
    if root.tag != "robot":
        raise RobotDescriptionError(
            f"{path}: the root element is <{root.tag}>; a URDF's root element is <robot>."
        )
    if root.find("link") is None:
        raise RobotDescriptionError(f"{path}: the URDF has no <link> element.")
    _check_urdf_tree(root, path)


def _urdfdom_errors(lines: list[str]) -> str:
    """What urdfdom said, without its source locations: ``Joint [j1] ...; joint xml ...``."""
    said = [
        line.split(":", 1)[1].strip() for line in lines if line.startswith(("Error:", "Warning:"))
    ]
    return "; ".join(said)


def read_urdf(path: Path, root_joint: Any = None) -> pin.Model:
    """The Pinocchio model of a URDF, checked first (:func:`check_urdf_file`).

    Args:
        path: The URDF file.
        root_joint: A Pinocchio joint model for the root (a free flyer, a planar joint), or
            ``None``: the URDF's own root, fixed.

    Raises:
        RobotDescriptionError: naming the file and what urdfdom found wrong (the joint), where
            urdfdom would have printed its own lines to the console.
    """
    check_urdf_file(path)  # a tree of links, usable axes: what urdfdom lets through
    with captured(2) as printed:  # urdfdom prints its errors there
        try:
            if root_joint is None:
                model = pin.buildModelFromUrdf(str(path))
            else:
                model = pin.buildModelFromUrdf(str(path), root_joint)
            error = None
        except (RuntimeError, ValueError) as exc:
            error = exc
    said = _urdfdom_errors(printed) or " ".join(" ".join(printed).split())
    if error is not None:
        reason = said or str(error).strip()
        raise RobotDescriptionError(f"{path}: not a URDF Pinocchio can read: {reason}.")
    if said:
        warnings.warn(f"{path}: urdfdom: {said}", ServoqpWarning, stacklevel=2)
    return model


def missing_meshes(urdf: Path, package_dirs: Sequence[Path] = ()) -> list[str]:
    """The meshes a URDF names (visual and collision) that are not on disk.

    Found as Pinocchio looks for them: ``package://NAME/rest`` as ``DIR/NAME/rest`` for each
    of ``package_dirs`` and the URDF's ancestors; ``file://`` and absolute paths as they are; a
    relative path beside the URDF.
    """
    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError):
        return []
    dirs = [*package_dirs, *urdf.resolve().parents]
    missing = []
    for mesh in root.iter("mesh"):
        name = mesh.get("filename", "")
        if name.startswith("package://"):
            rest = name[len("package://") :]
            found = any((d / rest).is_file() for d in dirs)
        elif name.startswith("file://"):
            found = Path(name[len("file://") :]).is_file()
        else:
            found = (urdf.parent / name).is_file()
        if name and not found and name not in missing:
            missing.append(name)
    return missing


def _check_urdf_tree(root: ET.Element, path: Path) -> None:
    """The URDF's joints form a tree of its links, each joint with a usable axis.

    urdfdom accepts a link with two parents (Pinocchio then drops one joint without a word) and
    a joint whose axis is ``0 0 0``; both are refused here, naming the joints.

    Raises:
        RobotDescriptionError: the first joint at fault, and why.
    """
    links = {link.get("name") for link in root.findall("link")}
    parent_of: dict[str, str] = {}
    for joint in root.findall("joint"):
        name = joint.get("name") or "(unnamed)"
        ends = {}
        for end in ("parent", "child"):
            element = joint.find(end)
            link = element.get("link") if element is not None else None
            if not link:
                raise RobotDescriptionError(f"{path}: joint '{name}' has no <{end} link=...>.")
            if link not in links:
                raise RobotDescriptionError(
                    f"{path}: joint '{name}': its {end} link '{link}' is not a <link> of the URDF."
                )
            ends[end] = link
        child = ends["child"]
        if child in parent_of:
            raise RobotDescriptionError(
                f"{path}: link '{child}' has two parents, by joints '{parent_of[child]}' and "
                f"'{name}'; a URDF is a tree (each link the child of at most one joint)."
            )
        parent_of[child] = name
        kind = joint.get("type", "")
        axis = joint.find("axis")
        if kind in ("revolute", "continuous", "prismatic") and axis is not None:
            text = axis.get("xyz", "1 0 0")
            try:
                xyz = [float(v) for v in text.split()]
            except ValueError:
                xyz = []
            if len(xyz) != 3 or not all(math.isfinite(v) for v in xyz):
                raise RobotDescriptionError(
                    f"{path}: joint '{name}': axis xyz=\"{text}\" is not three finite numbers."
                )
            if math.hypot(*xyz) < 1e-12:
                raise RobotDescriptionError(
                    f"{path}: joint '{name}' ({kind}): its axis is xyz=\"{text}\", of zero "
                    "length; give the direction it turns about or slides along."
                )
