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
from dataclasses import dataclass, field, replace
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

    def distances(self, points: FloatArray) -> FloatArray:
        """Distances from each of ``points`` (k, 2) to the boundary, m (negative inside)."""
        return np.array([self.distance(p) for p in np.asarray(points)])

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
        self._rng = np.random.default_rng(seed)

    def _cast_on_circle(
        self, circle: Circle, x: float, y: float, c: float, s: float, ranges: FloatArray
    ) -> None:
        """Lower ``ranges`` where the beams hit ``circle``; only beams of its sector are cast."""
        wx, wy = circle.center[0] - x, circle.center[1] - y
        fx, fy = c * wx + s * wy, -s * wx + c * wy  # centre in the laser frame
        rho = math.hypot(fx, fy)
        if rho <= circle.radius:  # the laser is inside the circle
            ranges[:] = 0.0
            return
        half = math.asin(circle.radius / rho)
        bearing = math.atan2(fy, fx)
        first, step = float(self.angles[0]), float(self.angles[1] - self.angles[0])
        count = len(self.angles)
        lo = math.ceil((bearing - half - first) / step - 1e-9)
        hi = math.floor((bearing + half - first) / step + 1e-9) + 1
        if self.full_circle:
            # The sector as at most two slices of the beam array, across the seam at -pi.
            if lo < 0:
                lo, hi = lo + count, hi + count
            spans = [(lo, min(hi, count))] + ([(0, hi - count)] if hi > count else [])
        else:
            spans = [(max(lo, 0), min(hi, count))]
        c_sq = rho * rho - circle.radius**2
        for start, stop in spans:
            if stop <= start:
                continue
            u = self._directions[start:stop]
            b = u @ (fx, fy)  # distance along each beam to the foot of the centre
            t = b - np.sqrt(np.maximum(b * b - c_sq, 0.0))
            np.minimum(ranges[start:stop], t, out=ranges[start:stop])

    def scan(self, pose: VectorLike, obstacles: Sequence[Obstacle]) -> LaserScan:
        """Cast the beams from the planar world pose ``(x, y, yaw)`` of the laser."""
        x, y, yaw = as_vector(pose, 3, "laser pose (x, y, yaw)")
        c, s = math.cos(yaw), math.sin(yaw)
        origin = np.array([x, y])
        ranges = np.full(len(self.angles), _NO_HIT)
        directions: FloatArray | None = None
        for obstacle in obstacles:
            if isinstance(obstacle, Circle):
                self._cast_on_circle(obstacle, x, y, c, s, ranges)
                continue
            if directions is None:
                directions = self._directions @ np.array([[c, s], [-s, c]])
            ranges = np.minimum(ranges, obstacle.ray_distances(origin, directions))
        hit = (ranges >= self.min_range) & (ranges <= self.max_range)
        if self.noise_std > 0.0:
            noisy = ranges + self._rng.normal(0.0, self.noise_std, size=ranges.shape)
            ranges = np.where(hit, np.maximum(noisy, self.min_range), ranges)
        if self.dropout > 0.0:  # echoes lost
            hit = hit & (self._rng.random(len(hit)) >= self.dropout)
        if self.spurious > 0.0:  # echoes from nothing
            ghost = self._rng.random(len(hit)) < self.spurious
            ranges = np.where(
                ghost, self._rng.uniform(self.min_range, self.max_range, len(hit)), ranges
            )
            hit = hit | ghost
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
        jacobian: ``J_d`` over the robot's inputs, where the sensing pipeline computed it (a
            laser on any robot: :class:`~servoqp.sensors.MountedLaser`); ``None`` on the
            paper robot, whose ``J_d`` is eq. (13)'s closed form.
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
    jacobian: FloatArray | None = None
    detected: Literal[True] = field(default=True, init=False)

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
    normal: tuple[float, float]
    curvature: float


def _seen_through(scan: LaserScan, point: FloatArray, margin: float) -> bool:
    """Whether the beams towards ``point`` (laser frame) pass it by more than ``margin``.

    The beam nearest to its direction and its two neighbours: if none returns an echo before
    ``|point| + margin``, the laser sees through the point. A point outside the field of view
    is not seen through.
    """
    angles = scan.angles
    count = len(angles)
    if count < 2:
        return False
    step = float(angles[1] - angles[0])
    bearing = math.atan2(float(point[1]), float(point[0]))
    offset = (bearing - float(angles[0])) % (2.0 * math.pi)
    beam = round(offset / step)
    if scan.full_circle:
        beams = [(beam + k) % count for k in (-1, 0, 1)]
    elif beam > count - 1 + 0.5 or offset > float(angles[-1] - angles[0]) + 0.5 * step:
        return False
    else:
        beams = [b for b in (beam - 1, beam, beam + 1) if 0 <= b < count]
    reach = math.hypot(float(point[0]), float(point[1])) + margin
    return all(not scan.hit[b] or float(scan.ranges[b]) > reach for b in beams)


def _nearest_echo(points: FloatArray, reference: FloatArray) -> _LocalFit:
    """The echo nearest to ``reference`` as the closest point.

    Its distance, the normal from it, no curvature (an edge).
    """
    offsets = reference - points
    nearest = int(np.add.reduce(offsets * offsets, axis=1).argmin())
    return _fit_local(points[nearest : nearest + 1], reference)


def _fit_local(points: FloatArray, reference: FloatArray) -> _LocalFit:
    """Distance from ``reference`` to the curve through ``points``, normal at the foot, curvature.

    Fits ``F(p) = a |p|^2 + b px + c py + e = 0`` by Taubin's method (exact on noise-free
    circles, and a line when ``a = 0``): on data centred at its mean it is the smallest
    eigenvector of a 3x3 symmetric problem. ``F`` is then scaled to Pratt's normalisation
    ``b^2 + c^2 - 4 a e = 1`` and signed so that ``F(reference) > 0``; the distance is then
    ``2F / (1 + sqrt(1 + 4 a F))`` (exact for circles and lines) and the signed curvature ``2a``.
    All the sums come from one moment matrix ``Z^T Z``, ``Z = [x, y, x^2 + y^2, 1]``.
    """
    n = len(points)
    if n == 1:
        ox, oy = reference[0] - points[0, 0], reference[1] - points[0, 1]
        norm = math.hypot(ox, oy)
        return _LocalFit(norm, (ox / norm, oy / norm), 0.0)
    # Coordinates relative to the middle point and scaled, for conditioning.
    origin = points[n // 2]
    shifted = points - origin
    scale = math.sqrt(float(np.add.reduce(shifted * shifted, axis=None)) / n) or 1.0
    u = shifted / scale
    rx, ry = (reference[0] - origin[0]) / scale, (reference[1] - origin[1]) / scale
    if n == 2:
        dx, dy = u[1, 0] - u[0, 0], u[1, 1] - u[0, 1]
        norm = math.hypot(dx, dy)
        a, b, c = 0.0, -dy / norm, dx / norm
        e = -(b * u[0, 0] + c * u[0, 1])
    else:
        Z = np.empty((n, 3))
        Z[:, :2] = u
        Z[:, 2] = np.add.reduce(u * u, axis=1)
        (sxx, sxy, sxz), (_, syy, syz), (_, _, szz) = (Z.T @ Z).tolist()
        sx, sy, sz = np.add.reduce(Z, axis=0).tolist()
        mx, my, mz = sx / n, sy / n, sz / n
        # Centre at the mean: x' = x - mx, z' = |p - m|^2 - mean = z - 2 mx x - 2 my y + k0.
        cxx, cyy, cxy = sxx / n - mx * mx, syy / n - my * my, sxy / n - mx * my
        czz_raw = szz / n - mz * mz
        cxz_raw, cyz_raw = sxz / n - mx * mz, syz / n - my * mz
        cxz = cxz_raw - 2.0 * (mx * cxx + my * cxy)
        cyz = cyz_raw - 2.0 * (mx * cxy + my * cyy)
        czz = (
            czz_raw
            - 4.0 * (mx * cxz_raw + my * cyz_raw)
            + 4.0 * (mx * mx * cxx + 2.0 * mx * my * cxy + my * my * cyy)
        )
        z_mean = cxx + cyy  # mean of |p - m|^2
        # Taubin: minimise sum F_i^2 subject to 4 a^2 z_mean + b^2 + c^2 = 1, with e fixed by
        # the centring; scaling a by k = 2 sqrt(z_mean) makes the problem symmetric.
        k = 2.0 * math.sqrt(z_mean)
        a, b, c = _smallest_eigenvector(
            [[czz / (k * k), cxz / k, cyz / k], [cxz / k, cxx, cxy], [cyz / k, cxy, cyy]]
        )
        a /= k
        # Back from the centred coordinates: F = a |p - m|^2 + b (x - mx) + c (y - my) - a z_mean.
        e = a * (mx * mx + my * my - z_mean) - b * mx - c * my
        b, c = b - 2.0 * a * mx, c - 2.0 * a * my
        pratt = b * b + c * c - 4.0 * a * e
        root = math.sqrt(pratt)
        a, b, c, e = a / root, b / root, c / root, e / root
    F = a * (rx * rx + ry * ry) + b * rx + c * ry + e
    if F < 0.0:
        a, b, c, e, F = -a, -b, -c, -e, -F
    distance = 2.0 * F / (1.0 + math.sqrt(max(1.0 + 4.0 * a * F, 0.0)))
    gx, gy = 2.0 * a * rx + b, 2.0 * a * ry + c
    norm = math.hypot(gx, gy)
    return _LocalFit(distance * scale, (gx / norm, gy / norm), 2.0 * a / scale)


def _smallest_eigenvector(M: FloatArray | list[list[float]]) -> tuple[float, float, float]:
    """Unit eigenvector of the smallest eigenvalue of a symmetric positive semi-definite 3x3.

    Closed form: the eigenvalue by the trigonometric solution of the characteristic cubic, the
    vector as the largest cross product of two rows of ``M - lambda I`` (the eigenvalue must be
    simple, which it is for three or more distinct points).
    """
    rows = M.tolist() if isinstance(M, np.ndarray) else M
    (m00, m01, m02), (_, m11, m12), (_, _, m22) = rows
    off = m01 * m01 + m02 * m02 + m12 * m12
    mean = (m00 + m11 + m22) / 3.0
    d0, d1, d2 = m00 - mean, m11 - mean, m22 - mean
    spread = math.sqrt((d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * off) / 6.0)
    if spread == 0.0:
        return (1.0, 0.0, 0.0)
    det = (
        d0 * (d1 * d2 - m12 * m12) - m01 * (m01 * d2 - m12 * m02) + m02 * (m01 * m12 - d1 * m02)
    ) / spread**3
    phi = math.acos(min(max(0.5 * det, -1.0), 1.0)) / 3.0
    lam = mean + 2.0 * spread * math.cos(phi + 2.0 * math.pi / 3.0)
    r0 = (m00 - lam, m01, m02)
    r1 = (m01, m11 - lam, m12)
    r2 = (m02, m12, m22 - lam)
    best, size = (1.0, 0.0, 0.0), -1.0
    for a, b in ((r0, r1), (r0, r2), (r1, r2)):
        v = (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])
        n = v[0] * v[0] + v[1] * v[1] + v[2] * v[2]
        if n > size:
            best, size = v, n
    norm = math.sqrt(size)
    return (best[0] / norm, best[1] / norm, best[2] / norm)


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
        self._laser_references: dict[tuple[float, float], FloatArray] = {}

    def echoes_in_base(self, scan: LaserScan) -> FloatArray:
        """``(k, 2)`` echoes of ``scan`` in ``F_M``, m, in beam order."""
        return np.asarray(scan.points() @ self._rotation.T + self._translation)

    def _neighbourhood(self, scan: LaserScan, beam: int) -> FloatArray:
        """The echoes around ``beam`` that the local fit uses, in the laser frame, beam order.

        The run of consecutive beams that return an echo within ``window`` of the echo of
        ``beam`` (on a full-circle scan the last and first beams are neighbours). When that
        run holds fewer than 3 echoes, the nearest consecutive echoes make it up to 3. Two
        obstacles closer to each other than ``window`` are seen as one.
        """
        count = len(scan.angles)
        r_k = float(scan.ranges[beam])
        spacing = max(r_k * float(scan.angles[1] - scan.angles[0]), 1e-6)
        # Echoes within the window are at most window / (r res) beams apart (normal incidence).
        half = min(int(self.window / spacing) + 3, (count - 1) // 2)
        lo, hi = beam - half, beam + half + 1
        if scan.full_circle and (lo < 0 or hi > count):
            index = np.arange(lo, hi) % count
            ranges, directions, hit = scan.ranges[index], scan.directions[index], scan.hit[index]
            centre = half
        else:
            lo, hi = max(lo, 0), min(hi, count)
            ranges, directions, hit = scan.ranges[lo:hi], scan.directions[lo:hi], scan.hit[lo:hi]
            centre = beam - lo
        points = ranges[:, None] * directions
        around = points - points[centre]
        keep = hit & (np.add.reduce(around * around, axis=1) <= self.window**2)
        lo, hi = _run(keep, centre)
        if hi - lo < 2:
            lo, hi = _run(hit, centre)
            if hi - lo >= 2:
                lo, hi = max(lo, min(centre - 1, hi - 2)), min(hi, max(centre + 1, lo + 2))
        return np.asarray(points[lo : hi + 1])

    def _laser_reference(self, reference: FloatArray) -> FloatArray:
        """The reference point in the laser frame (cached per point)."""
        key = (float(reference[0]), float(reference[1]))
        laser_ref = self._laser_references.get(key)
        if laser_ref is None:
            laser_ref = self._rotation.T @ (reference - self._translation)
            self._laser_references[key] = laser_ref
        return laser_ref

    def _measurement_at(
        self, scan: LaserScan, beam: int, reference: FloatArray, laser_ref: FloatArray
    ) -> ObstacleMeasurement:
        """``(d, alpha, chi)`` of the obstacle whose echo nearest to ``P`` is on ``beam``."""
        local = self._neighbourhood(scan, beam)
        fit = _fit_local(local, laser_ref)
        # A fit whose foot point lies beyond its echoes, in space the laser sees as free (a few
        # echoes at an obstacle's edge fitted by a wide circle), is false: the nearest echo
        # decides. A foot in a closer obstacle's shadow (an edge continued) is kept.
        nx, ny = fit.normal
        foot = laser_ref - fit.distance * np.array([nx, ny])
        offsets = local - foot
        beyond = float(np.add.reduce(offsets * offsets, axis=1).min()) > self.window**2
        if beyond and _seen_through(scan, foot, self.window):
            fit = _nearest_echo(local, laser_ref)
        c, s = self._cos_yaw, self._sin_yaw
        nx, ny = fit.normal
        nx, ny = c * nx - s * ny, s * nx + c * ny  # into F_M
        tx, ty = -ny, nx  # tau: the normal turned by +90 deg (obstacle on its left)
        side = 1
        if abs(math.atan2(ty, tx)) > 0.5 * math.pi:  # Remark 1: alpha in [-pi/2, pi/2]
            tx, ty, side = -tx, -ty, -1
        d = fit.distance
        return ObstacleMeasurement(
            d=d,
            alpha=math.atan2(ty, tx),
            chi=fit.curvature,
            side=side,
            closest_point=np.array([reference[0] - d * nx, reference[1] - d * ny]),
            normal=np.array([nx, ny]),
            tangent=np.array([tx, ty]),
            reference_point=reference,
            n_points=len(local),
        )

    def measure(
        self, scan: LaserScan, reference_point: VectorLike = (0.0, 0.0)
    ) -> ObstacleReading:
        """The closest obstacle seen by ``scan``, measured from ``reference_point`` (``F_M``, m).

        Returns:
            :class:`ObstacleMeasurement`, or :class:`NoObstacle` when no beam returned an echo.
        """
        reference = as_vector(reference_point, 2, "reference_point", error=SensorConfigError)
        scan = self._clean(scan)
        beams = scan.hit.nonzero()[0]
        if len(beams) == 0:
            return NoObstacle(scan.max_range)
        laser_ref = self._laser_reference(reference)
        # The echo nearest to P: |r u - P|^2 = r (r - 2 u . P) + |P|^2 in the laser frame.
        r = scan.ranges[beams]
        along = scan.directions[beams] @ laser_ref
        beam = int(beams[(r * (r - 2.0 * along)).argmin()])
        return self._measurement_at(scan, beam, reference, laser_ref)

    def _segments(self, scan: LaserScan, beams: np.ndarray) -> list[np.ndarray]:
        """The runs of the echoes of ``beams``, one per obstacle.

        Consecutive echoes belong to one obstacle while at most :data:`MISSING_BEAMS` beams
        without an echo lie between them and they are at most ``2 window`` apart; on a
        full-circle scan the last and first beams are neighbours. Each run is the positions of
        its beams in ``beams``.
        """
        r = scan.ranges[beams]
        points = r[:, None] * scan.directions[beams]
        steps = np.diff(points, axis=0)
        gap = 2.0 * self.window
        breaks = (
            (np.diff(beams) > 1 + MISSING_BEAMS) | (np.add.reduce(steps * steps, axis=1) > gap**2)
        ).nonzero()[0]
        starts = np.concatenate(([0], breaks + 1))
        stops = np.concatenate((breaks + 1, [len(beams)]))
        segments = [np.arange(a, b) for a, b in zip(starts, stops, strict=True)]
        wraps = (
            scan.full_circle
            and len(segments) > 1
            and beams[0] == 0
            and beams[-1] == len(scan.angles) - 1
            and float(np.add.reduce((points[0] - points[-1]) ** 2)) <= gap**2
        )
        if wraps:
            segments[0] = np.concatenate((segments.pop(), segments[0]))
        return segments

    def _clean(self, scan: LaserScan) -> LaserScan:
        """``scan`` without the echoes that are no obstacle (with ``min_echoes`` above 1).

        Left out: a spike, an echo farther than :data:`SPIKE_GAP` from both its neighbours
        while they are closer to each other (a spurious echo in front of an obstacle, which
        a surface does not give); then the runs of :meth:`_segments` shorter than
        ``min_echoes``. A scan with none of them is returned as it is.
        """
        if self.min_echoes <= 1:
            return scan
        beams = scan.hit.nonzero()[0]
        if len(beams) == 0:
            return scan
        points = scan.ranges[beams, None] * scan.directions[beams]
        drop = np.zeros(len(beams), dtype=bool)
        if len(beams) >= 3:
            apart = np.linalg.norm(np.diff(points, axis=0), axis=1)  # from each echo to the next
            across = np.linalg.norm(points[2:] - points[:-2], axis=1)
            nearest = np.minimum(apart[:-1], apart[1:])
            drop[1:-1] = (nearest > SPIKE_GAP) & (across < nearest)
        kept = beams[~drop]
        for segment in self._segments(scan, kept):
            if len(segment) < self.min_echoes:
                drop[np.searchsorted(beams, kept[segment])] = True
        if not drop.any():
            return scan
        hit = scan.hit.copy()
        hit[beams[drop]] = False
        ranges = scan.ranges.copy()
        ranges[beams[drop]] = scan.max_range
        return replace(scan, hit=hit, ranges=ranges)

    def measure_all(
        self, scan: LaserScan, reference_point: VectorLike = (0.0, 0.0)
    ) -> list[ObstacleMeasurement]:
        """Every obstacle seen by ``scan``, closest first, each measured like :meth:`measure`.

        The obstacles are the runs of :meth:`_segments` (so no local fit straddles two
        obstacles) of the scan without the echoes that are no obstacle (:meth:`_clean`).
        """
        reference = as_vector(reference_point, 2, "reference_point", error=SensorConfigError)
        scan = self._clean(scan)
        beams = scan.hit.nonzero()[0]
        if len(beams) == 0:
            return []
        laser_ref = self._laser_reference(reference)
        r = scan.ranges[beams]
        segments = self._segments(scan, beams)
        square = r * (r - 2.0 * (scan.directions[beams] @ laser_ref))
        found = []
        for segment in segments:
            beam = int(beams[segment[int(square[segment].argmin())]])
            found.append(self._measurement_at(scan, beam, reference, laser_ref))
        return sorted(found, key=lambda m: m.d)


def _run(keep: np.ndarray, centre: int) -> tuple[int, int]:
    """First and last positions of the run of kept positions around ``centre``."""
    left = (~keep[:centre]).nonzero()[0]
    right = (~keep[centre:]).nonzero()[0]
    lo = int(left[-1]) + 1 if len(left) else 0
    hi = centre + int(right[0]) - 1 if len(right) else len(keep) - 1
    return lo, hi
