"""The direct LAPACK solve: numpy's solution and determinant to the last bit."""

from __future__ import annotations

import numpy as np
import pytest

from servoqp._lapack import solve_det


@pytest.mark.parametrize("n", [1, 3, 4, 6])
def test_solve_det_is_numpys_solve_and_det_bitwise(n):
    rng = np.random.default_rng(n)
    for _ in range(500):
        A = rng.normal(size=(n, n)) * 10.0 ** rng.uniform(-3, 3)
        b = rng.normal(size=n)
        x, det = solve_det(A, b)
        assert np.array_equal(x, np.linalg.solve(A, b))
        assert det == np.linalg.det(A)
        np.testing.assert_allclose(A @ x, b, atol=1e-9 * np.abs(A).max() * np.abs(x).max())


def test_a_singular_matrix_is_refused_as_numpy_refuses_it():
    A = np.array([[1.0, 2.0], [2.0, 4.0]])
    with pytest.raises(np.linalg.LinAlgError):
        np.linalg.solve(A, np.ones(2))
    with pytest.raises(np.linalg.LinAlgError):
        solve_det(A, np.ones(2))
