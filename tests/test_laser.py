"""Laser range finder: ray casting, and (d, alpha, chi) extracted from the scan alone."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.exceptions import SensorConfigError
from servoqp.sensors import (
    Circle,
    ConvexPolygon,
    LaserScanner,
    NoObstacle,
    ObstacleExtractor,
    ObstacleMeasurement,
    _kernels,
)

RESOLUTION = math.radians(0.5)


def wrap(angle):
    return math.remainder(angle, 2 * math.pi)


def analytic_tangent(reference_world, heading, center):
    """alpha and side for the closest point of a circle, by Remark 1's orientation."""
    n = (reference_world - center) / np.linalg.norm(reference_world - center)
    alpha = wrap(math.atan2(n[0], -n[1]) - heading)  # tau = n turned by +90 deg
    if abs(alpha) > math.pi / 2:
        return wrap(alpha + math.pi), -1
    return alpha, 1


def measure(scanner, laser_pose, obstacles, reference=(0.0, 0.0), **kwargs):
    """Laser at the base's origin (laser_mount zero), so the base frame is the laser frame."""
    return ObstacleExtractor(**kwargs).measure(scanner.scan(laser_pose, obstacles), reference)


@pytest.mark.parametrize(
    ("R", "D"), [(0.5, 2.0), (0.5, 6.0), (1.0, 3.0), (1.0, 8.0), (2.0, 5.0), (3.0, 9.0)]
)
@pytest.mark.parametrize("bearing", [0.0, 0.7, -2.0, math.pi])
def test_circle_distance_curvature_and_tangent(R, D, bearing):
    heading = 0.4
    scanner = LaserScanner(resolution=RESOLUTION, max_range=12.0)
    center = D * np.array([math.cos(bearing), math.sin(bearing)])
    m = measure(scanner, [0.0, 0.0, heading], [Circle(center, R)])
    assert isinstance(m, ObstacleMeasurement)
    # One ray of resolution: the nearest echo is within half a ray of the closest point; on a
    # circle that costs at most D (D - R) (res/2)^2 / (2R) of distance.
    assert abs(m.d - (D - R)) <= D * (D - R) * (RESOLUTION / 2) ** 2 / (2 * R)
    assert m.chi == pytest.approx(1.0 / R, rel=0.05)
    alpha, side = analytic_tangent(np.zeros(2), heading, center)
    assert m.alpha == pytest.approx(alpha, abs=1e-6)
    assert m.side == side
    assert -math.pi / 2 <= m.alpha <= math.pi / 2


def test_nearest_echo_alone_would_use_the_whole_resolution_bound():
    """The bound above is not vacuous: the raw nearest echo does err by up to it."""
    R, D = 0.5, 6.0
    scanner = LaserScanner(resolution=RESOLUTION)
    errors = []
    for bearing in np.linspace(0.0, RESOLUTION, 11):
        scan = scanner.scan(
            [0.0, 0.0, 0.0], [Circle(D * np.array([math.cos(bearing), math.sin(bearing)]), R)]
        )
        errors.append(scan.ranges[scan.hit].min() - (D - R))
    bound = D * (D - R) * (RESOLUTION / 2) ** 2 / (2 * R)
    assert 0.5 * bound < max(errors) <= 1.01 * bound


def test_distance_from_another_point_of_the_base():
    """d from O0 ahead of the laser, not from the laser itself."""
    scanner = LaserScanner(resolution=RESOLUTION)
    mount = (0.36, 0.0, 0.0)
    reference = np.array([0.30, 0.0])
    base = np.array([1.0, -2.0, 0.3])
    center = np.array([3.0, 0.5])
    c, s = math.cos(base[2]), math.sin(base[2])
    laser_world = base[:2] + np.array([[c, -s], [s, c]]) @ mount[:2]
    scan = scanner.scan([*laser_world, base[2]], [Circle(center, 1.0)])
    m = ObstacleExtractor(laser_mount=mount).measure(scan, reference)
    reference_world = base[:2] + np.array([[c, -s], [s, c]]) @ reference
    assert m.d == pytest.approx(np.linalg.norm(reference_world - center) - 1.0, abs=1e-9)
    alpha, side = analytic_tangent(reference_world, base[2], center)
    assert m.alpha == pytest.approx(alpha, abs=1e-9)
    assert m.side == side
    np.testing.assert_allclose(m.closest_point + m.d * m.normal, reference, atol=1e-12)


def test_polygon_edge_has_zero_curvature():
    scanner = LaserScanner(resolution=RESOLUTION)
    box = ConvexPolygon([[2.0, -1.0], [3.0, -1.0], [3.0, 1.5], [2.0, 1.5]])
    m = measure(scanner, [0.0, 0.2, 0.3], [box])
    assert abs(m.chi) < 1e-6
    assert m.d == pytest.approx(2.0, abs=1e-9)
    # The face x = 2 runs along world y; seen from a base heading 0.3 rad, tau is at pi/2 - 0.3.
    assert m.alpha == pytest.approx(math.pi / 2 - 0.3, abs=1e-9)


def test_nothing_in_range_is_an_explicit_no_obstacle():
    scanner = LaserScanner(max_range=5.0)
    reading = measure(scanner, [0.0, 0.0, 0.0], [Circle([20.0, 0.0], 1.0)])
    assert isinstance(reading, NoObstacle)
    assert reading.detected is False
    assert reading.d == math.inf
    assert not math.isnan(reading.d)
    assert isinstance(measure(scanner, [0, 0, 0], []), NoObstacle)


def test_limited_field_of_view_does_not_see_behind():
    scanner = LaserScanner(fov=math.radians(180), resolution=RESOLUTION)
    assert scanner.angles[0] == pytest.approx(-math.pi / 2)
    assert scanner.angles[-1] == pytest.approx(math.pi / 2)
    assert isinstance(measure(scanner, [0, 0, 0], [Circle([-3.0, 0.0], 1.0)]), NoObstacle)
    assert isinstance(
        measure(scanner, [0, 0, math.pi], [Circle([-3.0, 0.0], 1.0)]), ObstacleMeasurement
    )


def test_the_nearer_obstacle_is_measured_and_occludes():
    scanner = LaserScanner(resolution=RESOLUTION)
    near, far = Circle([2.0, 0.0], 0.5), Circle([5.0, 0.0], 1.0)
    scan = scanner.scan([0.0, 0.0, 0.0], [far, near])
    assert scan.ranges[np.argmin(np.abs(scan.angles))] == pytest.approx(1.5)
    m = ObstacleExtractor().measure(scan)
    assert m.d == pytest.approx(1.5, abs=1e-9)
    assert m.chi == pytest.approx(2.0, rel=1e-6)


def test_closest_point_across_the_seam_of_a_full_scan():
    """An obstacle right behind the laser straddles the first and last beams."""
    scanner = LaserScanner(resolution=RESOLUTION)
    m = measure(scanner, [0.0, 0.0, 0.0], [Circle([-3.0, 0.0], 1.0)])
    assert m.d == pytest.approx(2.0, abs=1e-9)
    assert m.chi == pytest.approx(1.0, rel=1e-6)
    assert m.n_points > 10


def test_circle_ray_casting_is_exact():
    circle = Circle([3.0, 0.0], 1.0)
    directions = np.array([[1.0, 0.0], [0.0, 1.0], [math.cos(0.2), math.sin(0.2)]])
    t = circle.ray_distances(np.zeros(2), directions)
    expected = 3 * math.cos(0.2) - math.sqrt(1 - (3 * math.sin(0.2)) ** 2)
    np.testing.assert_allclose(t, [2.0, math.inf, expected])


def test_polygon_distance_and_ray_casting():
    square = ConvexPolygon([[1, 1], [1, -1], [-1, -1], [-1, 1]])  # clockwise, reversed
    assert square.distance([3.0, 0.0]) == pytest.approx(2.0)
    assert square.distance([2.0, 2.0]) == pytest.approx(math.sqrt(2))
    assert square.distance([0.5, 0.0]) == pytest.approx(-0.5)
    t = square.ray_distances(np.array([-5.0, 0.0]), np.array([[1.0, 0.0], [-1.0, 0.0]]))
    np.testing.assert_allclose(t, [4.0, math.inf])


class TestNoise:
    def test_seeded_noise_is_reproducible(self):
        scans = [
            LaserScanner(noise_std=0.01, seed=7).scan([0, 0, 0], [Circle([3, 0], 1)])
            for _ in range(2)
        ]
        np.testing.assert_array_equal(scans[0].ranges, scans[1].ranges)
        other = LaserScanner(noise_std=0.01, seed=8).scan([0, 0, 0], [Circle([3, 0], 1)])
        assert not np.array_equal(scans[0].ranges, other.ranges)

    def test_noisy_measurement_stays_close(self):
        """2 mm range noise, R = 0.5 m at 1.5 m: d within 3 mm, chi within 10 % (median 5 %)."""
        scanner = LaserScanner(resolution=RESOLUTION, noise_std=0.002, seed=1)
        readings = [measure(scanner, [0, 0, 0], [Circle([2.0, 0.0], 0.5)]) for _ in range(50)]
        d_error = np.array([r.d - 1.5 for r in readings])
        chi_error = np.array([r.chi * 0.5 - 1.0 for r in readings])
        assert np.max(np.abs(d_error)) < 0.003
        assert np.median(np.abs(chi_error)) < 0.05
        assert np.max(np.abs(chi_error)) < 0.10


class TestDistanceJacobian:
    """J_d = sigma [sin alpha, -Dx cos alpha, 0, 0] for d measured from O0 (eq. (13))."""

    @pytest.mark.parametrize(
        "center", [[2.0, 1.6], [2.0, -1.6], [1.0, 2.5], [-1.5, -2.0], [3.5, 0.3]]
    )
    def test_against_finite_differences_of_the_true_distance(self, robot, center, shape):
        circle = Circle(center, 0.8)
        Dx = shape.paper_parameters()["Dx"]
        extractor = ObstacleExtractor(laser_mount=shape.parameters.laser_mount)
        scanner = LaserScanner(resolution=RESOLUTION)
        rng = np.random.default_rng(30)
        for q in np.column_stack(
            (
                rng.uniform(-0.3, 0.3, (6, 2)),
                rng.uniform(-1, 1, 6),
                rng.uniform(1, 2, 6),
                np.zeros(6),
            )
        ):
            q = shape.configuration(q)
            m = extractor.measure(scanner.scan(shape.laser_pose(q), [circle]), (Dx, 0.0))
            assert m.d == pytest.approx(circle.distance(shape.arm_base_position(q)), abs=1e-8)
            J_d = m.distance_jacobian()
            np.testing.assert_allclose(
                J_d, m.side * np.array([math.sin(m.alpha), -Dx * math.cos(m.alpha), 0, 0])
            )
            for u in np.eye(4):
                plus = circle.distance(shape.arm_base_position(robot.integrate(q, u, 1e-6)))
                minus = circle.distance(shape.arm_base_position(robot.integrate(q, u, -1e-6)))
                assert J_d @ u == pytest.approx((plus - minus) / 2e-6, abs=1e-6)

    def test_both_sides_occur(self, robot, shape):
        Dx = shape.paper_parameters()["Dx"]
        extractor = ObstacleExtractor(laser_mount=shape.parameters.laser_mount)
        q = shape.home()
        sides = set()
        for center in ([2.0, 1.6], [2.0, -1.6]):
            m = extractor.measure(
                LaserScanner().scan(shape.laser_pose(q), [Circle(center, 0.8)]), (Dx, 0.0)
            )
            sides.add(m.side)
        assert sides == {-1, 1}

    def test_from_m_only_v_moves_d(self):
        m = measure(LaserScanner(), [0, 0, 0], [Circle([2.0, 1.0], 0.5)])
        J_d = m.distance_jacobian()
        assert J_d[1:] == pytest.approx([0.0, 0.0, 0.0])
        assert J_d[0] == pytest.approx(m.side * math.sin(m.alpha))


@pytest.mark.parametrize(
    ("factory", "message"),
    [
        (lambda: Circle([0, 0], -1.0), "Circle.radius must be a positive number"),
        (lambda: Circle([0, math.nan], 1.0), "Circle.center holds NaN"),
        (lambda: ConvexPolygon([[0, 0], [1, 0]]), "at least 3 vertices"),
        (lambda: ConvexPolygon([[0, 0], [2, 0], [1, 0.2], [1, 2]]), "convex polygon"),
        (lambda: LaserScanner(fov=7.0), "at most 2 pi rad"),
        (lambda: LaserScanner(resolution=0.0), "resolution must be a positive number"),
        (lambda: LaserScanner(min_range=5.0, max_range=2.0), "must be below max_range"),
        (lambda: LaserScanner(noise_std=-0.1), "noise_std must be a number >= 0"),
        (lambda: ObstacleExtractor(window=0.0), "window must be a positive number"),
    ],
)
def test_bad_sensor_parameters(factory, message):
    with pytest.raises(SensorConfigError, match=message):
        factory()


def test_a_rotated_and_offset_laser_mount():
    """Echoes go through the mount pose: the result is the base-frame truth."""
    mount = np.array([0.2, 0.1, 0.5])
    base = np.array([1.0, 1.0, -0.4])
    c, s = math.cos(base[2]), math.sin(base[2])
    laser_world = base[:2] + np.array([[c, -s], [s, c]]) @ mount[:2]
    center = np.array([3.0, 2.5])
    scan = LaserScanner().scan([*laser_world, base[2] + mount[2]], [Circle(center, 0.7)])
    m = ObstacleExtractor(laser_mount=mount).measure(scan, (0.0, 0.0))
    assert m.d == pytest.approx(np.linalg.norm(base[:2] - center) - 0.7, abs=1e-9)
    alpha, side = analytic_tangent(base[:2], base[2], center)
    assert m.alpha == pytest.approx(alpha, abs=1e-9)
    assert m.side == side


def test_robot_laser_mount_matches_the_urdf(robot, shape):
    assert shape.parameters.laser_mount == pytest.approx((0.42, 0.0, 0.0), abs=1e-12)


def test_sector_casting_on_circles_matches_casting_every_beam():
    """The scanner casts only the beams of a circle's sector; Circle.ray_distances casts all."""
    rng = np.random.default_rng(41)
    for fov in (2 * math.pi, math.radians(270), math.radians(90)):
        scanner = LaserScanner(fov=fov, resolution=math.radians(0.7), max_range=50.0)
        for _ in range(40):
            pose = rng.uniform([-3, -3, -math.pi], [3, 3, math.pi])
            circles = [Circle(rng.uniform(-6, 6, 2), rng.uniform(0.1, 2.0)) for _ in range(3)]
            circles = [c for c in circles if c.distance(pose[:2]) > 0.05]
            scan = scanner.scan(pose, circles)
            directions = scanner.scan(pose, []).directions
            c, s = math.cos(pose[2]), math.sin(pose[2])
            world = directions @ np.array([[c, s], [-s, c]])
            expected = np.full(len(world), math.inf)
            for circle in circles:
                expected = np.minimum(expected, circle.ray_distances(pose[:2], world))
            hit = expected <= scanner.max_range
            np.testing.assert_array_equal(scan.hit, hit)
            np.testing.assert_allclose(scan.ranges[hit], expected[hit], atol=1e-9)


def _numpy_ray_distances(start, edge, origin, directions):
    """The segments' ray casting as numpy's elementwise statements compute it."""
    w = start - origin
    u = directions[:, None, :]
    denom = u[..., 0] * edge[:, 1] - u[..., 1] * edge[:, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[:, 0] * edge[:, 1] - w[:, 1] * edge[:, 0]) / denom
        s = (w[:, 0] * u[..., 1] - w[:, 1] * u[..., 0]) / denom
    valid = (np.abs(denom) > 1e-12) & (t >= 0.0) & (s >= 0.0) & (s <= 1.0)
    return np.where(valid, t, np.inf).min(axis=1)


def test_compiled_segment_casting_is_numpys_to_the_bit():
    """The compiled ray casting on polygons' edges against numpy's statements: every range
    bitwise, on random polygons about the laser, rays along an edge (``denom`` 0) and through
    corners included."""
    rng = np.random.default_rng(47)
    angles = np.radians(np.arange(-180.0, 180.0, 0.5))
    directions = np.column_stack((np.cos(angles), np.sin(angles)))
    for trial in range(300):
        origin = rng.uniform(-2, 2, 2)
        corners = rng.uniform(-8, 8, (rng.integers(1, 7), 2))
        if trial % 3 == 0:  # corners on the beams: rays through corners and along edges
            radius = rng.uniform(0.5, 5.0, len(corners))
            picked = angles[rng.integers(0, len(angles), len(corners))]
            corners = origin + radius[:, None] * np.column_stack((np.cos(picked), np.sin(picked)))
        start = np.ascontiguousarray(corners)
        edge = np.roll(corners, -1, axis=0) - corners
        got = _kernels.cast_segments(start, edge, float(origin[0]), float(origin[1]), directions)
        np.testing.assert_array_equal(got, _numpy_ray_distances(start, edge, origin, directions))


def test_polygons_cast_together_as_each_alone():
    """The scanner casts every polygon's edges in one pass: each beam's range is the least of
    each polygon's own ``ray_distances``, to the bit (noise-free, one polygon inside another's
    shadow, overlapping ones, a beam grazing a corner)."""
    rng = np.random.default_rng(43)
    scanner = LaserScanner(resolution=math.radians(0.5), max_range=30.0)
    for _ in range(40):
        pose = rng.uniform([-1, -1, -math.pi], [1, 1, math.pi])
        polygons = []
        for _ in range(rng.integers(1, 5)):
            centre, half = rng.uniform(-6, 6, 2), rng.uniform(0.1, 1.5, 2)
            box = centre + half * np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]])
            if min(np.abs(box - pose[:2]).max(axis=1)) > 0.1 and np.any(
                np.abs(centre - pose[:2]) > half + 0.05
            ):
                polygons.append(ConvexPolygon(box))
        polygons.append(ConvexPolygon([[2.0, 2.0], [3.0, 2.0], [2.5, 3.0]]))
        scan = scanner.scan(pose, polygons)
        c, s = math.cos(pose[2]), math.sin(pose[2])
        world = scan.directions @ np.array([[c, s], [-s, c]])
        each = np.min([p.ray_distances(pose[:2], world) for p in polygons], axis=0)
        hit = each <= scanner.max_range
        np.testing.assert_array_equal(scan.hit, hit)
        np.testing.assert_array_equal(scan.ranges[hit], each[hit])


class TestEveryObstacle:
    def test_each_visible_obstacle_is_measured_closest_first(self):
        scanner = LaserScanner(resolution=RESOLUTION)
        obstacles = [
            Circle([2.0, 0.0], 0.5),
            Circle([0.0, 3.0], 0.3),
            Circle([-2.0, -2.0], 0.4),
            ConvexPolygon([[4, -1], [5, -1], [5, 1], [4, 1]]),  # hidden behind the first circle
            # Above the second circle, whose shadow cuts it in two pieces: the scan alone sees two.
            ConvexPolygon([[-1, 4], [1, 4], [1, 5], [-1, 5]]),
        ]
        found = ObstacleExtractor().measure_all(scanner.scan([0, 0, 0], obstacles), (0.0, 0.0))
        distances = [m.d for m in found]
        assert distances == sorted(distances)
        np.testing.assert_allclose(distances[:3], [1.5, math.hypot(2, 2) - 0.4, 2.7], atol=1e-9)
        assert len(found) == 5
        for piece in found[3:]:
            # Each piece is fitted by the line of the edge y = 4: its distance is the polygon's
            # own (4 m), although the nearest point of the edge lies in the circle's shadow.
            assert piece.d == pytest.approx(4.0, abs=1e-9)
            assert abs(piece.chi) < 1e-6
        assert found[0].d == ObstacleExtractor().measure(scanner.scan([0, 0, 0], obstacles)).d

    def test_an_obstacle_across_the_seam_is_one(self):
        scanner = LaserScanner(resolution=RESOLUTION)
        found = ObstacleExtractor().measure_all(
            scanner.scan([0, 0, 0], [Circle([-3.0, 0.0], 1.0)])
        )
        assert len(found) == 1
        assert found[0].d == pytest.approx(2.0, abs=1e-9)

    def test_nothing_in_range(self):
        assert (
            ObstacleExtractor().measure_all(
                LaserScanner(max_range=2.0).scan([0, 0, 0], [Circle([5, 0], 1)])
            )
            == []
        )


def test_no_obstacle_is_measured_nearer_than_any_obstacle_is():
    """A regression (TIAGo's base laser among three cylinders): three echoes at a cylinder's
    silhouette, split from it at grazing incidence, were fitted by a wide circle whose foot
    point lay in free space next to the robot (d = 0.26 m, the nearest surface being 0.56 m
    away). A foot point the laser sees through gives way to the nearest echo."""
    obstacles = [Circle([1.6, 0.15], 0.25), Circle([2.6, 1.05], 0.2), Circle([2.7, -0.75], 0.25)]
    centre = np.array([0.804, -0.001])
    nearest = min(float(np.linalg.norm(centre - o.center)) - o.radius for o in obstacles)
    scanner = LaserScanner(max_range=5.0)
    for yaw in np.radians(np.linspace(0.0, 0.4, 9)):
        laser = centre + 0.2 * np.array([math.cos(yaw), math.sin(yaw)])
        scan = scanner.scan([*laser, yaw], obstacles)
        found = ObstacleExtractor().measure_all(scan, (-0.2, 0.0))  # from the base's centre
        assert min(m.d for m in found) >= nearest - 1e-9
