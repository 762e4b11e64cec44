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
    """``J_d`` (13), ``mu``, ``J_T`` and ``e'`` of (14)-(15) as written, ``qdot = -lambda J_T^-1 e'``.

    Seen with ``J_d`` in closed form and with one given, and unseen; ``mu`` and ``mu'`` are
    :class:`~servoqp.blending.Smoothstep`'s, bitwise.
    """
    from servoqp.blending import Smoothstep

    rng = np.random.default_rng(15)
    J_q5 = np.array([0.0, 0.0, 0.0, 1.0])
    for seen, closed in ((True, True), (True, False), (False, True)):
        for d in (0.3, 0.62, 0.65, 0.69, 0.7, 2.0):
            CLJ, e = rng.normal(size=(3, 4)), rng.normal(size=3)
            e_vs, alpha, px, py, lam = rng.normal(size=5)
            side = float(rng.choice([-1.0, 1.0]))
            step = Smoothstep(0.7, 0.6)
            J_d, J_mu = rng.normal(size=4), np.empty(4)
            given = J_d.copy()
            J_T, e_prime, qdot = np.empty((4, 4)), np.empty(4), np.empty(4)
            det, mu, e_av = _kernels.law15(
                CLJ, e, e_vs, seen, closed, alpha, side, px, py, d, 0.6, step.d_start,
                step.d_end, lam, J_d, J_mu, J_T, e_prime, qdot,
            )  # fmt: skip
            if not seen:
                expected_J_d, last, e_last = J_q5, J_q5, e_vs
                assert (mu, e_av) == (0.0, e_vs)
                np.testing.assert_array_equal(J_mu, np.zeros(4))
            else:
                sa, ca = math.sin(alpha), math.cos(alpha)
                expected_J_d = (
                    np.array([side * sa, side * (-px * ca - py * sa), 0.0, 0.0])
                    if closed
                    else given
                )
                assert mu == step(d)
                assert e_av == d - 0.6
                np.testing.assert_array_equal(J_mu, step.derivative(d) * expected_J_d)
                J_av_last = np.array([expected_J_d[0], expected_J_d[1], 0.0, 0.0])
                last = (1 - mu) * J_q5 + mu * J_av_last + (e_av - e_vs) * J_mu * [1, 1, 0, 0]
                e_last = (1 - mu) * e_vs + mu * e_av
            np.testing.assert_array_equal(J_d, expected_J_d)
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
