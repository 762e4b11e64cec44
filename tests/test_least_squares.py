"""One level of the hierarchy: least squares under rows (``servoqp.qp.least_squares``)."""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers

from servoqp.qp.backends import solve_problem
from servoqp.qp.least_squares import (
    LeastSquares,
    SingularValues,
    active_set_refine,
    kkt_certified,
    proximal_point,
    solve_least_squares,
)


@pytest.mark.parametrize("shape", [(3, 4), (1, 4), (4, 1), (5, 3), (2, 6), (1, 1)])
def test_one_svd_gives_the_null_space_and_the_least_norm_points(shape):
    rng = np.random.default_rng(sum(shape))
    M = rng.normal(size=shape)
    c = rng.normal(size=shape[0])
    svd = SingularValues(M)
    Z = svd.null_space()
    assert Z.shape == (shape[1], shape[1] - min(shape))
    np.testing.assert_allclose(M @ Z, 0.0, atol=1e-12)
    np.testing.assert_allclose(Z.T @ Z, np.eye(Z.shape[1]), atol=1e-12)
    np.testing.assert_allclose(svd.least_norm(c), -np.linalg.pinv(M) @ c, atol=1e-12)
    ridge = -np.linalg.solve(M.T @ M + 0.3 * np.eye(shape[1]), M.T @ c)
    np.testing.assert_allclose(svd.least_norm(c, damping=0.3), ridge, atol=1e-12)
    g = rng.normal(size=shape[1])
    np.testing.assert_allclose(svd.least_norm_transposed(g), -np.linalg.pinv(M.T) @ g, atol=1e-12)


def test_a_rank_deficient_matrix_keeps_its_null_space():
    M = np.array([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0]])  # rank 1
    svd = SingularValues(M)
    assert svd.rank == 1
    assert svd.null_space().shape == (3, 2)
    np.testing.assert_allclose(M @ svd.null_space(), 0.0, atol=1e-12)
    assert SingularValues(np.zeros((2, 1))).rank == 0


def _semidefinite_level() -> LeastSquares:
    """``min (x0 + x1 - 2)^2`` (rank 1 over 3 variables) under ``x0, x1 <= 0.5``, ``|x| <= 5``."""
    M = np.array([[1.0, 1.0, 0.0]])
    G = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    return LeastSquares(M, np.array([-2.0]), G, np.array([0.5, 0.5]), np.full(3, -5.0),
                        np.full(3, 5.0))  # fmt: skip


def test_the_proximal_steps_certify_a_semidefinite_level():
    problem = _semidefinite_level()
    solution, certified = proximal_point(problem.qp())
    assert certified
    assert solution.x is not None
    np.testing.assert_allclose(solution.x[:2], 0.5, atol=1e-12)  # both rows active
    assert solution.x[2] == pytest.approx(0.0, abs=1e-9)  # the flat direction left at z_0 = 0


def test_the_kkt_certificate_refuses_what_is_not_optimal():
    qp = _semidefinite_level().qp()
    solution, _ = proximal_point(qp)
    assert solution.x is not None
    assert solution.multipliers is not None
    assert kkt_certified(qp, 3, solution)
    moved = solution._replace(x=solution.x + np.array([-0.1, 0.0, 0.0]))  # off its face
    assert not kkt_certified(qp, 3, moved)
    flipped = solution._replace(multipliers=-solution.multipliers)  # the wrong sides
    assert not kkt_certified(qp, 3, flipped)
    # A regularised solution is biased: its multipliers do not certify the level.
    P = qp.P + 1e-3 * np.eye(3)
    biased = solve_problem(qpsolvers.Problem(P, qp.q, qp.G, qp.h, None, None, qp.lb, qp.ub),
                           "daqp")  # fmt: skip
    assert not kkt_certified(qp, 3, biased)


@pytest.mark.parametrize("solver", ["daqp", "proxqp", "osqp", "clarabel"])
def test_every_start_reaches_the_active_set_optimum(solver):
    """Random semidefinite levels: the same objective from every backend's start."""
    rng = np.random.default_rng(7)
    for _ in range(20):
        k, n, p = 2, 5, 6
        M = rng.normal(size=(k, n))
        c = 3.0 * rng.normal(size=k)
        G = rng.normal(size=(p, n))
        G /= np.linalg.norm(G, axis=1)[:, None]
        h = rng.uniform(0.1, 1.0, size=p)  # z = 0 meets every row
        problem = LeastSquares(M, c, G, h, np.full(n, -2.0), np.full(n, 2.0))
        solution = solve_least_squares(problem, solver, feasible=np.zeros(n))
        assert solution.x is not None
        rows, bounds = problem.unit_rows()
        reference = active_set_refine(M, c, rows, bounds, np.zeros(n))  # from a feasible point
        assert reference.certified
        cost = float(np.sum((M @ solution.x + c) ** 2))
        optimum = float(np.sum((M @ reference.z + c) ** 2))
        assert cost == pytest.approx(optimum, rel=1e-9, abs=1e-9)
        assert float(np.max(G @ solution.x - h)) <= 1e-9
