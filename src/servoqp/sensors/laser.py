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
from dataclasses import dataclass, field
from typing import Literal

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

_NO_HIT = math.inf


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

    def distance(self, point: FloatArray) -> float:
        """Euclidean distance from ``point`` to the circle, m (negative inside)."""
        offset = np.asarray(point, dtype=np.float64) - self.center
        return math.hypot(offset[0], offset[1]) - self.radius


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

    def ray_distances(self, origin: FloatArray, directions: FloatArray) -> FloatArray:
        """Distance along each unit ray ``origin + t u`` to the first hit, ``inf`` if none."""
        start = self.vertices
        edge = np.roll(self.vertices, -1, axis=0) - start
        w = start - origin  # (k, 2)
        u = directions[:, None, :]  # (m, 1, 2)
        denom = u[..., 0] * edge[:, 1] - u[..., 1] * edge[:, 0]  # u x e, (m, k)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (w[:, 0] * edge[:, 1] - w[:, 1] * edge[:, 0]) / denom
            s = (w[:, 0] * u[..., 1] - w[:, 1] * u[..., 0]) / denom
        valid = (np.abs(denom) > 1e-12) & (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
        return np.asarray(np.where(valid, t, _NO_HIT).min(axis=1))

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


Obstacle = Circle | ConvexPolygon


@dataclass(frozen=True)
class LaserScan:
    """One scan.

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
    """

    def __init__(
        self,
        fov: float = 2.0 * math.pi,
        resolution: float = math.radians(0.5),
        max_range: float = 10.0,
        min_range: float = 0.02,
        noise_std: float = 0.0,
        seed: int | None = 0,
    ) -> None:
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
        self._rng = np.random.default_rng(seed)

    def scan(self, pose: VectorLike, obstacles: Sequence[Obstacle]) -> LaserScan:
        """Cast the beams from the planar world pose ``(x, y, yaw)`` of the laser."""
        x, y, yaw = as_vector(pose, 3, "laser pose (x, y, yaw)")
        c, s = math.cos(yaw), math.sin(yaw)
        directions = self._directions @ np.array([[c, s], [-s, c]])
        origin = np.array([x, y])
        ranges = np.full(len(self.angles), _NO_HIT)
        for obstacle in obstacles:
            ranges = np.minimum(ranges, obstacle.ray_distances(origin, directions))
        hit = (ranges >= self.min_range) & (ranges <= self.max_range)
        if self.noise_std > 0.0:
            noisy = ranges + self._rng.normal(0.0, self.noise_std, size=ranges.shape)
            ranges = np.where(hit, np.maximum(noisy, self.min_range), ranges)
        ranges = np.asarray(np.where(hit, ranges, self.max_range), dtype=np.float64)
        return LaserScan(
            self.angles, ranges, hit, self.max_range, self.full_circle, self._directions
        )


@dataclass(frozen=True)
class ObstacleMeasurement:
    """``(d, alpha, chi)`` of the closest obstacle, and the geometry behind them (base frame).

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
    """

    d: float
    alpha: float
    chi: float
    side: int
    closest_point: FloatArray
    normal: FloatArray
    tangent: FloatArray
    reference_point: FloatArray
    n_points: int
    detected: Literal[True] = field(default=True, init=False)

    def distance_jacobian(self) -> FloatArray:
        """``J_d`` (4,): ``ddot = J_d qdot`` over ``(v, omega, q1dot, q5dot)``.

        For ``P = (px, py)`` in ``F_M``, ``J_d = sigma [sin alpha, -px cos alpha - py sin alpha,
        0, 0]``; for ``P = O0 = (Dx, 0)`` this is ``sigma [sin alpha, -Dx cos alpha, 0, 0]``,
        the ``J_d`` of eq. (13).
        """
        px, py = self.reference_point
        sa, ca = math.sin(self.alpha), math.cos(self.alpha)
        return self.side * np.array([sa, -px * ca - py * sa, 0.0, 0.0])


@dataclass(frozen=True)
class NoObstacle:
    """No echo within range: no obstacle to avoid.

    Attributes:
        max_range: The scanner's maximum range, m; every obstacle is farther than this.
        d: ``inf``: compare with envelopes as usual (never NaN).
    """

    max_range: float
    d: float = field(default=math.inf, init=False)
    detected: Literal[False] = field(default=False, init=False)


ObstacleReading = ObstacleMeasurement | NoObstacle


@dataclass(frozen=True)
class _LocalFit:
    distance: float
    normal: FloatArray
    curvature: float


def _fit_local(points: FloatArray, reference: FloatArray) -> _LocalFit:
    """Distance from ``reference`` to the curve through ``points``, normal at the foot, curvature.

    Fits ``F(p) = a |p|^2 + b px + c py + e = 0`` by Taubin's method (exact on noise-free
    circles, and a line when ``a = 0``): on data centred at its mean it is the smallest
    eigenvector of a 3x3 symmetric problem. ``F`` is then scaled to Pratt's normalisation
    ``b^2 + c^2 - 4 a e = 1`` and signed so that ``F(reference) > 0``; the distance is then
    ``2F / (1 + sqrt(1 + 4 a F))`` (exact for circles and lines) and the signed curvature ``2a``.
    """
    if len(points) == 1:
        offset = reference - points[0]
        norm = float(math.hypot(*offset))
        return _LocalFit(norm, offset / norm, 0.0)
    mean = points.sum(axis=0) / len(points)
    centred = points - mean
    scale = float(np.sqrt((centred * centred).sum(axis=1).max()))
    u = centred / scale
    r = (reference - mean) / scale
    z = (u * u).sum(axis=1)
    z_mean = float(z.sum()) / len(z)
    if len(points) == 2:
        direction = (u[1] - u[0]) / math.hypot(*(u[1] - u[0]))
        a, b, c, e = 0.0, -direction[1], direction[0], 0.0
    else:
        # Taubin: minimise sum F_i^2 subject to mean |grad F|^2 = 4 a^2 z_mean + b^2 + c^2 = 1,
        # with e = -a z_mean (centred data); scaling a by 2 sqrt(z_mean) makes it symmetric.
        k = 2.0 * math.sqrt(z_mean)
        W = np.column_stack(((z - z_mean) / k, u))
        _, vectors = np.linalg.eigh(W.T @ W)
        a, b, c = vectors[0, 0] / k, vectors[1, 0], vectors[2, 0]
        e = -a * z_mean
        pratt = b * b + c * c - 4.0 * a * e
        a, b, c, e = (value / math.sqrt(pratt) for value in (a, b, c, e))
    F = a * float(r @ r) + b * r[0] + c * r[1] + e
    if F < 0.0:
        a, b, c, e, F = -a, -b, -c, -e, -F
    distance = 2.0 * F / (1.0 + math.sqrt(max(1.0 + 4.0 * a * F, 0.0)))
    gradient = np.array([2.0 * a * r[0] + b, 2.0 * a * r[1] + c])
    return _LocalFit(distance * scale, gradient / math.hypot(*gradient), 2.0 * a / scale)


class ObstacleExtractor:
    """Computes the closest obstacle's ``(d, alpha, chi)`` from a scan (sec. 2, Remark 1).

    Args:
        laser_mount: Planar pose ``(x, y, yaw)`` of the laser in the base frame ``F_M``.
        window: Radius around the closest echo of the echoes used for the local fit, m.
        segment_gap: Two consecutive echoes farther apart than this belong to different
            obstacles, m.
    """

    def __init__(
        self,
        laser_mount: VectorLike = (0.0, 0.0, 0.0),
        window: float = 0.25,
        segment_gap: float = 0.3,
    ) -> None:
        x, y, yaw = as_vector(laser_mount, 3, "laser_mount (x, y, yaw)", error=SensorConfigError)
        self._rotation = np.array(
            [[math.cos(yaw), -math.sin(yaw)], [math.sin(yaw), math.cos(yaw)]]
        )
        self._translation = np.array([x, y])
        self.window = positive(window, "ObstacleExtractor.window", "m")
        self.segment_gap = positive(segment_gap, "ObstacleExtractor.segment_gap", "m")

    def echoes_in_base(self, scan: LaserScan) -> FloatArray:
        """``(k, 2)`` echoes of ``scan`` in ``F_M``, m, in beam order."""
        return np.asarray(scan.points() @ self._rotation.T + self._translation)

    def _segment(self, scan: LaserScan, points: FloatArray, index: int) -> FloatArray:
        """The echoes of the obstacle that holds echo ``index``, in beam order.

        Consecutive echoes belong to one obstacle when their beams are neighbours and the echoes
        are at most ``segment_gap`` apart; on a full-circle scan the last and first beams are
        neighbours too.
        """
        beams = np.flatnonzero(scan.hit)
        steps = np.diff(points, axis=0)
        gaps_sq = steps[:, 0] ** 2 + steps[:, 1] ** 2
        breaks = np.flatnonzero((np.diff(beams) != 1) | (gaps_sq > self.segment_gap**2))
        # Segment k spans echoes starts[k] .. ends[k].
        starts = np.concatenate(([0], breaks + 1))
        ends = np.concatenate((breaks, [len(points) - 1]))
        k = int(np.searchsorted(ends, index))
        segment = points[starts[k] : ends[k] + 1]
        wraps = (
            len(starts) > 1
            and scan.full_circle
            and beams[0] == 0
            and beams[-1] == len(scan.angles) - 1
            and float(math.hypot(*(points[0] - points[-1]))) <= self.segment_gap
        )
        if wraps and k == 0:
            segment = np.vstack((points[starts[-1] :], segment))
        elif wraps and k == len(starts) - 1:
            segment = np.vstack((segment, points[: ends[0] + 1]))
        return segment

    def measure(
        self, scan: LaserScan, reference_point: VectorLike = (0.0, 0.0)
    ) -> ObstacleReading:
        """The closest obstacle seen by ``scan``, measured from ``reference_point`` (``F_M``, m).

        Returns:
            :class:`ObstacleMeasurement`, or :class:`NoObstacle` when no beam returned an echo.
        """
        reference = as_vector(reference_point, 2, "reference_point", error=SensorConfigError)
        if not np.any(scan.hit):
            return NoObstacle(scan.max_range)
        points = self.echoes_in_base(scan)
        offsets = points - reference
        index = int(np.argmin(offsets[:, 0] ** 2 + offsets[:, 1] ** 2))
        segment = self._segment(scan, points, index)
        nearest = points[index]
        around = segment - nearest
        spread = around[:, 0] ** 2 + around[:, 1] ** 2
        local = segment[spread <= self.window**2]
        if len(local) < 3 <= len(segment):
            order = np.argsort(spread)
            local = segment[np.sort(order[:3])]
        fit = _fit_local(local, reference)
        normal = fit.normal
        tangent = np.array([-normal[1], normal[0]])
        alpha = math.atan2(tangent[1], tangent[0])
        side = 1
        if abs(alpha) > 0.5 * math.pi:
            tangent, side = -tangent, -1
            alpha = math.atan2(tangent[1], tangent[0])
        return ObstacleMeasurement(
            d=fit.distance,
            alpha=alpha,
            chi=fit.curvature,
            side=side,
            closest_point=reference - fit.distance * normal,
            normal=normal,
            tangent=tangent,
            reference_point=reference,
            n_points=len(local),
        )
