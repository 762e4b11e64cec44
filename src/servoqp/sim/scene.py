"""The scene of a simulation: the target, its desired view, the obstacles, the robot footprint."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from servoqp._validation import FloatArray
from servoqp.robot.collision import Solid, solid_obstacles
from servoqp.sensors import _kernels
from servoqp.sensors.camera import Camera, PointTarget, desired_camera_pose
from servoqp.sensors.laser import Circle, ConvexPolygon, Obstacle
from servoqp.sensors.visual import InteractionMode, InteractionModel


@dataclass(frozen=True)
class Scene:
    """What is around the robot: obstacles and, for a camera, a target and its desired view.

    Attributes:
        obstacles: What the laser and the base's outline meet, in the plane (world, m): the
            scene's circles and convex polygons, then the slices of its solids at the laser's
            height (those that cross it).
        obstacle_heights: Height of each of ``obstacles``, m (drawing; 0 for a solid's slice,
            drawn as the solid).
        bodies: The scene's solids (boxes, spheres, cylinders from any height, meshes), 3-D,
            each named by its key (``scene.obstacles[3] (box)``).
        obstacle_names: The name of each of ``obstacles``: its key (``scene.obstacles[0]``; a
            solid's slice its solid's); none: ``obstacle <index>``.
        above: What only the laser sees besides ``obstacles``: each solid's part within its
            band (``sensors.laser.band_m``), seen from above; none without a band.
        target: The target points (world, m), if the scene has one.
        target_facing: Heading of the target's normal on the camera side, rad.
        desired_distance: Distance from the target centre to the desired camera pose, m (``Z*``).
    """

    obstacles: Sequence[Obstacle]
    obstacle_heights: Sequence[float] = ()
    target: PointTarget | None = None
    target_facing: float = 0.0
    desired_distance: float = 1.0
    bodies: Sequence[Solid] = ()
    obstacle_names: Sequence[str] = ()
    above: Sequence[Obstacle] = ()

    def solids(self) -> list[Solid]:
        """Every obstacle in 3-D (what the links are kept from).

        The plane ones as cylinders and prisms of their heights, then the bodies.
        """
        names = list(self.obstacle_names) or [f"obstacle {k}" for k in range(len(self.obstacles))]
        plane = [(o, h, name) for o, h, name in zip(self.obstacles, self.obstacle_heights, names,
                                                   strict=False) if h > 0.0]  # fmt: skip
        return solid_obstacles(
            [o for o, _, _ in plane], [h for _, h, _ in plane], [n for _, _, n in plane]
        ) + list(self.bodies)

    def _target(self) -> PointTarget:
        if self.target is None:
            raise ValueError("this scene has no target")
        return self.target

    def desired_camera_pose(self) -> FloatArray:
        """The camera pose at which ``s = s*``."""
        return desired_camera_pose(self._target(), self.target_facing, self.desired_distance)

    def interaction_model(
        self, camera: Camera, mode: InteractionMode = InteractionMode.DESIRED
    ) -> InteractionModel:
        """``s*``, ``Z*`` and ``C`` from the target seen at the desired pose."""
        projection = camera.project(self.desired_camera_pose(), self._target().points)
        return InteractionModel(projection.s, projection.depths, mode)


def _separated(a: FloatArray, b: FloatArray) -> bool:
    """Separating-axis test for two convex polygons (vertices in order)."""
    for poly in (a, b):
        edges = np.roll(poly, -1, axis=0) - poly
        for edge in edges:
            axis = np.array([-edge[1], edge[0]])
            pa, pb = a @ axis, b @ axis
            if pa.max() < pb.min() or pb.max() < pa.min():
                return True
    return False


@dataclass(frozen=True)
class Footprint:
    """The base's outline in ``F_M``, a convex polygon, m; for collision checks.

    Attributes:
        vertices: ``(k, 2)`` corners in ``F_M``, counter-clockwise.
    """

    vertices: FloatArray

    _box: tuple[float, float, float, float] | None = field(init=False, repr=False, compare=False)
    _box_array: FloatArray = field(init=False, repr=False, compare=False)
    _edges: FloatArray = field(init=False, repr=False, compare=False)
    _edge_norms: FloatArray = field(init=False, repr=False, compare=False)
    _outline: tuple[FloatArray, bool, FloatArray, FloatArray, FloatArray] = field(
        init=False, repr=False, compare=False
    )
    """The outline as the compiled clearances take it (``servoqp.sensors._kernels.clearances``)."""
    _circle_rows: dict[
        tuple[int, ...], tuple[tuple[Obstacle, ...], list[Circle], FloatArray, FloatArray]
    ] = field(init=False, repr=False, compare=False, default_factory=dict)

    def __post_init__(self) -> None:
        v = np.asarray(self.vertices, dtype=np.float64)
        object.__setattr__(self, "vertices", v)
        # (x_min, x_max, y_min, y_max) when the footprint is an axis-aligned rectangle.
        box = None
        if len(v) == 4:
            x_min, x_max = float(v[:, 0].min()), float(v[:, 0].max())
            y_min, y_max = float(v[:, 1].min()), float(v[:, 1].max())
            if np.all(np.isin(v[:, 0], (x_min, x_max)) & np.isin(v[:, 1], (y_min, y_max))):
                box = (x_min, x_max, y_min, y_max)
        object.__setattr__(self, "_box", box)
        object.__setattr__(self, "_box_array", np.array(box if box is not None else (0.0,) * 4))
        edges = np.roll(v, -1, axis=0) - v  # for a circle's distance, in F_M
        object.__setattr__(self, "_edges", edges)
        object.__setattr__(self, "_edge_norms", np.einsum("ij,ij->i", edges, edges))
        outline = (self._box_array, box is not None, v, edges, self._edge_norms)
        object.__setattr__(self, "_outline", outline)

    @classmethod
    def rectangle(cls, x_min: float, x_max: float, half_width: float) -> Footprint:
        """A rectangle from ``x_min`` to ``x_max`` along ``x_M``, ``+-half_width`` across."""
        return cls(
            np.array(
                [
                    [x_min, -half_width],
                    [x_max, -half_width],
                    [x_max, half_width],
                    [x_min, half_width],
                ]
            )
        )

    def in_world(self, x: float, y: float, theta: float) -> FloatArray:
        """Corners in the world for the base pose ``(x, y, theta)``."""
        c, s = math.cos(theta), math.sin(theta)
        return np.asarray(self.vertices @ np.array([[c, s], [-s, c]]) + np.array([x, y]))

    def least_clearance(
        self, x: float, y: float, theta: float, obstacles: list[Obstacle]
    ) -> float:
        """The least :meth:`clearance` to ``obstacles``, m.

        The circles in one compiled pass: for a rectangle, each as :meth:`clearance` computes
        it; for another outline, two or more as one matrix product (one as :meth:`clearance`).
        """
        circles, rows, values = self._circles(obstacles)
        if not circles or (self._box is None and len(circles) < 2):
            return min(self.clearance(x, y, theta, o) for o in obstacles)
        least = float(_kernels.clearances(x, y, theta, rows, *self._outline, values))
        if len(circles) == len(obstacles):  # one compiled call, the least handed back
            return least
        each = iter(
            values.tolist()
        )  # the obstacles' order: Python's min keeps the first of equals
        return min(next(each) if isinstance(o, Circle) else self.clearance(x, y, theta, o)
                   for o in obstacles)  # fmt: skip

    def _circles(
        self, obstacles: Sequence[Obstacle]
    ) -> tuple[list[Circle], FloatArray, FloatArray]:
        """The circles among ``obstacles``, their rows ``(cx, cy, radius)``, their clearances.

        Kept per list (the obstacles held with their rows: their ids stay theirs).
        """
        key = tuple(map(id, obstacles))
        held = self._circle_rows.get(key)
        if held is None:
            circles = [o for o in obstacles if isinstance(o, Circle)]
            rows = np.array([(*o.center.tolist(), o.radius) for o in circles]).reshape(-1, 3)
            self._circle_rows.clear()  # one list of obstacles at a time
            held = (tuple(obstacles), circles, rows, np.empty(len(circles)))
            self._circle_rows[key] = held
        return held[1], held[2], held[3]

    def clearance(self, x: float, y: float, theta: float, obstacle: Obstacle) -> float:
        """Distance from the footprint to ``obstacle``, m; ``<= 0`` when they touch or overlap.

        A circle: its centre in ``F_M`` against the box (its distance to it, or minus its
        depth inside, less the radius) or against the edges (compiled,
        :func:`servoqp.sensors._kernels.box_clearances` and ``circle_clearances``).
        """
        if isinstance(obstacle, Circle):
            _, rows, values = self._circles([obstacle])
            return float(_kernels.clearances(x, y, theta, rows, *self._outline, values))
        corners = self.in_world(x, y, theta)
        outline = ConvexPolygon(corners)
        if not _separated(corners, obstacle.vertices):
            return 0.0
        return min(
            float(obstacle.distances(corners).min()),
            float(outline.distances(obstacle.vertices).min()),
        )
