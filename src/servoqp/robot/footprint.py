"""A wheeled base's outline in the plane, read from its URDF's collision geometry.

The outline is the convex hull, in the base's frame ``F_M`` (the URDF's root link), of every
``<collision>`` element of the links the base carries rigidly (the root link and the links
fixed to it, as casters and antennas) and of its drive wheels, projected on the ground:
boxes by their corners, cylinders by their end circles, spheres by their equator, meshes by
their vertices (read by coal, Pinocchio's collision library). Links beyond a moving or locked
joint (an arm, a torso, a head) are not the base's: the outline is what meets an obstacle on
the floor as the base moves, as the paper's footprint is (docs/campaigns.md, "How a scene is
drawn").
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.exceptions import RobotDescriptionError

CIRCLE_POINTS = 32
"""Points on a cylinder's end circle, or a sphere's equator (the hull's error is at most
``r (1 - cos(pi / 32))``, 0.5 % of the radius, inside it)."""


def _numbers(element: ET.Element, key: str, default: str, count: int, urdf: Path) -> FloatArray:
    """The attribute ``key`` of ``element``: ``count`` finite numbers, or a clear error."""
    text = element.get(key, default)
    try:
        values = np.array([float(v) for v in text.split()])
    except ValueError:
        values = np.array([])
    if len(values) != count or not np.all(np.isfinite(values)):
        raise RobotDescriptionError(
            f'{urdf}: <{element.tag} {key}="{text}">: {count} finite number(s) expected; '
            "fix the URDF, or declare robot.footprint."
        )
    return values


def _origin(element: ET.Element | None, urdf: Path) -> pin.SE3:
    """An ``<origin xyz rpy>`` as a placement (the identity if absent)."""
    if element is None:
        return pin.SE3.Identity()
    xyz = _numbers(element, "xyz", "0 0 0", 3, urdf)
    rpy = _numbers(element, "rpy", "0 0 0", 3, urdf)
    return pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)


def _circle(radius: float, z: float) -> FloatArray:
    angles = np.linspace(0.0, 2.0 * math.pi, CIRCLE_POINTS, endpoint=False)
    return np.column_stack(
        [radius * np.cos(angles), radius * np.sin(angles), np.full(CIRCLE_POINTS, z)]
    )


def _mesh_file(name: str, search: Sequence[Path], urdf: Path) -> Path:
    """A mesh's file: ``package://pkg/rest`` looked for as ``dir/pkg/rest`` in ``search``."""
    if name.startswith("file://"):
        return Path(name[len("file://") :])
    if not name.startswith("package://"):
        return (urdf.parent / name).resolve()
    rest = name[len("package://") :]
    for directory in search:
        candidate = directory / rest
        if candidate.is_file():
            return candidate
    raise RobotDescriptionError(
        f"{urdf}: the collision mesh {name} is not found under {', '.join(map(str, search))}; "
        "give the directory holding its package in robot.package_dirs, or declare "
        "robot.footprint."
    )


def _points(geometry: ET.Element, search: Sequence[Path], urdf: Path) -> FloatArray:
    """Points whose hull is the shape's (in its own frame)."""
    kind = geometry.tag
    if kind == "box":
        half = _numbers(geometry, "size", "0 0 0", 3, urdf) / 2.0
        signs = np.array([[a, b, c] for a in (-1, 1) for b in (-1, 1) for c in (-1, 1)])
        return np.asarray(signs * half, dtype=np.float64)
    if kind == "cylinder":
        radius = float(_numbers(geometry, "radius", "0", 1, urdf)[0])
        length = float(_numbers(geometry, "length", "0", 1, urdf)[0])
        return np.vstack([_circle(radius, -length / 2.0), _circle(radius, length / 2.0)])
    if kind == "sphere":
        return _circle(float(_numbers(geometry, "radius", "0", 1, urdf)[0]), 0.0)
    if kind == "mesh":
        try:  # Pinocchio's collision library, installed with it (hpp-fcl before pin 3.3)
            import coal
        except ImportError:  # pragma: no cover - an older pin
            import hppfcl as coal

        scale = _numbers(geometry, "scale", "1 1 1", 3, urdf)
        file = _mesh_file(geometry.get("filename", ""), search, urdf)
        try:
            mesh = coal.MeshLoader().load(str(file), scale)
        except (RuntimeError, ValueError) as exc:
            raise RobotDescriptionError(
                f"{urdf}: cannot read the collision mesh {file} ({exc}); declare robot.footprint."
            ) from None
        return np.asarray(mesh.vertices(), dtype=np.float64).reshape(-1, 3)
    raise RobotDescriptionError(f"{urdf}: a collision geometry <{kind}> is not one of box, "
                                "cylinder, sphere, mesh; declare robot.footprint.")  # fmt: skip


def collision_footprint(
    urdf: Path, wheels: Sequence[str] = (), package_dirs: Sequence[Path] = ()
) -> FloatArray | None:
    """The base's outline in ``F_M`` (see the module docstring): corners, counter-clockwise, m.

    Args:
        urdf: The robot's URDF.
        wheels: The drive wheels' joints (their links are the base's too).
        package_dirs: Where ``package://`` meshes are, besides the URDF's own ancestors.

    Returns:
        The corners, or None if the base's links have no ``<collision>`` element.

    Raises:
        RobotDescriptionError: a mesh that cannot be found or read, a geometry of no known
            kind, a URDF that cannot be parsed.
    """
    try:
        root = ET.parse(urdf).getroot()
    except (OSError, ET.ParseError) as exc:
        raise RobotDescriptionError(f"{urdf}: cannot be parsed ({exc}).") from None
    links = {str(link.get("name")): link for link in root.findall("link")}
    children: dict[str, list[tuple[ET.Element, str]]] = {}
    parented = set()
    for element in root.findall("joint"):
        parent, child = element.find("parent"), element.find("child")
        if parent is None or child is None:
            continue
        children.setdefault(str(parent.get("link")), []).append((element, str(child.get("link"))))
        parented.add(str(child.get("link")))
    roots = [name for name in links if name not in parented]
    if len(roots) != 1:
        raise RobotDescriptionError(f"{urdf}: {len(roots)} root links; a tree has one.")
    search = [*package_dirs, *urdf.resolve().parents]
    points: list[FloatArray] = []
    todo: list[tuple[str, pin.SE3]] = [(roots[0], pin.SE3.Identity())]
    while todo:  # the links the base carries, each placed in F_M
        name, placement = todo.pop()
        for collision in links[name].findall("collision"):
            geometry = collision.find("geometry")
            if geometry is None or len(geometry) == 0:
                continue
            local = placement * _origin(collision.find("origin"), urdf)
            shape = _points(geometry[0], search, urdf)
            points.append(shape @ local.rotation.T + local.translation)
        for joint, link in children.get(name, []):
            if joint.get("type") == "fixed" or joint.get("name") in wheels:
                todo.append((link, placement * _origin(joint.find("origin"), urdf)))
    if not points:
        return None
    return outline(np.vstack(points)[:, :2], f"{urdf}: the base's collision geometry")


def outline(points: FloatArray, what: str) -> FloatArray:
    """The convex hull of points ``(x, y)``: its corners, counter-clockwise.

    Raises:
        RobotDescriptionError: if the points are not finite or the hull has no area, naming
            ``what`` they are.
    """
    if points.ndim != 2 or points.shape[1] != 2 or not np.all(np.isfinite(points)):
        raise RobotDescriptionError(f"{what}: corners [x, y] of finite numbers, m.")
    from scipy.spatial import ConvexHull, QhullError  # on use: a third of the CLI's start-up

    try:
        hull = ConvexHull(points)
    except QhullError:
        raise RobotDescriptionError(
            f"{what}: no area seen from above (at least 3 corners not on one line)."
        ) from None
    return np.asarray(points[hull.vertices], dtype=np.float64)
