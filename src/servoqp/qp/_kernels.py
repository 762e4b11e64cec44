"""The cascade's loops over a step's few inputs and rows, compiled (numba).

:mod:`servoqp.qp.hierarchy` states what each computes and calls them (and
:meth:`servoqp.qp.sources.HardLayout.active` the active set's two); they are its loops on
plain floats, in the same order of operations: a row's product with a vector summed from left
to right (numpy's product where a matrix has 32 entries or more, computed by the caller and
passed in), Python's ``max`` and ``min`` (the first argument kept on a tie or a NaN), the
divisions as written. They take arrays and scalars only and check nothing. Each is compiled
for its one signature (float64 arrays of any layout) when this module is first imported, and
cached beside this file (``cache=True``): an installation compiles them once.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

SMALL = 32
"""Below this many entries a matrix's products are summed here; from it on, by numpy."""

_FLOAT64 = np.dtype(np.float64)


def argument(array: np.ndarray) -> np.ndarray:
    """``array`` as the loops take it: float64 and writeable (a copy only if it is not)."""
    if array.dtype is _FLOAT64 and array.flags.writeable:
        return array
    return np.array(array, dtype=np.float64)


@njit(cache=True, inline="always")
def _max(a: float, b: float) -> float:  # pragma: no cover - compiled
    """Python's ``max(a, b)``: ``a`` unless ``b > a``."""
    return b if b > a else a


@njit(cache=True, inline="always")
def _min(a: float, b: float) -> float:  # pragma: no cover - compiled
    """Python's ``min(a, b)``: ``a`` unless ``b < a``."""
    return b if b < a else a


@njit(cache=True)
def row_dot(matrix: np.ndarray, i: int, u: np.ndarray) -> float:  # pragma: no cover - compiled
    """``matrix[i] . u`` summed from left to right (as Python's ``sum`` of the products)."""
    total = 0.0
    for j in range(matrix.shape[1]):
        total += matrix[i, j] * u[j]
    return total


@njit(cache=True)
def row_square(matrix: np.ndarray, i: int) -> float:  # pragma: no cover - compiled
    """``|matrix[i]|^2`` summed from left to right."""
    total = 0.0
    for j in range(matrix.shape[1]):
        total += matrix[i, j] * matrix[i, j]
    return total


@njit(cache=True, inline="always")
def _along(
    matrix: np.ndarray, i: int, n: np.ndarray, x: np.ndarray, products: np.ndarray, norms: bool
) -> tuple[float, float, float]:  # pragma: no cover - compiled
    """Row ``i``'s ``. n``, ``. x`` and (``norms``) squared norm: from ``products`` if given."""
    if products.shape[0]:
        a = products[0, i]
        return a, products[1, i], products[2, i] if norms else a
    a = row_dot(matrix, i, n)
    return a, row_dot(matrix, i, x), row_square(matrix, i) if norms else a


@njit(
    "UniTuple(f8, 4)(f8[:, :], f8[:], f8[:], f8[:], f8[:], f8[:], f8[:, :], f8[:], b1, f8,"
    " f8[:, :], f8[:, :])",
    cache=True,
)
def one_direction(
    A: np.ndarray,
    b: np.ndarray,
    n: np.ndarray,
    x: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    G: np.ndarray,
    h: np.ndarray,
    reduced: bool,
    tolerance: float,
    products: np.ndarray,
    held: np.ndarray,
) -> tuple[float, float, float, float]:  # pragma: no cover - compiled
    """A level of task rows along the one direction ``n`` left (``_Stage.one_direction``).

    ``products``: ``A n``, ``A x`` and (``reduced``) each row's squared norm as rows, where
    ``A`` has :data:`SMALL` entries or more (numpy's), else empty (summed here); ``held``:
    ``G n``, ``G x`` and each row's squared norm, likewise for ``G``. ``tolerance`` is the
    squared rank tolerance.

    Returns:
        ``p`` and ``q`` of the level's cost along ``n``, ``p y^2 / 2 + q y``, and the interval
        ``[low, high]`` of ``y`` that the bounds and rows leave.
    """
    p = 0.0
    q = 0.0
    for i in range(A.shape[0]):
        a, ax, norm = _along(A, i, n, x, products, reduced)
        if not reduced or a * a > tolerance * _max(1.0, norm):
            p += a * a
            q += a * (ax + b[i])
    low, high = -math.inf, math.inf
    for i in range(len(n)):
        n_i = n[i]
        if n_i * n_i > tolerance:  # lo <= x_i + n_i y <= up, as rows of room >= 0
            room_up, room_lo = _max(ub[i] - x[i], 0.0), _max(x[i] - lb[i], 0.0)
            if n_i > 0.0:
                high, low = _min(high, room_up / n_i), _max(low, room_lo / -n_i)
            else:
                low, high = _max(low, room_up / n_i), _min(high, room_lo / -n_i)
    for i in range(len(h)):
        g, gx, norm = _along(G, i, n, x, held, reduced)
        if not reduced or g * g > tolerance * _max(1.0, norm):
            room = _max(h[i] - gx, 0.0)
            if g > 0.0:
                high = _min(high, room / g)
            elif g < 0.0:
                low = _max(low, room / g)
    return p, q, low, high


@njit("b1(f8[:], f8[:], f8[:], f8[:], f8[:, :], f8[:], f8[:, :])", cache=True)
def admits(
    y: np.ndarray,
    x: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    G: np.ndarray,
    h: np.ndarray,
    held: np.ndarray,
) -> bool:  # pragma: no cover - compiled
    """Whether ``y`` meets a first level's bounds and held rows (``_Stage.admits``).

    ``held``: ``G y`` and ``G x`` as rows where ``G`` has :data:`SMALL` entries or more
    (numpy's), else empty (summed here).
    """
    top = y[0]
    bottom = y[0]
    for i in range(1, len(y)):
        top = _max(top, y[i])
        bottom = _min(bottom, y[i])
    tolerance = 1e-12 * (1.0 + _max(top, -bottom))
    below = -math.inf
    above = -math.inf
    for i in range(len(y)):
        if i == 0:
            below = _min(lb[i] - x[i], 0.0) - y[i]
            above = y[i] - _max(ub[i] - x[i], 0.0)
        else:
            below = _max(below, _min(lb[i] - x[i], 0.0) - y[i])
            above = _max(above, y[i] - _max(ub[i] - x[i], 0.0))
    if below > tolerance or above > tolerance:
        return False
    if not len(h):
        return True
    worst = -math.inf
    for i in range(len(h)):
        if held.shape[0]:
            gy, gx = held[0, i], held[1, i]
        else:
            gy, gx = row_dot(G, i, y), row_dot(G, i, x)
        value = gy - _max(h[i] - gx, 0.0)
        worst = value if i == 0 else _max(worst, value)
    return worst <= tolerance


@njit("f8(f8[:], f8[:], f8[:], f8[:, :], f8[:], f8[:])", cache=True)
def crossing(
    x: np.ndarray, lb: np.ndarray, ub: np.ndarray, G: np.ndarray, h: np.ndarray, Gx: np.ndarray
) -> float:  # pragma: no cover - compiled
    """How far ``x`` crosses a bound or row (``hierarchy._crossing``; inf: ``x`` not finite).

    ``Gx``: ``G x`` where ``G`` has :data:`SMALL` entries or more (numpy's), else empty (summed
    here).
    """
    total = 0.0
    for i in range(len(x)):
        total += x[i]
    if not math.isfinite(total):
        return math.inf
    below = lb[0] - x[0]
    above = x[0] - ub[0]
    for i in range(1, len(x)):
        below = _max(below, lb[i] - x[i])
        above = _max(above, x[i] - ub[i])
    excess = _max(_max(0.0, below), above)
    if not len(h):
        return excess
    worst = -math.inf
    for i in range(len(h)):
        value = (Gx[i] if len(Gx) else row_dot(G, i, x)) - h[i]
        worst = value if i == 0 else _max(worst, value)
    return _max(excess, worst)


@njit("b1(f8[:], f8[:], f8[:, :], f8[:, :], f8[:], f8[:], f8[:], f8, f8)", cache=True)
def admits_reduced(
    z: np.ndarray,
    x: np.ndarray,
    N: np.ndarray,
    G: np.ndarray,
    h: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    rank_squared: float,
    share: float,
) -> bool:  # pragma: no cover - compiled
    """Whether ``z`` surely meets a reduced level's rows (``x = x_p + N z``, no soft rows).

    The rows :meth:`~servoqp.qp.hierarchy._Stage.level` writes: each held row ``g`` as
    ``g N`` where it is more than round-off of its norm (``rank_squared``), its room ``h - g
    x_p`` clipped at 0; each input ``N`` moves as two rows, its rooms to its bounds clipped at
    0. ``True`` only where every row is met within ``share`` of the problem's own tolerance
    ``1e-12 (1 + |z|)``: the products here are not summed in the BLAS's order, so a point this
    finds feasible, the problem's own test finds feasible too; any other (a row nearer its
    bound, a NaN) is left to that test.
    """
    top = 0.0
    for c in range(len(z)):
        top = _max(top, abs(z[c]))
    tolerance = share * 1e-12 * (1.0 + top)
    n, r = N.shape
    for i in range(G.shape[0]):
        reduced = 0.0
        along = 0.0
        for c in range(r):
            g = 0.0
            for j in range(n):
                g += G[i, j] * N[j, c]
            reduced += g * g
            along += g * z[c]
        if not reduced > rank_squared * _max(1.0, row_square(G, i)):
            continue  # in the span of the levels above: it holds at every z
        if not along - _max(h[i] - row_dot(G, i, x), 0.0) <= tolerance:
            return False
    for j in range(n):
        size = 0.0
        along = 0.0
        for c in range(r):
            size += N[j, c] * N[j, c]
            along += N[j, c] * z[c]
        if not size > rank_squared:
            continue  # an input N does not move
        if not along - _max(ub[j] - x[j], 0.0) <= tolerance:
            return False
        if not -along - _max(x[j] - lb[j], 0.0) <= tolerance:
            return False
    return True


@njit("f8(f8[:], f8[:], f8[:], b1, f8)", cache=True)
def bound_mask(
    x: np.ndarray, lb: np.ndarray, ub: np.ndarray, masks: bool, tolerance: float
) -> float:  # pragma: no cover - compiled
    """The inputs at one of their bounds, within ``tolerance (1 + |x_i|)``.

    As a bit mask (bit ``i``: input ``i``) when ``masks``, else how many they are
    (:meth:`servoqp.qp.sources.HardLayout.active`).
    """
    mask = 0
    for i in range(len(x)):
        value = x[i]
        near = tolerance * (1.0 + abs(value))
        if ub[i] - value <= near or value - lb[i] <= near:
            mask += (1 << i) if masks else 1
    return float(mask)


@njit("f8(f8[:], f8[:], i8, i8, f8)", cache=True)
def rows_met(
    Gx: np.ndarray, h: np.ndarray, start: int, count: int, tolerance: float
) -> float:  # pragma: no cover - compiled
    """How many of the rows ``start`` to ``start + count`` are met with equality at ``x``.

    ``Gx``: their values at ``x``; a row is met within ``tolerance (1 + |G_i x|)``.
    """
    met = 0
    for i in range(start, start + count):
        g = Gx[i]
        if h[i] - g <= tolerance * (1.0 + abs(g)):
            met += 1
    return float(met)


@njit(cache=True, inline="always")
def _matvec(matrix: np.ndarray, vector: np.ndarray) -> np.ndarray:  # pragma: no cover - compiled
    """The product ``matrix @ vector`` as numpy computes it (``matrix`` C-contiguous), to the bit.

    numba's own matrix-vector product calls the BLAS otherwise than numpy does (another
    summation order); a product with a one-column matrix is numpy's (measured: docs/qp.md).
    """
    product: np.ndarray = (matrix @ vector.reshape(vector.shape[0], 1)).ravel()
    return product


@njit(
    "i8(f8[:, ::1], f8[::1], f8[::1], f8[::1], f8[::1], f8[:, ::1], f8[::1], f8, f8, f8[::1],"
    " f8[::1, :])",
    cache=True,
)
def first_level(
    A: np.ndarray,
    b: np.ndarray,
    x: np.ndarray,
    lb: np.ndarray,
    ub: np.ndarray,
    G: np.ndarray,
    h: np.ndarray,
    damping: float,
    rank_tolerance: float,
    x_out: np.ndarray,
    vt_out: np.ndarray,
) -> int:  # pragma: no cover - compiled
    """A first level of task rows only, in closed form where its least-norm point is admitted.

    The cascade's own steps (``HierarchicalQP.solve_stacked`` with ``N`` the identity), in
    numpy's and LAPACK's order of operations: the residual ``A x + b``; the SVD of ``A``
    (numba's ``dgesdd``, which is scipy's to the bit where the smaller side of ``A`` is at
    most 16: the caller's condition); its rank (singular values above ``rank_tolerance
    max(1, sigma_1)``); the least-norm minimiser ``y`` of ``||A y + residual||^2 + damping
    ||y||^2`` (``SingularValues.least_norm``); and whether ``y`` meets the bounds and hard rows
    (:func:`admits`, its rows' products as numpy computes them).

    Returns:
        The rank, with ``x + y`` in ``x_out`` and ``V^T`` in ``vt_out`` (the null space is its
        rows from the rank on); -1 where ``y`` crosses a bound or row (a QP to solve), or where
        the data hold NaN or inf: nothing is written, the caller solves the level itself.
    """
    k, n = A.shape
    for i in range(k):
        if not math.isfinite(b[i]):
            return -1
        for j in range(n):
            if not math.isfinite(A[i, j]):
                return -1
    residual = _matvec(A, x) + b
    u, sigma, vt = np.linalg.svd(A, full_matrices=True)
    cut = rank_tolerance * _max(1.0, sigma[0])
    rank = len(sigma)
    while rank and sigma[rank - 1] <= cut:
        rank -= 1
    y = np.zeros(n)
    if rank:
        values = sigma[:rank]
        weights = values / -(values * values + damping) if damping else -1.0 / values
        # (weights * (residual @ u[:, :rank])) @ vt[:rank], each as numpy computes it
        along = (np.asfortranarray(u[:, :rank]).T @ residual.reshape(k, 1)).ravel()
        y = (np.asfortranarray(vt[:rank]).T @ (weights * along).reshape(rank, 1)).ravel()
    held = np.zeros((0, 0))
    if G.size >= SMALL:
        held = np.empty((2, G.shape[0]))
        held[0] = _matvec(G, y)
        held[1] = _matvec(G, x)
    if not admits(y, x, lb, ub, G, h, held):
        return -1
    for i in range(n):
        x_out[i] = x[i] + y[i]
    vt_out[:, :] = vt
    return rank


@njit("f8(f8[:, ::1], f8[::1], f8[::1])", cache=True)
def residual_norm(A: np.ndarray, b: np.ndarray, x: np.ndarray) -> float:  # pragma: no cover
    """``||A x + b||`` as numpy computes ``sqrt((A @ x + b) @ (A @ x + b))``, to the bit."""
    v = _matvec(A, x) + b
    return math.sqrt(np.dot(v, v))
