"""Least squares under inequalities, solved exactly: one level of the strict hierarchy.

The problem is

    minimise   ||M z + c||^2 / 2
    subject to G z <= h,   lb <= z <= ub

with ``M`` of any rank (a level's cost is only semi-definite when it has fewer task rows than
free directions, the usual case). Where the least-norm least-squares point meets every row it
is the answer. Otherwise a backend solves the problem through ``P = M^T M``, whose conditioning
is ``M``'s squared, and may stop short on a singular ``P``; so a backend's point only *starts*
:func:`active_set_refine`, a primal active-set method on ``M`` itself that ends with an
optimality certificate (every multiplier of its working set non-negative). Start points come
from, in
order (:func:`_starts`): the chosen backend, DAQP on a well-conditioned regularised QP (fast;
the refinement removes its bias), DAQP on the problem as it is, Clarabel (an interior-point
backend), and last a point known to be feasible; the first certified point is returned.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
import qpsolvers
from scipy import sparse

from servoqp._validation import FloatArray, read_only
from servoqp.qp.backends import BackendSolution, solve_problem

RANK_TOLERANCE = 1e-10
"""A singular value below this (times ``max(1, sigma_max)``) counts as zero."""

ACTIVE_TOLERANCE = 1e-9
"""A row is active within this of its bound (times ``1 + |bound|``), rows of unit norm."""

MULTIPLIER_TOLERANCE = 1e-9
"""A multiplier above ``-MULTIPLIER_TOLERANCE (1 + |gradient|)`` counts as non-negative."""

TIE_BREAK = 1e-8
"""The regularisation of the first start, relative to the cost's largest diagonal entry."""

DAQP_OPTIONS = MappingProxyType({"primal_tol": 1e-9})
"""DAQP's settings for a level: a primal tolerance at the cascade's bound tolerance."""

DAQP_LOOSE_OPTIONS = MappingProxyType({"primal_tol": 1e-6})
"""DAQP's own primal tolerance: the second try where the tight one fails."""

LOOSE_FEASIBILITY = 1e-4
"""A start that crosses its rows by more than this (times ``1 + |bound|``) is no start; less,
and the refinement first moves it onto its face."""

FALLBACK = "clarabel"
"""The interior-point backend that gives the last start."""

POSITIVE_DEFINITE_ONLY = frozenset({"quadprog"})
"""Backends that need a positive-definite cost (they only get the regularised start)."""


@dataclass(frozen=True)
class Refinement:
    """What :func:`active_set_refine` reached.

    Attributes:
        z: The point (feasible).
        certified: Whether it is a minimiser: every multiplier of the working set is
            non-negative and least squares on the working face moves it no further.
        iterations: Steps taken.
    """

    z: FloatArray
    certified: bool
    iterations: int


def null_space(matrix: FloatArray, tol: float = RANK_TOLERANCE) -> FloatArray:
    """An orthonormal basis (as columns) of the null space of ``matrix``.

    One column: free or not, by its norm (its one singular value). A ``(r - 1) x r`` matrix of
    full rank (a task one row short of the free directions, as the paper's visual task on the
    four inputs) has the vector of its signed maximal minors as its null space, which is cheaper
    than an SVD; any other shape, or a rank-deficient one, takes the SVD.
    """
    rows, cols = matrix.shape
    if rows == 0:
        return np.eye(cols)
    if cols == 1:  # one direction: its singular value is the column's norm
        sigma = math.sqrt(float(np.sum(matrix * matrix)))
        return np.zeros((1, 0)) if sigma > tol * max(sigma, 1.0) else np.eye(1)
    if rows == cols - 1:
        minors = np.linalg.det(matrix[:, _deleted_columns(cols)].transpose(1, 0, 2))
        vector = _alternating_signs(cols) * minors
        size = math.sqrt(float(vector @ vector))
        scale = float(np.max(np.abs(matrix)))
        if size > tol * max(scale, 1.0) ** rows:
            basis: FloatArray = (vector / size).reshape(cols, 1)
            return basis
    _, singular, vt = np.linalg.svd(matrix, full_matrices=True)
    rank = int(np.sum(singular > tol * max(float(singular[0]), 1.0))) if singular.size else 0
    return np.asarray(vt[rank:].T)


@functools.cache
def _deleted_columns(cols: int) -> np.ndarray:
    """``[[j for j != i] for i]`` (cols x cols - 1): the columns of each maximal minor."""
    return read_only(np.array([[j for j in range(cols) if j != i] for i in range(cols)]))


@functools.cache
def _alternating_signs(cols: int) -> np.ndarray:
    return read_only(np.array([(-1.0) ** i for i in range(cols)]))


class _Face:
    """The working rows ``E`` of the active-set method: their null space and multipliers.

    One row (of unit norm) takes a Householder reflection, whose other columns span its null
    space, and its multiplier is ``-e^T g``. Independent rows take one QR of ``E^T``: the last
    columns of ``Q`` span the null space, and ``R lambda = -Q_1^T g`` gives the multipliers.
    Dependent rows (a degenerate face) take the SVD and least squares.
    """

    def __init__(self, E: FloatArray, size: int) -> None:
        self.E = E
        rows = E.shape[0]
        self._qr: tuple[FloatArray, FloatArray] | None = None
        self._row: FloatArray | None = None
        if rows == 0:
            self.null_space = np.eye(size)
            return
        if rows == 1 and size > 1:  # one row of unit norm: a Householder reflection
            e = E[0]
            v = e.copy()
            v[0] += 1.0 if e[0] >= 0.0 else -1.0
            reflection = np.eye(size) - (2.0 / float(v @ v)) * np.outer(v, v)
            self._row = e
            self.null_space = reflection[:, 1:]
            return
        if rows <= size:
            Q, R = np.linalg.qr(E.T, mode="complete")
            diagonal = np.abs(np.diag(R[:rows]))
            if float(diagonal.min()) > RANK_TOLERANCE * max(float(diagonal.max()), 1.0):
                self._qr = (Q[:, :rows], R[:rows])
                self.null_space = np.asarray(Q[:, rows:])
                return
        self.null_space = null_space(E)

    def multipliers(self, gradient: FloatArray) -> FloatArray:
        """``lambda`` with ``E^T lambda = -gradient`` (least squares on a degenerate face)."""
        if self._row is not None:  # a unit row: its multiplier is the gradient along it
            return np.array([-float(self._row @ gradient)])
        if self._qr is not None:
            Q1, R = self._qr
            solved: FloatArray = np.linalg.solve(R, -(Q1.T @ gradient))
            return solved
        least: FloatArray = np.linalg.lstsq(self.E.T, -gradient, rcond=RANK_TOLERANCE)[0]
        return least


def as_rows(problem: qpsolvers.Problem) -> tuple[FloatArray, FloatArray]:
    """Every constraint of ``problem`` as rows ``G z <= h`` of unit norm (bounds included).

    Zero rows are dropped (they constrain nothing, or nothing can be done about them).
    """
    size = len(problem.q)
    parts, rhs = [], []
    if problem.G is not None and problem.h is not None:
        parts.append(np.asarray(problem.G))
        rhs.append(np.asarray(problem.h))
    eye = np.eye(size)
    if problem.ub is not None:
        finite = np.isfinite(problem.ub)
        parts.append(eye[finite])
        rhs.append(problem.ub[finite])
    if problem.lb is not None:
        finite = np.isfinite(problem.lb)
        parts.append(-eye[finite])
        rhs.append(-problem.lb[finite])
    if not parts:
        return np.zeros((0, size)), np.zeros(0)
    G, h = np.vstack(parts), np.concatenate(rhs)
    norms = np.linalg.norm(G, axis=1)
    keep = norms > 0.0
    return G[keep] / norms[keep, None], h[keep] / norms[keep]


def active_set_refine(
    M: FloatArray,
    c: FloatArray,
    G: FloatArray,
    h: FloatArray,
    z: FloatArray,
    max_iterations: int | None = None,
) -> Refinement:
    """Minimise ``||M z + c||^2`` under ``G z <= h`` from ``z``, by a primal active-set method.

    The working set starts as the rows active at ``z`` (within :data:`ACTIVE_TOLERANCE`; rows
    ``z`` crosses slightly count as active). Each step solves least squares on ``M`` over the
    working face (the minimum-norm step, by ``lstsq`` with :data:`RANK_TOLERANCE` as cut-off)
    and moves to it or to the first row it would cross, which joins the working set. At the
    face's minimiser the working rows' multipliers are computed; the most negative leaves (after
    more zero-length steps in a row than there are variables, the lowest-indexed negative one:
    Bland's rule against cycling at a degenerate vertex), or, if none is negative, ``z`` is
    certified optimal. Rows of ``G`` must have unit norm
    (:func:`as_rows`).

    Args:
        M: The cost's least-squares matrix (k x s).
        c: Its offset (k,).
        G: Rows of unit norm (p x s).
        h: Their bounds (p,).
        z: The start (from a backend).
        max_iterations: At most this many steps (default ``4 (s + p) + 20``).
    """
    size = len(z)
    if max_iterations is None:
        max_iterations = 4 * (size + len(h)) + 20
    tolerance = ACTIVE_TOLERANCE * (1.0 + np.abs(h))
    working = [int(i) for i in np.flatnonzero(G @ z >= h - tolerance)]
    for _ in range(3):  # a start slightly off its face (a backend's tolerance): onto it
        crossing = G[working] @ z - h[working]
        if not np.any(crossing > 1e-12 * (1.0 + np.abs(h[working]))):
            break
        z = z - np.linalg.lstsq(G[working], crossing, rcond=RANK_TOLERANCE)[0]
        working = sorted(set(working) | {int(i) for i in np.flatnonzero(G @ z >= h - tolerance)})
    stalls = 0  # steps of length zero in a row (a degenerate vertex)
    for iteration in range(max_iterations):
        face = _Face(G[working], size)
        Z = face.null_space
        residual = M @ z + c
        if Z.shape[1]:
            p = Z @ np.linalg.lstsq(M @ Z, -residual, rcond=RANK_TOLERANCE)[0]
        else:
            p = np.zeros(size)
        if float(np.max(np.abs(p), initial=0.0)) > 1e-14 * (1.0 + float(np.max(np.abs(z)))):
            Gp = G @ p
            room = h - G @ z
            blocking = Gp > 1e-14 * (1.0 + np.abs(room))
            if working:
                blocking[working] = False
            step, joins = 1.0, -1
            if np.any(blocking):
                candidates = np.flatnonzero(blocking)
                ratios = np.maximum(room[candidates], 0.0) / Gp[candidates]
                first = int(np.argmin(ratios))  # Bland's rule: the lowest index among ties
                if ratios[first] < 1.0:
                    step, joins = float(ratios[first]), int(candidates[first])
            z = z + step * p
            stalls = stalls + 1 if step == 0.0 else 0
            if joins >= 0:
                working.append(joins)
                continue
            residual = M @ z + c
        # z minimises the cost on the working face: its multipliers decide.
        if not working:
            return Refinement(z, True, iteration + 1)
        gradient = M.T @ residual
        multipliers = face.multipliers(gradient)
        scale = 1.0 + float(np.max(np.abs(gradient)))
        negative = np.flatnonzero(multipliers < -MULTIPLIER_TOLERANCE * scale)
        if not negative.size:
            return Refinement(z, True, iteration + 1)
        if stalls > size:  # degenerate steps in a row: Bland's rule, the lowest row index
            leaving = int(negative[np.argmin(np.asarray(working)[negative])])
        else:  # the most negative multiplier
            leaving = int(negative[np.argmin(multipliers[negative])])
        working.pop(leaving)
    return Refinement(z, False, max_iterations)


def regularised(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    """``problem`` with ``TIE_BREAK * scale * I`` added to its cost.

    ``scale`` is the cost's largest diagonal entry, at least 1: a bounded, well-conditioned
    minimiser, biased by ``O(TIE_BREAK)`` (which the refinement removes).
    """
    P = problem.P
    scale = max(1.0, float(np.max(np.abs(np.diag(P)))))
    return qpsolvers.Problem(
        P + TIE_BREAK * scale * np.eye(P.shape[0]), problem.q, problem.G, problem.h, None, None,
        problem.lb, problem.ub,
    )  # fmt: skip


def _sparse(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    """``problem`` with its matrices in CSC form (what the sparse backends take)."""
    G = None if problem.G is None else sparse.csc_matrix(problem.G)
    return qpsolvers.Problem(
        sparse.csc_matrix(problem.P), problem.q, G, problem.h, None, None, problem.lb, problem.ub
    )


_Start = tuple[str, Callable[[], qpsolvers.Problem], Mapping[str, float]]
"""A start point to try: the backend, the problem it solves (built when tried), DAQP's options."""


def _starts(problem: qpsolvers.Problem, solver: str) -> Iterator[_Start]:
    """The start points to try, in order (each problem is built only if it is tried).

    The chosen backend first (on the regularised problem if it needs a positive-definite cost),
    then DAQP (a required dependency) on the regularised problem and on the problem as it is, at
    its tight and its own tolerance, then :data:`FALLBACK`.
    """
    if solver in POSITIVE_DEFINITE_ONLY:
        yield solver, lambda: regularised(problem), {}
    elif solver not in ("daqp", FALLBACK):
        yield solver, lambda: problem, {}
    yield "daqp", lambda: regularised(problem), DAQP_OPTIONS
    yield "daqp", lambda: problem, DAQP_OPTIONS
    yield "daqp", lambda: problem, DAQP_LOOSE_OPTIONS
    yield FALLBACK, lambda: _sparse(problem), {}


def solve_least_squares(
    problem: qpsolvers.Problem,
    M: FloatArray,
    c: FloatArray,
    solver: str,
    feasible: FloatArray | None = None,
) -> BackendSolution:
    """``min ||M z + c||^2 / 2`` under the rows and bounds of ``problem``, certified.

    ``problem`` is the same QP written for a backend (``P = M^T M``, ``q = M^T c``). Where the
    least-norm least-squares point meets every row it is the minimiser, and no backend is
    called (the usual case of a level whose rows are inactive). Otherwise each start
    (see the module docstring) that meets its rows within :data:`LOOSE_FEASIBILITY` is refined,
    and the first certified point is returned. ``feasible``, a point known to meet every row,
    is the last start: the active-set method needs no backend from there.

    Returns:
        The certified minimiser, or no solution with the reason (no start, or none certified
        within the steps allowed: then the best point found is not passed off as optimal).
    """
    unconstrained = least_norm_point(M, c)
    if _meets(problem, unconstrained):  # the least-squares point is feasible: it is optimal
        return BackendSolution(unconstrained, "", 0)
    G, h = as_rows(problem)
    reason = "no backend gave a start"
    for backend, start, options in _starts(problem, solver):
        solution = solve_problem(start(), backend, daqp_options=options)
        if solution.x is None:
            reason = solution.reason
            continue
        result = _refined(M, c, G, h, solution.x)
        if result is not None:
            return result
        reason = f"{backend}'s start was not certified"
    if feasible is not None:
        result = _refined(M, c, G, h, feasible, max_iterations=20 * (len(feasible) + len(h)))
        if result is not None:
            return result
        reason = "no start certified (the active-set method ran out of steps)"
    return BackendSolution(None, reason)


def least_norm_point(M: FloatArray, c: FloatArray) -> FloatArray:
    """The least-norm minimiser of ``||M z + c||``.

    With fewer rows than columns and ``M`` well conditioned, ``z = -M^T (M M^T)^{-1} c`` from
    the small system, kept when it solves ``M z = -c`` to round-off (such a ``z`` in the range of
    ``M^T`` is the least-norm solution) and is no larger than ``1e4 |c| / |M|`` (a larger one
    means a singular value near the cut-off, where ``lstsq`` decides); otherwise ``lstsq`` (an
    SVD, with :data:`RANK_TOLERANCE` as cut-off).
    """
    k, size = M.shape
    if 0 < k <= size:
        try:
            z: FloatArray = -(M.T @ np.linalg.solve(M @ M.T, c))
        except np.linalg.LinAlgError:
            pass
        else:
            residual = M @ z + c
            size_M, size_c = float(np.abs(M).max()), float(np.abs(c).max())
            size_z = float(np.abs(z).max())
            exact = float(np.abs(residual).max()) <= 1e-13 * (1.0 + size_c + size_M * size_z)
            if exact and size_M * size_z <= 1e4 * size_c:
                return z
    least: FloatArray = np.asarray(
        np.linalg.lstsq(M, -c, rcond=RANK_TOLERANCE)[0], dtype=np.float64
    )
    return least


def _meets(problem: qpsolvers.Problem, z: FloatArray) -> bool:
    """Whether ``z`` meets every row and bound of ``problem`` (to ``1e-12 (1 + |z|)``)."""
    tolerance = 1e-12 * (1.0 + float(np.abs(z).max()))
    G, h = problem.G, problem.h
    if G is not None and h is not None and float((G @ z - h).max(initial=-np.inf)) > tolerance:
        return False
    if problem.lb is not None and float((problem.lb - z).max()) > tolerance:
        return False
    return problem.ub is None or float((z - problem.ub).max()) <= tolerance


def _refined(
    M: FloatArray,
    c: FloatArray,
    G: FloatArray,
    h: FloatArray,
    z: FloatArray,
    max_iterations: int | None = None,
) -> BackendSolution | None:
    """The certified refinement of the start ``z``, or ``None``."""
    if np.any(G @ z - h > LOOSE_FEASIBILITY * (1.0 + np.abs(h))):
        return None
    refined = active_set_refine(M, c, G, h, z, max_iterations)
    if not refined.certified:
        return None
    if np.any(G @ refined.z - h > LOOSE_FEASIBILITY * (1.0 + np.abs(h))):
        return None
    return BackendSolution(refined.z, "", refined.iterations)
