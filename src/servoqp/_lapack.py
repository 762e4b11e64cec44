"""A square system solved by LAPACK directly: numpy's results to the last bit, for less.

``np.linalg.solve`` and ``np.linalg.det`` of a 4x4 spend most of their 9 and 6 us checking and
wrapping; :func:`solve_det` calls ``dgesv`` once (its LU factors give the determinant too) and
computes the determinant as numpy does, ``sign * exp(sum log |u_ii|)``, so both are numpy's own
values, bitwise.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.linalg import lapack

from servoqp._validation import FloatArray


def solve_det(A: FloatArray, b: FloatArray) -> tuple[FloatArray, float]:
    """``x`` with ``A x = b``, and ``det(A)``, from one LU factorisation (partial pivoting).

    Raises:
        np.linalg.LinAlgError: if ``A`` is singular (a zero pivot), as ``np.linalg.solve``.
    """
    lu, pivots, x, info = lapack.dgesv(A, b)
    if info != 0:
        raise np.linalg.LinAlgError("Singular matrix")
    swaps = sum(pivot != i for i, pivot in enumerate(pivots.tolist()))
    sign, log_det = (-1.0 if swaps % 2 else 1.0), 0.0
    for u in lu.diagonal().tolist():
        if u < 0.0:
            sign, u = -sign, -u
        log_det += math.log(u)
    return x, sign * math.exp(log_det)
