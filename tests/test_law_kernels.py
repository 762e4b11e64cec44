"""The closed-form laws' compiled arithmetic: the square solve and law (15) against numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.controllers import _kernels


def solved(A, b):
    lu, x = np.array(A, order="C"), np.empty(len(b))
    return x, _kernels.solve_det(lu, x, np.array(b)), lu


@pytest.mark.parametrize("n", [1, 3, 4, 6])
def test_the_solve_and_determinant_are_numpys_to_round_off(n):
    rng = np.random.default_rng(n)
    for _ in range(500):
        A = rng.normal(size=(n, n)) * 10.0 ** rng.uniform(-3, 3)
        b = rng.normal(size=n)
        x, det, _ = solved(A, b)
        reference = np.linalg.solve(A, b)
        scale = np.linalg.cond(A) * np.abs(reference).max()
        np.testing.assert_allclose(x, reference, rtol=0, atol=1e-14 * scale)
        assert det == pytest.approx(np.linalg.det(A), rel=1e-12)


def test_the_factors_are_the_pivoted_lu_of_the_matrix():
    """P A = L U with L unit lower (multipliers at most 1 in size: partial pivoting)."""
    rng = np.random.default_rng(7)
    A = rng.normal(size=(5, 5))
    _, _, lu = solved(A, np.ones(5))
    L, U = np.tril(lu, -1) + np.eye(5), np.triu(lu)
    assert np.abs(L).max() <= 1.0
    product = L @ U
    rows = [int(np.argmin(np.abs(A - row).sum(axis=1))) for row in product]
    assert sorted(rows) == list(range(5))
    np.testing.assert_allclose(product, A[rows], atol=1e-14)


def test_a_singular_matrix_gives_nan():
    _, det, _ = solved(np.array([[1.0, 2.0], [2.0, 4.0]]), np.ones(2))
    assert math.isnan(det)


def test_law_15s_kernel_is_its_equations():
    """``J_T`` and ``e'`` of (14)-(15) as written, and ``qdot = -lambda J_T^{-1} e'``."""
    rng = np.random.default_rng(15)
    for seen in (True, False):
        CLJ, e = rng.normal(size=(3, 4)), rng.normal(size=3)
        e_vs, e_av, j0, j1, mu, dmu, lam = rng.normal(size=7)
        J_T, e_prime, qdot = np.empty((4, 4)), np.empty(4), np.empty(4)
        det = _kernels.law15(CLJ, e, e_vs, seen, e_av, j0, j1, mu, dmu, lam, J_T, e_prime, qdot)
        J_d = np.array([j0, j1, 0.0, 0.0]) if seen else np.array([0.0, 0.0, 0.0, 1.0])
        J_q5 = np.array([0.0, 0.0, 0.0, 1.0])
        if seen:
            last = (1 - mu) * J_q5 + mu * J_d + (e_av - e_vs) * dmu * J_d
            e_last = (1 - mu) * e_vs + mu * e_av
        else:
            last, e_last = J_q5, e_vs
        np.testing.assert_allclose(J_T, np.vstack((CLJ, last)), atol=1e-15)
        np.testing.assert_allclose(e_prime, np.append(e, e_last), atol=1e-15)
        np.testing.assert_allclose(qdot, -lam * np.linalg.solve(J_T, e_prime), atol=1e-12)
        assert det == pytest.approx(np.linalg.det(J_T), rel=1e-12)


def test_law_15_refuses_rows_of_another_size():
    """The compiled call reads 3 x 4 and 3 entries: any other size is said, not read past."""
    from servoqp.blending import Smoothstep
    from servoqp.config.schema import Law15Config
    from servoqp.controllers.law15 import law15_terms
    from servoqp.exceptions import ControlError
    from servoqp.sensors.laser import NoObstacle

    params = Law15Config()
    with pytest.raises(ControlError, match=r"C L J must be 3 x 4 and e of 3.*\(3, 5\)"):
        law15_terms(e=np.zeros(3), CLJ=np.zeros((3, 5)), q5=0.0, obstacle=NoObstacle(10.0),
                    params=params, mu_of_d=Smoothstep(params.d_plus, params.d0))  # fmt: skip
