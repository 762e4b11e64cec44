"""The laser's compiled loops: their arithmetic against Python's and numpy's, and the fit against
an independent least-squares fit."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.sensors import Circle, LaserScanner, ObstacleExtractor
from servoqp.sensors import _kernels as kernels


def test_hypot_is_pythons_to_the_last_bit():
    rng = np.random.default_rng(50)
    pairs = rng.normal(size=(20000, 2)) * 10.0 ** rng.uniform(-12, 12, (20000, 1))
    special = [(0.0, 0.0), (0.0, -3.0), (math.inf, 1.0), (1.0, -math.inf), (5e-324, 1e-320)]
    for x, y in [*pairs.tolist(), *special]:
        assert kernels.hypot(x, y) == math.hypot(x, y), (x, y)
    assert math.isnan(kernels.hypot(math.nan, 1.0))


@pytest.mark.parametrize("n", [0, 1, 7, 8, 9, 16, 127, 128, 129, 255, 256, 257, 1000])
def test_pairwise_sum_is_numpys_to_the_last_bit(n):
    rng = np.random.default_rng(n)
    values = rng.normal(size=n) * 10.0 ** rng.uniform(-8, 8, n)
    assert kernels.pairwise_sum(values) == np.add.reduce(values)


def test_the_obstacles_within_reach_are_pythons_nearest_first():
    """The rows nearer than the reach and the nearest (numpy's ``argmin``), in Python's stable
    ``sorted`` by ``d``: what the laser's every-obstacle measurement keeps, ties included."""
    rng = np.random.default_rng(60)
    for _ in range(2000):
        n = int(rng.integers(0, 8))
        rows = np.column_stack((rng.choice([0.5, 0.7, 1.0, 1.5, 3.0], n), rng.normal(size=(n, 2))))
        reach = float(rng.choice([0.4, 0.8, 2.0, math.inf]))
        expected = rows
        if n:
            near = rows[:, 0] < reach
            near[int(np.argmin(rows[:, 0]))] = True
            expected = rows[near]
        expected = np.array(sorted(expected.tolist(), key=lambda row: row[0])).reshape(-1, 3)
        assert np.array_equal(kernels.nearest_first(rows, reach), expected)


def test_closed_form_smallest_eigenvector_matches_eigh():
    rng = np.random.default_rng(40)
    for _ in range(500):
        A = rng.normal(size=(6, 3)) * rng.uniform(0.01, 10, 3)
        M = A.T @ A
        values, vectors = np.linalg.eigh(M)
        v = np.array(kernels.smallest_eigenvector(*M[np.triu_indices(3)]))
        assert abs(abs(v @ vectors[:, 0]) - 1.0) < 1e-8
        np.testing.assert_allclose(M @ v, values[0] * v, atol=1e-9 * values[-1])


def taubin_reference(points, reference):
    """Taubin's circle through ``points`` by a generalised eigenproblem (numpy), then the
    distance from ``reference`` along the normal: an independent implementation."""
    centre = points.mean(axis=0)
    u = points - centre
    z = np.einsum("ij,ij->i", u, u)
    Z = np.column_stack((z - z.mean(), u))
    # minimise |Z w|^2 subject to w^T N w = 1, N = diag(4 mean z, 1, 1).
    N = np.diag([4.0 * z.mean(), 1.0, 1.0])
    values, vectors = np.linalg.eig(np.linalg.solve(N, Z.T @ Z))
    a, b, c = np.real(vectors[:, np.argmin(np.real(values))])
    if abs(a) < 1e-14:  # a line
        normal = np.array([b, c]) / math.hypot(b, c)
        distance = float((reference - centre) @ normal)
        return abs(distance), math.copysign(1.0, distance) * normal, 0.0
    circle_centre = centre - np.array([b, c]) / (2.0 * a)
    radius = math.sqrt((b * b + c * c) / (4.0 * a * a) + z.mean())
    away = reference - circle_centre
    rho = float(np.linalg.norm(away))
    if rho > radius:  # outside: a convex obstacle
        return rho - radius, away / rho, 1.0 / radius
    return radius - rho, -away / rho, -1.0 / radius


def test_fit_matches_an_independent_taubin_fit_on_noisy_arcs():
    rng = np.random.default_rng(51)
    for _ in range(300):
        radius = rng.uniform(0.1, 3.0)
        start, span = rng.uniform(-math.pi, math.pi), rng.uniform(0.2, 1.5)
        n = int(rng.integers(3, 400))  # beyond 256 points too (a surface a few cm away)
        angles = start + span * np.sort(rng.uniform(size=n))
        points = radius * np.column_stack((np.cos(angles), np.sin(angles)))
        points += rng.normal(0.0, 0.002 * radius, points.shape)
        middle = start + 0.5 * span
        reference = (radius + rng.uniform(0.2, 2.0)) * np.array(
            [math.cos(middle), math.sin(middle)]
        )
        d, nx, ny, chi = kernels.fit_local(points[:, 0].copy(), points[:, 1].copy(), *reference)
        d_ref, n_ref, chi_ref = taubin_reference(points, reference)
        assert d == pytest.approx(d_ref, rel=1e-8, abs=1e-10)
        np.testing.assert_allclose((nx, ny), n_ref, atol=1e-8)
        assert chi == pytest.approx(chi_ref, rel=1e-7, abs=1e-9)


def test_a_circle_a_few_centimetres_away_is_fitted_exactly():
    """Hundreds of echoes in the window (the scanner's 0.25 deg at 5 cm): the exact circle."""
    scanner = LaserScanner(resolution=math.radians(0.25), max_range=5.0, min_range=0.0)
    circle = Circle((0.35, 0.0), 0.3)
    scan = scanner.scan((0.0, 0.0, 0.0), [circle])
    measurement = ObstacleExtractor(window=0.25).measure(scan, (0.0, 0.0))
    assert measurement.n_points > 256
    assert measurement.d == pytest.approx(0.05, abs=1e-9)
    assert measurement.chi == pytest.approx(1.0 / 0.3, rel=1e-6)


def test_the_projection_is_the_matrix_product_to_the_last_bit():
    """``p_c = (p - t) @ R`` as numpy computes it; ``s = (X/Z, Y/Z)``; in the image or not."""
    from servoqp.sensors.camera import Camera

    camera, rng = Camera(), np.random.default_rng(52)
    for _ in range(500):
        pose = np.eye(4)
        pose[:3, :3] = np.linalg.qr(rng.normal(size=(3, 3)))[0]
        pose[:3, 3] = rng.normal(size=3) * 3.0
        points = rng.normal(size=(4, 3)) * 3.0
        projection = camera.project(pose, points)
        p_c = (points - pose[:3, 3]) @ pose[:3, :3]
        assert np.array_equal(projection.depths, p_c[:, 2])
        assert np.array_equal(projection.s, (p_c[:, :2] / p_c[:, 2:]).ravel())
        x_min, x_max, y_min, y_max = camera.intrinsics.bounds
        xy = projection.s.reshape(-1, 2)
        inside = (
            (x_min <= xy[:, 0]) & (xy[:, 0] <= x_max) & (y_min <= xy[:, 1]) & (xy[:, 1] <= y_max)
        )
        assert np.array_equal(projection.in_image, (p_c[:, 2] > 0.0) & inside)
        assert np.array_equal(
            projection.in_image, projection.in_front & camera.intrinsics.in_image(projection.s)
        )


@pytest.mark.parametrize("reduced", [True, False])
def test_the_field_of_view_rows_are_the_matrix_product_to_the_last_bit(reduced):
    """``G = [L J; -L J]`` and ``h = [high - gain s; gain s - low]`` as numpy computes them, on
    one to six points, two to twenty inputs, Jacobians of either memory order."""
    from servoqp.sensors.visual import interaction_matrix, reduced_interaction_matrix

    rng = np.random.default_rng(53)
    matrix = reduced_interaction_matrix if reduced else interaction_matrix
    for _ in range(300):
        n, nu = int(rng.integers(1, 7)), int(rng.integers(2, 21))
        s = rng.normal(size=2 * n) * 0.5
        depths = rng.uniform(0.5, 10.0, n)
        J = rng.normal(size=(3 if reduced else 6, nu))
        if rng.random() < 0.5:
            J = np.asfortranarray(J)
        gain = float(rng.uniform(0.1, 5.0))
        high, low = rng.uniform(0.5, 1.0, 2 * n), rng.uniform(-1.0, -0.5, 2 * n)
        G, h = kernels.view_rows(s, depths, J, reduced, gain, high, low)
        rates = matrix(s, depths) @ J
        assert np.array_equal(G, np.concatenate((rates, -rates)))
        assert np.array_equal(h, np.concatenate((high - gain * s, gain * s - low)))


CHECK_COMPILED = """
import json, sys
from pathlib import Path
import numpy as np
from servoqp.config.loader import load_scenario
from servoqp.sensors import _kernels as kernels
from servoqp.sim.scenario import build_scenario

def signatures():
    return {n: [str(s) for s in k.signatures] for n, k in vars(kernels).items() if hasattr(k, "stats")}

kernels.compile_all()
compiled = signatures()
path = Path(sys.argv[1])
built = build_scenario(load_scenario(path), path.parent, path)
simulator = built.simulator()
sensors = simulator.sensors
sensors.measure(sensors.robot.prepare(np.array(built.q0, dtype=np.float64)), 0.0, None, True)
simulator.footprint.least_clearance(0.0, 0.0, 0.0, sensors.obstacles)
print(json.dumps([compiled, signatures()]))
"""


def test_the_install_compiles_every_kernel_for_the_types_the_sensors_use():
    """``compile_all`` (run by ``make install``) gives each kernel the one signature a scenario's
    sensors and footprint then call it with: no run compiles a second (a process of its own)."""
    import json
    import subprocess
    import sys
    from pathlib import Path

    path = Path(__file__).resolve().parent.parent / "configs" / "tiago_clutter.yaml"
    output = subprocess.run(
        [sys.executable, "-c", CHECK_COMPILED, str(path)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    compiled, after = json.loads(output.strip().splitlines()[-1])
    assert after == compiled
    assert all(
        len(compiled[name]) == 1
        for name in ("scan", "readings", "scan_readings", "project", "circle_clearances")
    )
