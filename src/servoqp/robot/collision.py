"""A robot's collision geometry and the distances of its links: to obstacles and to each other.

The geometry is the URDF's ``<collision>`` elements, read by Pinocchio onto the robot's own model
(its locked joints and added frames included) as a ``GeometryModel``; each mesh is replaced by its
convex hull (coal's), which contains it: a distance to the hull is never more than the distance to
the mesh, and between convex shapes the closest points move smoothly with the configuration, so
the distance has the derivative below. Boxes, cylinders, spheres and capsules stay as they are.

Pairs are of two kinds:

- **link-obstacle**: every object of the robot against every solid of the scene (its plane
  obstacles as cylinders and prisms of their heights, :func:`solid_obstacles`; its boxes,
  spheres and cylinders, :func:`box`, :func:`sphere`, :func:`cylinder`);
- **self-collision**: the pairs of the SRDF's ``disable_collisions`` taken away from all pairs
  when the robot has an SRDF, else every pair of objects on joints that are neither the same
  nor parent and child (adjacent links touch by design), less those nearer than
  :data:`TOUCHING` at the neutral configuration (what an SRDF would disable).

For a pair at distance ``d > 0`` with closest points ``p1`` (on the first object) and ``p2``,
``n = (p1 - p2) / d`` and, each point moving with its body,

    d_dot = n^T (J_1(p1) - J_2(p2)) qdot

(``J_k(p)``: the world velocity of the point ``p`` fixed to body ``k``, over the robot's inputs;
zero for an obstacle). This is the distance's derivative where the closest points are unique.

**Faces and edges.** Where a face or an edge of one shape lies flat on the other (a finger's
side on a table), every point of the contact is a closest point, and one point's rate is not
the distance's: turning the face brings another of its points nearer first, at a rate the row
of the first does not see. The distance's rate is then the least of ``n^T (v_1(p) - v_2(p'))``
over the contact, an affine function of ``p`` (rigid bodies), so its least is at a corner of the
contact, inside the first shape's face: each corner of the first shape (a polytope's vertices, a
box's corners, the rims of a cylinder, :data:`RIM_POINTS` on each, a capsule's end spheres'
points nearest the plane) within
:data:`CORNER_MARGIN` of the separating plane beyond the closest point gets a row of its own,
its height over the plane as its distance (at most :data:`CORNER_ROWS`, the lowest; for the
pairs nearer than the reach). A damper on these keeps the pair apart where a
damper on the closest points alone lets it in (measured: a panda finger 9 mm past ``d_s``).

Only the pairs whose bounding boxes (in the world's axes) and spheres both come within a reach
are computed (a broad phase: one vector operation over all pairs; each gap is no more than the
distance of the shapes inside). docs/qp.md, "Collision avoidance",
states the constraint built on these and its measured cost.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any, NamedTuple

import numpy as np
import pinocchio as pin

from servoqp._validation import FloatArray
from servoqp.exceptions import RobotDescriptionError, ServoqpWarning
from servoqp.robot import _kernels

if TYPE_CHECKING:
    from servoqp.robot.model import RobotModel

try:
    import coal
except ImportError:  # pragma: no cover - Pinocchio before 3.4 ships hpp-fcl under its old name
    import hppfcl as coal


GJK_TOLERANCE = 1e-10
"""coal's GJK stops within this of the distance, m (its default, 1e-6, is a micrometre: the
distance's finite differences over a micro-step would be noise)."""


MESH_BYTES = 50_000_000
"""The largest mesh file an obstacle may be read from, bytes (checked before it is read)."""

MESH_VERTICES = 200_000
"""The most vertices an obstacle's mesh may have (its convex hull is built from them)."""

CONVEX_ENOUGH = 0.9
"""A mesh whose volume is less than this share of its convex hull's is said not convex."""


class Solid(NamedTuple):
    """An obstacle as a 3-D solid.

    Attributes:
        name: A label (``obstacle 3``).
        shape: Its coal shape, in its own frame.
        placement: Its frame in the world.
        mesh_file: The mesh it was read from, if any (its shape is the mesh's convex hull).
        scale: The mesh's scale along its axes.
    """

    name: str
    shape: Any
    placement: pin.SE3
    mesh_file: str | None = None
    scale: tuple[float, float, float] = (1.0, 1.0, 1.0)


def box(name: str, center: Sequence[float], size: Sequence[float], yaw: float = 0.0) -> Solid:
    """A box of sides ``size`` (m) about ``center``, turned by ``yaw`` (rad) about the vertical."""
    c, s = math.cos(yaw), math.sin(yaw)
    rotation = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    shape = coal.Box(*(float(v) for v in size))
    return Solid(name, shape, pin.SE3(rotation, np.asarray(center, dtype=np.float64)))


def sphere(name: str, center: Sequence[float], radius: float) -> Solid:
    """A ball of ``radius`` about ``center``, m."""
    placement = pin.SE3(np.eye(3), np.asarray(center, dtype=np.float64))
    return Solid(name, coal.Sphere(float(radius)), placement)


def cylinder(
    name: str, center: Sequence[float], radius: float, bottom: float, height: float
) -> Solid:
    """A vertical cylinder on ``center`` ``(x, y)`` from ``bottom`` up ``height``, m."""
    x, y = (float(v) for v in center)
    placement = pin.SE3(np.eye(3), np.array([x, y, bottom + 0.5 * height]))
    return Solid(name, coal.Cylinder(float(radius), float(height)), placement)


def mesh(
    name: str,
    path: Path,
    placement: pin.SE3,
    scale: Sequence[float] = (1.0, 1.0, 1.0),
) -> Solid:
    """An obstacle read from a mesh file (STL, OBJ, DAE: what coal's loader reads).

    Its shape is the mesh's convex hull (qhull's), what the links and the laser then meet: a
    mesh much less than its hull (:data:`CONVEX_ENOUGH`) is given as its convex parts, each a
    mesh of its own, for a closer fit (a warning says so).

    Raises:
        ValueError: the file is missing, larger than :data:`MESH_BYTES`, unreadable, empty,
            flat, or has more than :data:`MESH_VERTICES` vertices (the message says which).
    """
    if not path.is_file():
        raise ValueError(f"{path}: no such file")
    size = path.stat().st_size
    if size > MESH_BYTES:
        raise ValueError(f"{path}: {size:,} bytes; a mesh obstacle is at most {MESH_BYTES:,}")
    factors = np.array([float(v) for v in scale], dtype=np.float64)
    try:
        model = coal.MeshLoader().load(str(path), factors)
    except ValueError as exc:
        reason = str(exc).strip().splitlines()
        said = next((line for line in reversed(reason) if not line.startswith("Hint")), "")
        raise ValueError(f"{path}: not a mesh coal can read ({said.strip()})") from None
    if model.num_vertices == 0 or model.num_tris == 0:
        raise ValueError(f"{path}: no triangle in the mesh")
    if model.num_vertices > MESH_VERTICES:
        raise ValueError(
            f"{path}: {model.num_vertices:,} vertices; a mesh obstacle has at most "
            f"{MESH_VERTICES:,} (simplify it, or give its convex parts)"
        )
    points = np.asarray(model.vertices(), dtype=np.float64).reshape(-1, 3)
    extent = points.max(axis=0) - points.min(axis=0)
    if np.sort(extent)[0] <= 1e-9 * max(float(extent.max()), 1e-300):
        raise ValueError(f"{path}: the mesh is flat (no volume to keep the links from)")
    model.buildConvexHull(True, "Qt")
    hull = model.convex
    if hull is None:  # pragma: no cover - qhull failed on a mesh with volume
        raise ValueError(f"{path}: qhull cannot build the mesh's convex hull")
    volume, whole = abs(float(model.computeVolume())), float(hull.computeVolume())
    if volume < CONVEX_ENOUGH * whole:
        warnings.warn(
            f"{path}: the mesh is not convex (its volume is {100 * volume / whole:.0f} % of its "
            "convex hull's, or it is open): the links and the laser meet its convex hull; give "
            "its convex parts as meshes of their own for a closer fit",
            ServoqpWarning,
            stacklevel=2,
        )
    return Solid(name, hull, placement, str(path), (factors[0], factors[1], factors[2]))


def convex_slice(solid: Solid, z: float) -> FloatArray | None:
    """The section of a convex solid by the plane at height ``z``: its corners, or ``None``.

    In the world's plane, counter-clockwise (m); ``None`` where the plane misses it or meets
    it in a point or a segment. The section of a polytope is the hull of where its
    vertices' segments cross the plane.
    """
    from scipy.spatial import ConvexHull, QhullError

    corners, _ = _corners(solid.shape)
    placement = solid.placement
    world = corners @ placement.rotation.T + placement.translation
    heights = world[:, 2] - z
    below, above = world[heights <= 0.0], world[heights >= 0.0]
    if not len(below) or not len(above):
        return None
    hb, ha = heights[heights <= 0.0], heights[heights >= 0.0]
    gap = ha[None, :] - hb[:, None]  # >= 0; 0 where both lie on the plane
    share = np.divide(-hb[:, None], gap, out=np.zeros_like(gap), where=gap > 0.0)
    cut = below[:, None, :2] + share[:, :, None] * (above[None, :, :2] - below[:, None, :2])
    flat = cut.reshape(-1, 2)
    try:
        hull = ConvexHull(flat)
    except QhullError:  # a point or a segment: nothing the laser meets
        return None
    if hull.volume <= 1e-12:
        return None
    ring: FloatArray = flat[hull.vertices]  # counter-clockwise (qhull's order in 2-D)
    return ring


def convex_band(solid: Solid, low: float, high: float) -> FloatArray | None:
    """A convex solid's part between heights ``low`` and ``high``, seen from above.

    Its corners in the world's plane, counter-clockwise (m), or ``None`` where it has no part
    there of any area: the hull of its sections at the band's ends and of its corners within
    the band.
    """
    from scipy.spatial import ConvexHull, QhullError

    corners, _ = _corners(solid.shape)
    placement = solid.placement
    world = corners @ placement.rotation.T + placement.translation
    inside = world[(world[:, 2] >= low) & (world[:, 2] <= high), :2]
    ends = [cut for z in (low, high) if (cut := convex_slice(solid, z)) is not None]
    flat = np.vstack([inside, *ends]) if len(inside) or ends else np.zeros((0, 2))
    if len(flat) < 3:
        return None
    try:
        hull = ConvexHull(flat)
    except QhullError:
        return None
    if hull.volume <= 1e-12:
        return None
    ring: FloatArray = flat[hull.vertices]
    return ring


def shape_of(solid: Solid) -> tuple[str, tuple[float, ...]]:
    """A solid's kind and sizes, m.

    ``box`` (its sides), ``sphere`` (its radius), ``cylinder`` (radius and height, along its z),
    or ``other`` (none).
    """
    shape = solid.shape
    if isinstance(shape, coal.Box):
        x, y, z = (2.0 * float(v) for v in shape.halfSide)
        return "box", (x, y, z)
    if isinstance(shape, coal.Sphere):
        return "sphere", (float(shape.radius),)
    if isinstance(shape, coal.Cylinder):
        return "cylinder", (float(shape.radius), 2.0 * float(shape.halfLength))
    return "other", ()


def surface_points(solid: Solid) -> FloatArray:
    """Points of a solid's surface whose convex hull is the solid (world, m; for drawing).

    A box's corners, a cylinder's rims (:data:`RIM_POINTS` each), a polytope's vertices, a
    sphere's points on seven circles of latitude.
    """
    corners, _ = _corners(solid.shape)
    kind, sizes = shape_of(solid)
    if kind == "sphere":
        angles = np.linspace(0.0, 2.0 * math.pi, RIM_POINTS, endpoint=False)
        rings = [np.column_stack((math.cos(a) * np.cos(angles), math.cos(a) * np.sin(angles),
                                  np.full(RIM_POINTS, math.sin(a))))
                 for a in np.linspace(-math.pi / 2, math.pi / 2, 7)]  # fmt: skip
        corners = sizes[0] * np.vstack(rings)
    placement = solid.placement
    world: FloatArray = corners @ placement.rotation.T + placement.translation
    return world


def solid_obstacles(
    obstacles: Sequence[Any], heights: Sequence[float], names: Sequence[str] | None = None
) -> list[Solid]:
    """The scene's plane obstacles as solids: a circle a cylinder, a polygon a prism.

    Each from the floor up its height.

    Args:
        obstacles: :class:`~servoqp.sensors.laser.Circle` and
            :class:`~servoqp.sensors.laser.ConvexPolygon` obstacles.
        heights: Each one's height, m.
        names: Each one's name (default: ``obstacle <index>``).
    """
    solids = []
    labels = names if names is not None else [f"obstacle {k}" for k in range(len(obstacles))]
    for obstacle, height, name in zip(obstacles, heights, labels, strict=True):
        if hasattr(obstacle, "radius"):
            solids.append(cylinder(name, obstacle.center, obstacle.radius, 0.0, height))
            continue
        corners = np.asarray(obstacle.vertices, dtype=np.float64)
        points = coal.StdVec_Vec3s()
        for z in (0.0, float(height)):
            for x, y in corners.tolist():
                points.append(np.array([x, y, z]))
        shape = coal.Convex.convexHull(points, False, None)
        solids.append(Solid(name, shape, pin.SE3.Identity()))
    return solids


class Proximities(NamedTuple):
    """The pairs within reach at one configuration: their rows ``d_dot = J qdot``.

    Each pair within reach has its own row (``witness``: its closest points, its distance) and,
    where its first object is a polytope, a row for each corner of that object near the
    separating plane (module docstring, "Faces and edges").

    Attributes:
        pairs: Each row's pair, its index in :attr:`CollisionGeometry.pairs` (r,).
        witness: Whether a row is its pair's own (r,): ``distances[witness]`` are the pairs'
            distances.
        distances: Each row's distance, m (r,): the pair's (0 where the shapes overlap), or
            the corner's height over the separating plane.
        jacobians: ``d_dot = jacobians @ qdot`` (r x nu); zeros where the shapes overlap (no
            normal).
        normals: ``n = (p1 - p2) / d`` in the world (r x 3).
        points: Each row's two points ``p1`` and ``p2`` in the world (r x 2 x 3).
    """

    pairs: np.ndarray
    witness: np.ndarray
    distances: FloatArray
    jacobians: FloatArray
    normals: FloatArray
    points: FloatArray

    def closest(self) -> tuple[int, float]:
        """The nearest pair's index and distance (``(-1, inf)`` where there is none)."""
        own = np.flatnonzero(self.witness)
        if not len(own):
            return -1, math.inf
        row = int(own[np.argmin(self.distances[own])])
        return int(self.pairs[row]), float(self.distances[row])


TOUCHING = 0.01
"""Without an SRDF, two links nearer than this at the neutral configuration, m, are taken to
touch by design: their pair is not kept apart."""

CORNER_MARGIN = 5e-3
"""A polytope's corner gets a row of its own while it is within this of the separating plane
beyond the closest point, m (a face or an edge lying flat on the other shape: module
docstring)."""

CORNER_ROWS = 8
"""At most this many corners of a pair get rows, the lowest over the plane (a box's face has
four; a tessellated curve may put dozens within the margin)."""

RIM_POINTS = 16
"""Points on each rim of a cylinder, as its corners."""


def _corners(shape: Any) -> tuple[FloatArray, float]:
    """A shape's corners in its own frame, and their radius.

    A polytope's vertices, a box's corners, a cylinder's rims; a capsule's two end centres with
    its radius (the point of an end sphere nearest a plane is its centre less the radius along
    the plane's normal); none for a sphere or an ellipsoid (their closest points are unique).
    """
    if isinstance(shape, coal.ConvexBase):
        return np.asarray(shape.points(), dtype=np.float64).reshape(-1, 3), 0.0
    if isinstance(shape, coal.Box):
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], float)
        corners: FloatArray = signs * np.asarray(shape.halfSide, dtype=np.float64)
        return corners, 0.0
    if isinstance(shape, coal.Cylinder):
        angles = np.linspace(0.0, 2.0 * math.pi, RIM_POINTS, endpoint=False)
        ring = np.column_stack([shape.radius * np.cos(angles), shape.radius * np.sin(angles)])
        rims = [np.column_stack([ring, np.full(RIM_POINTS, z)])
                for z in (-shape.halfLength, shape.halfLength)]  # fmt: skip
        return np.vstack(rims), 0.0
    if isinstance(shape, coal.Capsule):
        ends = np.array([[0.0, 0.0, -shape.halfLength], [0.0, 0.0, shape.halfLength]])
        return ends, float(shape.radius)
    return np.zeros((0, 3)), 0.0


class CollisionGeometry:
    """A robot's collision objects and the pairs whose distances are kept (module docstring).

    Build one with :meth:`from_robot`; add a scene's obstacles with :meth:`with_obstacles`.

    Args:
        robot: The robot.
        model: Its ``GeometryModel`` (the robot's objects, then any obstacles on the world).
        robot_objects: How many of the model's objects are the robot's (the first ones).
        self_pairs: The self-collision pairs, as object indices.
    """

    def __init__(
        self,
        robot: RobotModel,
        model: pin.GeometryModel,
        robot_objects: int,
        self_pairs: Sequence[tuple[int, int]],
    ) -> None:
        self.robot = robot
        self.model = model
        self.robot_objects = robot_objects
        self.self_pairs = list(self_pairs)
        obstacles = range(robot_objects, len(model.geometryObjects))
        self.pairs: list[tuple[int, int]] = [
            *self.self_pairs,
            *((i, j) for j in obstacles for i in range(robot_objects)),
        ]
        """Every pair kept: the self-collision pairs, then each object against each obstacle."""
        model.removeAllCollisionPairs()
        for i, j in self.pairs:
            model.addCollisionPair(pin.CollisionPair(i, j))
        self.data = pin.GeometryData(model)
        for request in self.data.distanceRequests:
            request.gjk_tolerance = GJK_TOLERANCE
        self._first = np.array([i for i, _ in self.pairs], dtype=int)
        self._second = np.array([j for _, j in self.pairs], dtype=int)
        centres, halves = [], []
        for item in model.geometryObjects:
            shape = item.geometry
            shape.computeLocalAABB()
            low = np.array(shape.aabb_local.min_, dtype=np.float64)
            high = np.array(shape.aabb_local.max_, dtype=np.float64)
            centres.append(0.5 * (low + high))
            halves.append(0.5 * (high - low))
        self._centres = np.array(centres).reshape(-1, 3)
        self._halves = np.array(halves).reshape(-1, 3)
        """Each object's bounding box in its frame: its centre and half sides."""
        self._radii = np.linalg.norm(self._halves, axis=1)
        """The radius of the sphere about each box."""
        self._joints = [int(item.parentJoint) for item in model.geometryObjects]
        corners = [_corners(item.geometry) for item in model.geometryObjects]
        most = max((len(points) for points, _ in corners), default=0)
        table = np.zeros((len(corners), most, 3))
        for index, (points, _) in enumerate(corners):
            table[index, : len(points)] = points
        self._corner_table = (
            table,
            np.array([len(points) for points, _ in corners], dtype=int),
            np.array([radius for _, radius in corners]),
        )
        """Each object's corners in its frame (padded to the most), their count and radius."""
        joints = np.array(self._joints, dtype=int)
        self._pair_joints = (joints[self._first], joints[self._second])
        self._moving = np.array([k for k, joint in enumerate(self._joints) if joint != 0], int)
        """The objects that move with the robot (the others stand on the world: obstacles)."""
        count = len(self._joints)
        self._rotations = np.zeros((count, 3, 3))
        self._origins = np.zeros((count, 3))
        for k, item in enumerate(model.geometryObjects):  # the still ones' placements, once
            self._rotations[k] = item.placement.rotation
            self._origins[k] = item.placement.translation
        """Each object's placement in the world (the moving ones' refreshed at each call)."""
        self._scratch = (
            np.zeros((count, 3)),
            np.zeros((count, 3)),
            np.zeros(len(self.pairs), int),
        )
        """The broad phase's world boxes and kept pairs (:func:`_kernels.near_pairs`)."""

    @property
    def names(self) -> list[str]:
        """Every object's name (the robot's, then the obstacles')."""
        return [item.name for item in self.model.geometryObjects]

    def pair_names(self, index: int) -> tuple[str, str]:
        """The names of pair ``index``'s two objects."""
        i, j = self.pairs[index]
        objects = self.model.geometryObjects
        return objects[i].name, objects[j].name

    @classmethod
    def from_robot(cls, robot: RobotModel, package_dirs: Sequence[Path] = ()) -> CollisionGeometry:
        """The robot's collision geometry, from its URDF (its meshes as convex hulls).

        Raises:
            RobotDescriptionError: the robot has no URDF, its URDF has no ``<collision>``
                element, or a mesh cannot be found or read (say which; the robot then runs
                without link constraints: :func:`describe`).
        """
        urdf = getattr(robot, "urdf_path", None)
        if urdf is None:
            raise RobotDescriptionError(f"{robot.source}: no URDF, so no collision geometry.")
        urdf = Path(urdf)
        if next(ET.parse(urdf).getroot().iter("collision"), None) is None:
            raise RobotDescriptionError(f"{urdf}: no <collision> element in the URDF.")
        search = [str(p) for p in (*package_dirs, *urdf.resolve().parents)]
        try:
            with warnings.catch_warnings():  # (Pinocchio's notes on the URDF's other elements)
                warnings.simplefilter("ignore", UserWarning)
                model = pin.buildGeomFromUrdf(
                    robot.model, str(urdf), pin.GeometryType.COLLISION, package_dirs=search
                )
        except (RuntimeError, ValueError) as exc:
            raise RobotDescriptionError(
                f"{urdf}: its collision geometry cannot be read: {str(exc).strip()}"
            ) from None
        for item in model.geometryObjects:
            shape = item.geometry
            if isinstance(shape, coal.BVHModelBase):  # a mesh: its convex hull (qhull's)
                shape.buildConvexHull(True, "Qt")  # (True: the mesh was convex already)
                if shape.convex is None:  # pragma: no cover - qhull failed
                    raise RobotDescriptionError(
                        f"{urdf}: the convex hull of {item.name}'s mesh cannot be built."
                    )
                item.geometry = shape.convex
        srdf = getattr(robot, "srdf_path", None)
        return cls(robot, model, len(model.geometryObjects), _self_pairs(robot, model, srdf))

    def with_obstacles(
        self, solids: Sequence[Solid], *, self_collision: bool = True
    ) -> CollisionGeometry:
        """This robot's geometry beside ``solids``: each object against each solid.

        ``self_collision``: keep the self-collision pairs too (else the obstacles' only).
        """
        model = pin.GeometryModel()
        for item in list(self.model.geometryObjects)[: self.robot_objects]:
            model.addGeometryObject(item)
        for solid in solids:
            model.addGeometryObject(
                pin.GeometryObject(solid.name, 0, 0, solid.placement, solid.shape)
            )
        pairs = self.self_pairs if self_collision else []
        return CollisionGeometry(self.robot, model, self.robot_objects, pairs)

    def proximities(self, q: Any, reach: float) -> Proximities:
        """The pairs whose bounding boxes come within ``reach`` of each other, at ``q``.

        Each one's distance, closest points, normal and ``d_dot`` row, and its corners' rows
        (module docstring).
        """
        robot = self.robot
        checked, rotations, origins, near = self._broad_phase(q, reach)
        if not len(near):  # (most steps, away from everything: nothing more to compute)
            empty = np.zeros(0)
            return Proximities(near, np.zeros(0, dtype=bool), empty, np.zeros((0, robot.nu)),
                               np.zeros((0, 3)), np.zeros((0, 2, 3)))  # fmt: skip
        distances = np.zeros(len(near))
        points = np.zeros((len(near), 2, 3))
        for row, pair in enumerate(near.tolist()):  # each pair's closest points (coal's)
            result = pin.computeDistance(self.model, self.data, pair)
            distances[row] = result.min_distance
            points[row] = result.getNearestPoint1(), result.getNearestPoint2()
        distances = np.maximum(distances, 0.0)  # overlapping: 0, and no normal
        apart = distances > 0.0
        normals = np.zeros((len(near), 3))
        normals[apart] = (points[apart, 0] - points[apart, 1]) / distances[apart, None]
        pairs, witness = near, np.ones(len(near), dtype=bool)
        corners = self._corner_rows(near, distances, normals, points, rotations, origins, reach)
        if corners is not None:  # after the pairs' own rows, in the same order
            pairs = np.concatenate((near, corners[0]))
            witness = np.concatenate((witness, np.zeros(len(corners[0]), dtype=bool)))
            distances = np.concatenate((distances, corners[1]))
            normals = np.concatenate((normals, corners[2]))
            points = np.concatenate((points, corners[3]))
        count = len(pairs)
        jacobians = np.zeros((count, robot.nu))
        moving = distances > 0.0
        for side, sign in ((0, 1.0), (1, -1.0)):
            joints = self._pair_joints[side][pairs]
            for joint in np.unique(joints[moving]).tolist():
                if joint == 0:  # the world: still
                    continue
                chosen = np.flatnonzero(moving & (joints == joint))
                linear, angular = robot.joint_jacobian_world(checked, joint)
                n = normals[chosen]
                r = points[chosen, side] - robot.data.oMi[joint].translation
                # n^T (J_v - [r]x J_w) = n^T J_v - (n x r)^T J_w
                turn = np.column_stack((n[:, 1] * r[:, 2] - n[:, 2] * r[:, 1],
                                        n[:, 2] * r[:, 0] - n[:, 0] * r[:, 2],
                                        n[:, 0] * r[:, 1] - n[:, 1] * r[:, 0]))  # fmt: skip
                jacobians[chosen] += sign * (n @ linear - turn @ angular)
        return Proximities(pairs, witness, distances, jacobians, normals, points)

    def _broad_phase(self, q: Any, reach: float) -> tuple[Any, FloatArray, FloatArray, Any]:
        """The placements at ``q`` and the pairs whose bounding boxes come within ``reach``.

        Returns the robot's checked configuration, each object's rotation and origin in the
        world, and the indices of the pairs near enough.
        """
        robot = self.robot
        checked = robot.prepare(q)
        pin.updateGeometryPlacements(robot.model, robot.data, self.model, self.data)
        placements = self.data.oMg
        rotations, origins, moving = self._rotations, self._origins, self._moving
        if len(moving):  # (one array of the moving ones' placements: a third of a loop's cost)
            placed = np.array([placements[k].homogeneous for k in moving.tolist()])
            rotations[moving] = placed[:, :3, :3]
            origins[moving] = placed[:, :3, 3]
        # each object's bounding box in the world's axes, and the gap between two boxes and
        # between their spheres (both no more than the distance of what they hold)
        world_centres, world_halves, out = self._scratch
        kept = _kernels.near_pairs(
            rotations, origins, self._centres, self._halves, self._radii, self._first,
            self._second, float(reach), world_centres, world_halves, out,
        )  # fmt: skip
        return checked, rotations, origins, out[:kept].copy()

    def contact(self, q: Any) -> int | None:
        """The first pair whose shapes touch or overlap at ``q`` (its index), or ``None``.

        coal's collision test on every pair, in Pinocchio's loop (C++; no rows): what the
        simulator judges a run by (``simulation.link_collisions``).
        """
        robot = self.robot
        robot.prepare(q)
        pin.updateGeometryPlacements(robot.model, robot.data, self.model, self.data)
        if not pin.computeCollisions(self.model, self.data, True):
            return None
        results = self.data.collisionResults  # (it stops at the first: the ones before it
        return next(k for k in range(len(results)) if results[k].isCollision())  # are clear)

    def _corner_rows(
        self,
        near: np.ndarray,
        distances: FloatArray,
        normals: FloatArray,
        points: FloatArray,
        rotations: FloatArray,
        origins: FloatArray,
        reach: float,
    ) -> tuple[np.ndarray, FloatArray, FloatArray, FloatArray] | None:
        """The corners' rows of the pairs nearer than ``reach`` (module docstring, "Faces").

        Returns their pairs, heights over the separating plane, normals and points (the
        corner, and its foot on the plane), or ``None`` where there are none.
        """
        chosen = np.flatnonzero((distances > 0.0) & (distances < reach))
        if not len(chosen):
            return None
        firsts = self._first[near[chosen]]
        local, counts, radii = self._corner_table
        if not counts[firsts].any():
            return None
        n, p1, p2 = normals[chosen], points[chosen, 0], points[chosen, 1]
        objects = np.unique(firsts)  # each object's corners in the world, once
        placed = np.zeros((len(rotations), local.shape[1], 3))
        placed[objects] = local[objects] @ rotations[objects].transpose(0, 2, 1)
        placed[objects] += origins[objects, None, :]
        world = placed[firsts] - radii[firsts, None, None] * n[:, None, :]
        heights = ((world - p2[:, None, :]) @ n[:, :, None])[:, :, 0]
        offsets = world - p1[:, None, :]
        valid = (
            (np.arange(local.shape[1]) < counts[firsts, None])
            & (heights < distances[chosen, None] + CORNER_MARGIN)
            & ((offsets * offsets).sum(axis=2) > 1e-18)  # not the closest point
        )
        ranked = np.where(valid, heights, np.inf)
        order = np.argsort(ranked, axis=1, kind="stable")[:, :CORNER_ROWS]  # the lowest
        kept = np.take_along_axis(valid, order, axis=1)
        rows, slots = np.nonzero(kept)
        if not len(rows):
            return None
        corner = order[rows, slots]
        height = heights[rows, corner]
        top = world[rows, corner]
        normal = n[rows]
        foot = top - height[:, None] * normal
        return near[chosen][rows], height, normal, np.stack((top, foot), axis=1)


def _self_pairs(
    robot: RobotModel, model: pin.GeometryModel, srdf: Path | None
) -> list[tuple[int, int]]:
    """The self-collision pairs (module docstring).

    With an SRDF, all pairs but its ``disable_collisions``. Without one, the pairs of objects
    on joints that are neither the same nor parent and child, less those nearer than
    :data:`TOUCHING` at Pinocchio's neutral configuration (links that touch by design, as a
    hand's fingers at its palm: what a robot's SRDF would disable).
    """
    count = len(model.geometryObjects)
    if srdf is not None:
        full = pin.GeometryModel(model)
        full.addAllCollisionPairs()
        pin.removeCollisionPairs(robot.model, full, str(srdf), False)
        return sorted((int(p.first), int(p.second)) for p in full.collisionPairs)
    joints = [int(item.parentJoint) for item in model.geometryObjects]
    parents = [int(p) for p in robot.model.parents]
    candidates = [
        (i, j)
        for i in range(count)
        for j in range(i + 1, count)
        if joints[i] != joints[j] and parents[joints[i]] != joints[j]
        and parents[joints[j]] != joints[i]
    ]  # fmt: skip
    probe = pin.GeometryModel(model)
    probe.removeAllCollisionPairs()
    for i, j in candidates:
        probe.addCollisionPair(pin.CollisionPair(i, j))
    data = pin.GeometryData(probe)
    robot.prepare(robot.neutral())
    pin.updateGeometryPlacements(robot.model, robot.data, probe, data)
    return [
        pair
        for index, pair in enumerate(candidates)
        if pin.computeDistance(probe, data, index).min_distance >= TOUCHING
    ]


def summary(geometry: CollisionGeometry) -> str:
    """A robot's collision geometry in one sentence: its objects and self-collision pairs."""
    convex = sum(1 for item in list(geometry.model.geometryObjects)[: geometry.robot_objects]
                 if isinstance(item.geometry, coal.ConvexBase))  # fmt: skip
    return (
        f"{geometry.robot_objects} collision objects ({convex} meshes as their convex hulls), "
        f"{len(geometry.self_pairs)} self-collision pairs."
    )


def describe(robot: RobotModel, package_dirs: Sequence[Path] = ()) -> str:
    """One line: the robot's collision geometry, or why it has none (and what that means)."""
    try:
        geometry = CollisionGeometry.from_robot(robot, package_dirs)
    except RobotDescriptionError as exc:
        reason = str(exc).rstrip(".")
        return f"{robot.name}: no collision geometry ({reason}); it runs without link constraints."
    return f"{robot.name}: {summary(geometry)}"
