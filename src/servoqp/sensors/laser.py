"""2-D laser range finder: ray casting, and the closest obstacle's ``(d, alpha, chi)`` (sec. 2).

The scan is simulated by casting rays from the laser's planar pose against obstacles (circles
and convex polygons), with seeded Gaussian range noise. :class:`ObstacleExtractor` then computes,
from the returns alone (never from the obstacles' geometry):

- ``Q``, the point of the closest obstacle nearest to a chosen reference point ``P`` of the base
  (``M`` for sec. 4, ``O0`` for sec. 5), and ``d = |PQ|``;
- the unit tangent ``tau`` at ``Q``, oriented so that ``alpha``, the angle from ``x_M`` to
  ``tau``, lies in ``[-pi/2, pi/2]`` (Remark 1), and the side ``sigma`` of the obstacle:
  ``+1`` when the obstacle lies on the left of ``tau``, ``-1`` on its right;
- the signed curvature ``chi`` at ``Q`` (positive for a convex obstacle, 1/m),

by fitting a circle (Pratt's algebraic fit, which degrades to a line on a straight edge) to the
returns around the closest one. All vectors are in the base frame ``F_M``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar, Literal, NamedTuple

import numpy as np

from servoqp._validation import (
    FloatArray,
    VectorLike,
    as_points,
    as_vector,
    non_negative,
    positive,
)
from servoqp.exceptions import SensorConfigError
from servoqp.sensors import _kernels

_NO_HIT = math.inf
_NO_DRAWS = np.zeros(0)


@dataclass(frozen=True)
class Circle:
    """A circular obstacle (a vertical cylinder seen in the scan plane).

    Attributes:
        center: ``(x, y)`` in the world, m.
        radius: Radius, m.
    """

    center: FloatArray
    radius: float

    def __post_init__(self) -> None:
        object.__setattr__(
            self, "center", as_vector(self.center, 2, "Circle.center", error=SensorConfigError)
        )
        object.__setattr__(self, "radius", positive(self.radius, "Circle.radius", "m"))

    def ray_distances(self, origin: FloatArray, directions: FloatArray) -> FloatArray:
        """Distance along each unit ray ``origin + t u`` to the first hit, ``inf`` if none."""
        f = origin - self.center
        c = float(f @ f) - self.radius**2
        t = np.full(len(directions), _NO_HIT)
        if c <= 0.0:  # the origin is inside the circle
            t[:] = 0.0
            return t
        # Only rays within asin(R / |f|) of the bearing of the centre can hit: u . (-f) > sqrt(c).
        b_all = directions @ f
        candidates = np.flatnonzero(b_all < -math.sqrt(c))
        b = b_all[candidates]
        disc = b * b - c
        t[candidates] = np.where(disc >= 0.0, -b - np.sqrt(np.maximum(disc, 0.0)), _NO_HIT)
        return t

    def distances(self, points: FloatArray) -> FloatArray:
        """Distances from each of ``points`` (k, 2) to the circle, m (negative inside)."""
        offsets = np.asarray(points) - self.center
        return np.asarray(np.hypot(offsets[:, 0], offsets[:, 1]) - self.radius)

    def distance(self, point: FloatArray) -> float:
        """Euclidean distance from ``point`` to the circle, m (negative inside)."""
        return math.hypot(point[0] - self.center[0], point[1] - self.center[1]) - self.radius

    def distance_gradient(self, point: FloatArray) -> FloatArray:
        """``d distance / d point`` (2,): the unit normal of the circle towards ``point``.

        Raises:
            SensorConfigError: at the centre, where the distance has no gradient.
        """
        offset = np.asarray(point, dtype=np.float64)[:2] - self.center
        size = math.hypot(offset[0], offset[1])
        if size == 0.0:
            raise SensorConfigError("Circle: the distance has no gradient at the centre.")
        return np.asarray(offset / size)


@dataclass(frozen=True)
class ConvexPolygon:
    """A convex polygonal obstacle (a vertical prism seen in the scan plane).

    Attributes:
        vertices: ``(k, 2)`` world coordinates, m, in counter-clockwise order (a clockwise list
            is reversed); ``k >= 3``.
    """

    vertices: FloatArray

    def __post_init__(self) -> None:
        v = as_points(self.vertices, 2, "ConvexPolygon.vertices")
        if len(v) < 3:
            raise SensorConfigError(
                f"ConvexPolygon.vertices needs at least 3 vertices, got {len(v)}."
            )
        edges = np.roll(v, -1, axis=0) - v
        cross = (
            edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
            - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        )
        if np.all(cross <= 0.0):
            v, cross = v[::-1].copy(), -cross
        if not np.all(cross > 0.0):
            raise SensorConfigError(
                "ConvexPolygon.vertices must list the corners of a convex polygon in order "
                f"(no repeated or collinear corners); got {v.tolist()}."
            )
        object.__setattr__(self, "vertices", v)

    def edges(self) -> tuple[FloatArray, FloatArray]:
        """Each edge's start corner and its vector to the next corner, both (k, 2)."""
        return self.vertices, np.roll(self.vertices, -1, axis=0) - self.vertices

    def ray_distances(self, origin: FloatArray, directions: FloatArray) -> FloatArray:
        """Distance along each unit ray ``origin + t u`` to the first hit, ``inf`` if none."""
        start, edge = self.edges()
        u = np.ascontiguousarray(directions, dtype=np.float64).reshape(-1, 2)
        return _kernels.cast_segments(start, edge, float(origin[0]), float(origin[1]), u)

    def distances(self, points: FloatArray) -> FloatArray:
        """Distances from each of ``points`` (k, 2) to the boundary, m (negative inside).

        Each as :meth:`distance` computes it, all the points at once.
        """
        p = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        start = self.vertices
        edge = np.roll(self.vertices, -1, axis=0) - start
        offsets = p[:, None, :] - start[None, :, :]  # (k, edges, 2)
        s = np.clip(
            np.einsum("kij,ij->ki", offsets, edge) / np.einsum("ij,ij->i", edge, edge), 0, 1
        )
        gaps = start[None] + s[:, :, None] * edge[None] - p[:, None, :]
        nearest = np.min(np.linalg.norm(gaps, axis=2), axis=1)
        outward = edge[None, :, 1] * offsets[:, :, 0] - edge[None, :, 0] * offsets[:, :, 1]
        signed: FloatArray = np.where(np.all(outward <= 0.0, axis=1), -nearest, nearest)
        return signed

    def distance(self, point: FloatArray) -> float:
        """Euclidean distance from ``point`` to the polygon's boundary, m (negative inside)."""
        p = np.asarray(point, dtype=np.float64)
        start = self.vertices
        edge = np.roll(self.vertices, -1, axis=0) - start
        s = np.clip(
            np.einsum("ij,ij->i", p - start, edge) / np.einsum("ij,ij->i", edge, edge), 0, 1
        )
        nearest = float(np.min(np.linalg.norm(start + s[:, None] * edge - p, axis=1)))
        outward = edge[:, 1] * (p - start)[:, 0] - edge[:, 0] * (p - start)[:, 1]
        return -nearest if np.all(outward <= 0.0) else nearest

    def distance_gradient(self, point: FloatArray) -> FloatArray:
        """``d distance / d point`` (2,), a unit vector.

        From the closest boundary point to ``point``; the opposite inside, where the distance is
        negative.

        Raises:
            SensorConfigError: on the boundary, where the signed distance has no gradient.
        """
        p = np.asarray(point, dtype=np.float64)[:2]
        start = self.vertices
        edge = np.roll(self.vertices, -1, axis=0) - start
        s = np.clip(
            np.einsum("ij,ij->i", p - start, edge) / np.einsum("ij,ij->i", edge, edge), 0, 1
        )
        candidates = start + s[:, None] * edge
        gaps = np.linalg.norm(candidates - p, axis=1)
        closest = int(np.argmin(gaps))
        if gaps[closest] == 0.0:
            raise SensorConfigError("ConvexPolygon: the distance has no gradient on the boundary.")
        away = (p - candidates[closest]) / gaps[closest]
        inside = self.distance(p) < 0.0
        return np.asarray(-away if inside else away)


Obstacle = Circle | ConvexPolygon


class LaserScan(NamedTuple):
    """One scan (an immutable record, built every step).

    Attributes:
        angles: Beam angles in the laser frame (m,), rad, increasing.
        ranges: Measured ranges (m,), m; ``max_range`` where a beam returned nothing.
        hit: Per beam, whether it returned an echo within range.
        max_range: The scanner's maximum range, m.
        full_circle: Whether the beams cover 360 deg (first and last beams are neighbours).
        directions: Unit beam directions in the laser frame (m, 2).
    """

    angles: FloatArray
    ranges: FloatArray
    hit: np.ndarray
    max_range: float
    full_circle: bool
    directions: FloatArray

    def points(self) -> FloatArray:
        """``(k, 2)`` laser-frame coordinates of the echoes, m."""
        return np.asarray(self.ranges[self.hit, None] * self.directions[self.hit])


class LaserScanner:
    """Simulated 2-D laser range finder.

    Args:
        fov: Field of view, rad, centred on the laser's x axis (``2 pi`` for a full turn).
        resolution: Angle between two beams, rad.
        max_range: Maximum range, m; farther surfaces give no echo.
        min_range: Minimum range, m; nearer surfaces give no echo.
        noise_std: Standard deviation of the Gaussian range noise, m.
        seed: Seed of the noise generator (the same seed gives the same scans).
        dropout: Probability that a beam returns no echo (a fault), each beam of each scan.
        spurious: Probability that a beam returns a spurious echo, its range uniform in
            ``[min_range, max_range]`` (a fault), each beam of each scan.
    """

    def __init__(
        self,
        fov: float = 2.0 * math.pi,
        resolution: float = math.radians(0.5),
        max_range: float = 10.0,
        min_range: float = 0.02,
        noise_std: float = 0.0,
        seed: int | None = 0,
        dropout: float = 0.0,
        spurious: float = 0.0,
    ) -> None:
        for name, value in (("dropout", dropout), ("spurious", spurious)):
            if not 0.0 <= value <= 1.0:
                raise SensorConfigError(f"LaserScanner.{name} is a probability, got {value}.")
        self.dropout = float(dropout)
        self.spurious = float(spurious)
        self.fov = positive(fov, "LaserScanner.fov", "rad")
        if self.fov > 2.0 * math.pi + 1e-12:
            raise SensorConfigError(f"LaserScanner.fov must be at most 2 pi rad, got {fov} rad.")
        self.resolution = positive(resolution, "LaserScanner.resolution", "rad")
        self.max_range = positive(max_range, "LaserScanner.max_range", "m")
        self.min_range = non_negative(min_range, "LaserScanner.min_range", "m")
        if self.min_range >= self.max_range:
            raise SensorConfigError(
                f"LaserScanner.min_range ({min_range} m) must be below max_range ({max_range} m)."
            )
        self.noise_std = non_negative(noise_std, "LaserScanner.noise_std", "m")
        self.full_circle = self.fov >= 2.0 * math.pi - 1e-9
        if self.full_circle:
            count = round(2.0 * math.pi / self.resolution)
            first, step = -math.pi, 2.0 * math.pi / count
        else:
            count = math.floor(self.fov / self.resolution + 1e-9) + 1
            first, step = -0.5 * self.fov, self.resolution
        self.angles: FloatArray = first + step * np.arange(count, dtype=np.float64)
        """Beam angles in the laser frame, rad, increasing."""
        self._directions = np.column_stack((np.cos(self.angles), np.sin(self.angles)))
        self._first = float(self.angles[0])
        self._step = float(self.angles[1] - self.angles[0]) if count > 1 else 2.0 * math.pi
        self._last = float(self.angles[-1])
        self._rng = np.random.default_rng(seed)
        self._shapes_key: tuple[int, ...] | None = None
        self._shapes_held: tuple[Obstacle, ...] = ()
        self._circles = np.zeros((0, 3))
        self._edges: tuple[FloatArray, FloatArray] | None = None

    def _shapes(
        self, obstacles: Sequence[Obstacle]
    ) -> tuple[FloatArray, tuple[FloatArray, FloatArray] | None]:
        """The circles as rows ``(cx, cy, radius)`` and every polygon's edges stacked.

        The edges are ``None`` without a polygon; both are cached per obstacle list.
        """
        key = tuple(map(id, obstacles))
        if key != self._shapes_key:  # (the obstacles held: their ids stay theirs)
            circles = [(*o.center.tolist(), o.radius) for o in obstacles if isinstance(o, Circle)]
            self._circles = np.array(circles, dtype=np.float64).reshape(-1, 3)
            edges = [o.edges() for o in obstacles if not isinstance(o, Circle)]
            self._edges = (
                (np.concatenate([e[0] for e in edges]), np.concatenate([e[1] for e in edges]))
                if edges
                else None
            )
            self._shapes_key, self._shapes_held = key, tuple(obstacles)
        return self._circles, self._edges

    def scan(self, pose: VectorLike, obstacles: Sequence[Obstacle]) -> LaserScan:
        """Cast the beams from the planar world pose ``(x, y, yaw)`` of the laser."""
        x, y, yaw = as_vector(pose, 3, "laser pose (x, y, yaw)").tolist()
        return self.cast(x, y, yaw, obstacles)

    def cast(self, x: float, y: float, yaw: float, obstacles: Sequence[Obstacle]) -> LaserScan:
        """:meth:`scan` from a pose already checked (the simulator's own, each step).

        A circle's beams are only those of its sector, within ``asin(R / rho)`` of its centre's
        bearing; a polygon's are every beam.
        """
        circles, floor, noise, lost, ghosts, ghost_ranges = self._inputs(x, y, yaw, obstacles)
        ranges, hit = _kernels.scan(
            len(self.angles), circles, floor, x, y, yaw, self._first, self._step,
            self.full_circle, self._directions, self.min_range, self.max_range, noise, lost,
            self.dropout, ghosts, self.spurious, ghost_ranges,
        )  # fmt: skip
        return LaserScan(
            self.angles, ranges, hit, self.max_range, self.full_circle, self._directions
        )

    def readings(
        self,
        x: float,
        y: float,
        yaw: float,
        obstacles: Sequence[Obstacle],
        extractor: ObstacleExtractor,
        reference: FloatArray,
        every: bool,
        reach: float = math.inf,
    ) -> FloatArray:
        """``extractor.fits(self.cast(x, y, yaw, obstacles), reference, every)`` in one call.

        The same draws and the same rows, without the scan's record between them (the
        simulator's laser, each step); with ``every``, only the obstacles nearer than ``reach``
        and the nearest, nearest first (by ``d``; rows of equal ``d`` in beam order).
        """
        circles, floor, noise, lost, ghosts, ghost_ranges = self._inputs(x, y, yaw, obstacles)
        rx, ry, cos_yaw, sin_yaw = extractor.frames(reference)
        px, py = reference.tolist()
        return np.asarray(
            _kernels.scan_readings(
                len(self.angles), circles, floor, x, y, yaw, self._first, self._step,
                self._last, self.full_circle, self._directions, self.min_range, self.max_range,
                noise, lost, self.dropout, ghosts, self.spurious, ghost_ranges, rx, ry,
                extractor.window, every, extractor.min_echoes, SPIKE_GAP, MISSING_BEAMS,
                cos_yaw, sin_yaw, px, py, reach,
            )
        )  # fmt: skip

    def _inputs(
        self, x: float, y: float, yaw: float, obstacles: Sequence[Obstacle]
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """The casting's circles, the polygons' ranges (or none) and the scan's random draws.

        The draws, in this order, each one per beam or none: the noise, the lost echoes, the
        spurious echoes and their ranges.
        """
        circles, edges = self._shapes(obstacles)
        floor = _NO_DRAWS
        if edges is not None:  # every polygon's edges in one pass
            c, s = math.cos(yaw), math.sin(yaw)
            directions = self._directions @ np.array([[c, s], [-s, c]])
            floor = _kernels.cast_segments(*edges, x, y, directions)
        count, rng, none = len(self.angles), self._rng, _NO_DRAWS
        noise = rng.normal(0.0, self.noise_std, size=count) if self.noise_std > 0.0 else none
        lost = rng.random(count) if self.dropout > 0.0 else none  # echoes lost
        ghosts = rng.random(count) if self.spurious > 0.0 else none  # echoes from nothing
        ghost_ranges = rng.uniform(self.min_range, self.max_range, count) if len(ghosts) else none
        return circles, floor, noise, lost, ghosts, ghost_ranges


class _ObstacleFields(NamedTuple):
    d: float
    alpha: float
    chi: float
    side: int
    closest_point: FloatArray
    normal: FloatArray
    tangent: FloatArray
    reference_point: FloatArray
    n_points: int
    jacobian: FloatArray | None = None


class ObstacleMeasurement(_ObstacleFields):
    """``(d, alpha, chi)`` of the closest obstacle, and the geometry behind them (base frame).

    An immutable record, built for every obstacle at every step.

    Attributes:
        d: Distance from the reference point ``P`` to the closest point ``Q``, m.
        alpha: Angle from ``x_M`` to the tangent ``tau`` at ``Q``, in ``[-pi/2, pi/2]``, rad.
        chi: Signed curvature at ``Q``, 1/m (positive for a convex obstacle, 0 for an edge).
        side: ``sigma``, +1 if the obstacle lies on the left of ``tau``, -1 on its right.
        closest_point: ``Q`` in ``F_M``, m.
        normal: Unit vector from ``Q`` towards ``P`` in ``F_M``.
        tangent: ``tau`` in ``F_M``.
        reference_point: ``P`` in ``F_M``, m.
        n_points: Number of echoes the local fit used.
        jacobian: ``J_d`` over the robot's inputs, where the sensing pipeline computed it (a
            laser on any robot: :class:`~servoqp.sensors.MountedLaser`); ``None`` on the
            paper robot, whose ``J_d`` is eq. (13)'s closed form.
    """

    __slots__ = ()

    detected: ClassVar[Literal[True]] = True
    """An obstacle was seen (:class:`NoObstacle`'s is ``False``)."""

    def distance_jacobian(self) -> FloatArray:
        """``J_d``: ``ddot = J_d qdot`` over the robot's inputs.

        ``J_d = n^T J_P``, ``n`` the unit normal from ``Q`` towards ``P`` and ``J_P`` the planar
        velocity of ``P`` in the measurement's frame (the obstacle is still). Where the
        pipeline computed it (:attr:`jacobian`), that; else the paper robot's, over
        ``(v, omega, q1dot, q5dot)``: for ``P = (px, py)`` in ``F_M``,
        ``J_d = sigma [sin alpha, -px cos alpha - py sin alpha, 0, 0]``; for ``P = O0 = (Dx, 0)``
        this is ``sigma [sin alpha, -Dx cos alpha, 0, 0]``, the ``J_d`` of eq. (13).
        """
        if self.jacobian is not None:
            return self.jacobian
        px, py = self.reference_point.tolist()
        sa, ca = math.sin(self.alpha), math.cos(self.alpha)
        side = self.side
        return np.array([side * sa, side * (-px * ca - py * sa), 0.0, 0.0])


class _NoObstacleFields(NamedTuple):
    max_range: float


class NoObstacle(_NoObstacleFields):
    """No echo within range: no obstacle to avoid (an immutable record).

    Attributes:
        max_range: The scanner's maximum range, m; every obstacle is farther than this.
        d: ``inf``: compare with envelopes as usual (never NaN).
    """

    __slots__ = ()

    d: ClassVar[float] = math.inf
    detected: ClassVar[Literal[False]] = False


ObstacleReading = ObstacleMeasurement | NoObstacle


SPIKE_GAP = 0.05
"""An echo this far (m) from both its neighbours, which are closer to each other, is a spike."""

MISSING_BEAMS = 2
"""Beams without an echo that may lie inside one obstacle's run (lost echoes, a dropout):
echoes across a longer gap are two obstacles."""


class ObstacleExtractor:
    """Computes the closest obstacle's ``(d, alpha, chi)`` from a scan (sec. 2, Remark 1).

    Args:
        laser_mount: Planar pose ``(x, y, yaw)`` of the laser in the base frame ``F_M``.
        window: Radius around the closest echo of the echoes used for the local fit, m.
        min_echoes: An obstacle is a run of at least this many consecutive echoes: a shorter
            run (a spurious echo, which a real obstacle at the scanner's range does not give)
            is no obstacle.
    """

    def __init__(
        self,
        laser_mount: VectorLike = (0.0, 0.0, 0.0),
        window: float = 0.25,
        min_echoes: int = 1,
    ) -> None:
        if int(min_echoes) != min_echoes or min_echoes < 1:
            raise SensorConfigError(f"min_echoes is a number of echoes >= 1, got {min_echoes}.")
        self.min_echoes = int(min_echoes)
        x, y, yaw = as_vector(laser_mount, 3, "laser_mount (x, y, yaw)", error=SensorConfigError)
        self._rotation = np.array(
            [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
        )
        self._translation = np.array([x, y])
        self._cos_yaw, self._sin_yaw = math.cos(yaw), math.sin(yaw)
        self.window = positive(window, "ObstacleExtractor.window", "m")
        self._laser_references: dict[tuple[float, float], tuple[float, float]] = {}

    def echoes_in_base(self, scan: LaserScan) -> FloatArray:
        """``(k, 2)`` echoes of ``scan`` in ``F_M``, m, in beam order."""
        return np.asarray(scan.points() @ self._rotation.T + self._translation)

    def frames(self, reference: FloatArray) -> tuple[float, float, float, float]:
        """``P`` (in ``F_M``) in the laser frame, and the mount's ``cos`` and ``sin`` of its yaw.

        ``P`` in the laser frame is kept per point.
        """
        key = (float(reference[0]), float(reference[1]))
        laser_ref = self._laser_references.get(key)
        if laser_ref is None:
            rx, ry = (self._rotation.T @ (reference - self._translation)).tolist()
            laser_ref = self._laser_references[key] = (rx, ry)
        return laser_ref[0], laser_ref[1], self._cos_yaw, self._sin_yaw

    def fits(self, scan: LaserScan, reference: FloatArray, every: bool) -> FloatArray:
        """Each obstacle's reading in ``F_M``: :class:`ObstacleMeasurement`'s fields in a row.

        A row is ``(d, nx, ny, chi, n_points, alpha, side, tx, ty, qx, qy)`` (:meth:`measurement`).
        ``every``: one row per obstacle of the scan, in beam order; else one row for the closest
        (none without an echo). ``reference`` is ``P`` in ``F_M``, already checked. The scan
        is first cleaned (:meth:`clean`). Each obstacle's closest point ``Q`` is found about its
        echo nearest to ``P``: the run of consecutive echoes within ``window`` of it (made up to
        3 echoes where it holds fewer), fitted by Taubin's circle, which is a line on a
        straight edge; a fit whose foot point lies beyond its echoes, in space the laser sees as
        free (a few echoes at an obstacle's edge fitted by a wide circle), is false, and the
        nearest echo decides (no curvature). Obstacles are the runs of consecutive echoes: at
        most :data:`MISSING_BEAMS` beams without an echo inside one, and its echoes at most
        ``2 window`` apart (on a full-circle scan the last and first beams are neighbours).
        The normal ``n`` points from ``Q`` towards ``P``; the tangent ``tau`` is ``n`` turned by
        +90 deg, reversed (``side`` -1) where Remark 1's ``alpha`` in ``[-pi/2, pi/2]`` needs it.
        """
        rx, ry, cos_yaw, sin_yaw = self.frames(reference)
        px, py = reference.tolist()
        angles = scan.angles
        step = float(angles[1] - angles[0]) if len(angles) > 1 else 0.0
        return np.asarray(
            _kernels.readings(
                scan.ranges, scan.hit, scan.directions, float(angles[0]), step,
                float(angles[-1]), scan.full_circle, rx, ry, self.window, every,
                self.min_echoes, SPIKE_GAP, MISSING_BEAMS, scan.max_range, cos_yaw, sin_yaw,
                px, py,
            )
        )  # fmt: skip

    def measurement(
        self, row: FloatArray, reference: FloatArray, in_frame: FloatArray | None = None
    ) -> ObstacleMeasurement:
        """The :class:`ObstacleMeasurement` of a row of :meth:`fits`.

        ``in_frame``: ``J_P``, the planar velocity of ``P`` over the robot's inputs in the
        laser's axes, for the measurement's ``J_d = n^T J_P``.
        """
        d, nx, ny, chi, n_points, alpha, side, tx, ty, qx, qy = row.tolist()
        normal = np.array([nx, ny])
        return ObstacleMeasurement(
            d, alpha, chi, int(side), np.array([qx, qy]), normal, np.array([tx, ty]), reference,
            int(n_points), None if in_frame is None else normal @ in_frame,
        )  # fmt: skip

    def measure(
        self, scan: LaserScan, reference_point: VectorLike = (0.0, 0.0)
    ) -> ObstacleReading:
        """The closest obstacle seen by ``scan``, measured from ``reference_point`` (``F_M``, m).

        Returns:
            :class:`ObstacleMeasurement`, or :class:`NoObstacle` when no beam returned an echo.
        """
        reference = as_vector(reference_point, 2, "reference_point", error=SensorConfigError)
        rows = self.fits(scan, reference, every=False)
        return self.measurement(rows[0], reference) if len(rows) else NoObstacle(scan.max_range)

    def clean(self, scan: LaserScan) -> LaserScan:
        """``scan`` without the echoes that are no obstacle (with ``min_echoes`` above 1).

        Left out: a spike, an echo farther than :data:`SPIKE_GAP` from both its neighbours
        while they are closer to each other (a spurious echo in front of an obstacle, which
        a surface does not give); then the runs of consecutive echoes (see :meth:`fits`)
        shorter than ``min_echoes``. A scan with none of them is returned as it is.
        """
        if self.min_echoes <= 1:
            return scan
        dropped = _kernels.clean(
            scan.ranges,
            scan.hit,
            scan.directions,
            scan.full_circle,
            self.window,
            self.min_echoes,
            SPIKE_GAP,
            MISSING_BEAMS,
        )
        if not len(dropped):
            return scan
        hit = scan.hit.copy()
        hit[dropped] = False
        ranges = scan.ranges.copy()
        ranges[dropped] = scan.max_range
        return scan._replace(hit=hit, ranges=ranges)

    def measure_all(
        self, scan: LaserScan, reference_point: VectorLike = (0.0, 0.0)
    ) -> list[ObstacleMeasurement]:
        """Every obstacle seen by ``scan``, closest first, each measured like :meth:`measure`.

        The obstacles are the runs of consecutive echoes (:meth:`fits`; so no local fit
        straddles two obstacles) of the scan without the echoes that are no obstacle
        (:meth:`clean`).
        """
        reference = as_vector(reference_point, 2, "reference_point", error=SensorConfigError)
        found = [self.measurement(row, reference) for row in self.fits(scan, reference, True)]
        return sorted(found, key=lambda m: m.d)
