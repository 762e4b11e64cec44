"""The closed-form laws' arithmetic on a step's few numbers, compiled (numba).

:mod:`servoqp.controllers.law15` states what :func:`law15` computes and calls it. The square
solve is an LU factorisation with partial pivoting, left-looking (each column updated by the
columns before it, then its pivot chosen and the column below scaled by the pivot's reciprocal),
each product summed from left to right, and the substitutions column by column: a fixed order of
operations, the same on every machine (on the development machine it is LAPACK's ``dgesv``'s,
bitwise, as its tests show). The determinant is numpy's formula on the factors, ``sign exp(sum
log |u_ii|)``. The functions take arrays and scalars only and check nothing; each is compiled
for its one signature when this module is first imported, and cached beside this file
(``cache=True``).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit("f8(f8[:, ::1], f8[::1], f8[::1])", cache=True)
def solve_det(
    lu: np.ndarray, x: np.ndarray, b: np.ndarray
) -> float:  # pragma: no cover - compiled
    """Solve ``A x = b`` in place: ``lu`` holds ``A`` on entry, its LU factors on return.

    Returns:
        ``det(A)``, or NaN where a pivot is zero (``A`` singular: ``x`` is then undefined).
    """
    n = lu.shape[0]
    pivots = np.empty(n, dtype=np.int64)
    for j in range(n):
        for i in range(j):  # the rows swapped so far, in this column
            p = pivots[i]
            if p != i:
                lu[i, j], lu[p, j] = lu[p, j], lu[i, j]
        for i in range(1, j):  # the unit lower factor's solve on the column's upper part
            total = 0.0
            for k in range(i):
                total += lu[i, k] * lu[k, j]
            lu[i, j] -= total
        for i in range(j, n):  # the column's lower part, less the columns before it
            total = 0.0
            for k in range(j):
                total += lu[i, k] * lu[k, j]
            lu[i, j] -= total
        p = j
        largest = abs(lu[j, j])
        for i in range(j + 1, n):
            if abs(lu[i, j]) > largest:
                largest = abs(lu[i, j])
                p = i
        pivots[j] = p
        pivot = lu[p, j]
        if pivot == 0.0:
            return math.nan
        if p != j:
            for k in range(j + 1):
                lu[j, k], lu[p, k] = lu[p, k], lu[j, k]
        reciprocal = 1.0 / pivot
        for i in range(j + 1, n):
            lu[i, j] *= reciprocal
    for i in range(n):
        x[i] = b[i]
    for i in range(n):
        p = pivots[i]
        if p != i:
            x[i], x[p] = x[p], x[i]
    for k in range(n):  # L y = P b, column by column
        for i in range(k + 1, n):
            x[i] -= x[k] * lu[i, k]
    for k in range(n - 1, -1, -1):  # U x = y, column by column
        x[k] /= lu[k, k]
        for i in range(k):
            x[i] -= x[k] * lu[i, k]
    swaps = 0
    for i in range(n):
        if pivots[i] != i:
            swaps += 1
    sign = -1.0 if swaps % 2 else 1.0
    log_det = 0.0
    for i in range(n):
        u = lu[i, i]
        if u < 0.0:
            sign, u = -sign, -u
        log_det += math.log(u)
    return sign * math.exp(log_det)


@njit(
    "UniTuple(f8, 3)(f8[:, ::1], f8[::1], f8, b1, b1, f8, f8, f8, f8, f8, f8, f8, f8, f8, "
    "f8[::1], f8[::1], f8[:, ::1], f8[::1], f8[::1])",
    cache=True,
)
def law15(
    CLJ: np.ndarray,
    e: np.ndarray,
    e_vs_last: float,
    seen: bool,
    closed_form: bool,
    alpha: float,
    side: float,
    px: float,
    py: float,
    d: float,
    d0: float,
    d_start: float,
    d_end: float,
    lam: float,
    J_d: np.ndarray,
    J_mu: np.ndarray,
    J_T: np.ndarray,
    e_prime: np.ndarray,
    qdot: np.ndarray,
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Law (15) from the obstacle's reading: ``J_d``, ``mu``, ``J_mu``, ``J_T``, ``e'``, ``qdot``.

    ``seen``: an obstacle measured at ``d`` from ``P = (px, py)``, its ``J_d`` the closed form
    ``sigma [sin alpha, -px cos alpha - py sin alpha, 0, 0]`` (``closed_form``, written into
    ``J_d``) or the one ``J_d`` holds on entry (``[j0, j1, 0, 0]``: its last two entries are
    not read); ``mu`` the smoothstep from ``d_start`` to ``d_end``
    (:class:`~servoqp.blending.Smoothstep`'s formula). Unseen: ``J_d = J_q5``, ``J_mu = 0`` and
    the last rows ``J_q5`` and ``q5 - q5*``.

    Returns:
        ``(det(J_T), mu, d - d0)`` (``q5 - q5*`` for the last unseen), ``det`` NaN where ``J_T``
        is singular (``qdot`` then undefined).
    """
    for i in range(3):
        for j in range(4):
            J_T[i, j] = CLJ[i, j]
        e_prime[i] = e[i]
    if not seen:
        J_d[0], J_d[1], J_d[2], J_d[3] = 0.0, 0.0, 0.0, 1.0
        for j in range(4):
            J_mu[j] = 0.0
        J_T[3, 0], J_T[3, 1], J_T[3, 2], J_T[3, 3] = 0.0, 0.0, 0.0, 1.0
        e_prime[3] = e_vs_last
        mu, e_av_last = 0.0, e_vs_last
    else:
        if closed_form:
            sa, ca = math.sin(alpha), math.cos(alpha)
            J_d[0], J_d[1], J_d[2], J_d[3] = side * sa, side * (-px * ca - py * sa), 0.0, 0.0
        e_av_last = d - d0
        u = (d_start - d) / (d_start - d_end)  # clipped to [0, 1] as Python's max and min
        u = 0.0 if u < 0.0 else u
        u = 1.0 if u > 1.0 else u
        mu = u * u * (3.0 - 2.0 * u)
        dmu = -6.0 * u * (1.0 - u) / (d_start - d_end)
        for j in range(4):
            J_mu[j] = dmu * J_d[j]
        j0, j1 = J_d[0], J_d[1]
        # e_AV - e_VS = [0, 0, 0, (d - d0) - (q5 - q5*)]: (15) changes only in the last row
        k = mu + (e_av_last - e_vs_last) * dmu
        J_T[3, 0], J_T[3, 1], J_T[3, 2], J_T[3, 3] = k * j0, k * j1, 0.0, 1.0 - mu
        e_prime[3] = (1.0 - mu) * e_vs_last + mu * e_av_last
    det = solve_det(J_T.copy(), qdot, e_prime)  # the copy becomes the LU factors
    for i in range(4):
        qdot[i] = -lam * qdot[i]
    return det, mu, e_av_last
