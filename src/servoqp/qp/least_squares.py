"""Least squares under inequalities, solved exactly: one level of the strict hierarchy.

The problem is

    minimise   ||M z + c||^2 / 2
    subject to G z <= h,   lb <= z <= ub

with ``M`` of any rank (a level's cost is only semi-definite when it has fewer task rows than
free directions, the usual case). Where the least-norm least-squares point
(:class:`SingularValues`) meets every row it is the answer. Otherwise DAQP's proximal-point
steps (:func:`proximal_point`), each a strictly convex QP solved exactly, converge to a
minimiser and are certified by the problem's own KKT conditions (:func:`kkt_certified`). A
backend's point that no certificate comes with only *starts* :func:`active_set_refine`, a
primal active-set method on ``M`` itself (``P = M^T M`` squares its conditioning) that ends
with an optimality certificate (every multiplier of its working set non-negative). The starts
come in order (:func:`_starts`): the chosen backend, DAQP's proximal steps, DAQP on the
problem as it is, Clarabel (an interior-point backend), and last a point known to be feasible;
the first certified point is returned.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import qpsolvers
from scipy.linalg import lapack

from servoqp._validation import FloatArray
from servoqp.qp.backends import BackendSolution, DaqpProblem, for_backend, solve_problem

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

PROXIMAL_STEPS = 4
"""At most this many proximal-point steps (DAQP calls) for the first start."""

STATIONARITY_TOLERANCE = 1e-12
"""The KKT certificate's bound on ``|grad f + A^T lambda|`` (times the gradient's scale)."""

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


class LeastSquares(NamedTuple):
    """``min ||M z + c||^2 / 2`` subject to ``G z <= h`` and ``lb <= z <= ub``.

    Attributes:
        M: The cost's least-squares matrix (k x s), of any rank.
        c: Its offset (k,).
        G: Rows (p x s), ``p`` possibly 0.
        h: Their bounds (p,).
        lb: Lower bounds (s,), ``-inf`` where none; ``None``: no lower bound.
        ub: Upper bounds (s,), ``inf`` where none; ``None``: no upper bound.
    """

    M: FloatArray
    c: FloatArray
    G: FloatArray
    h: FloatArray
    lb: FloatArray | None = None
    ub: FloatArray | None = None

    @property
    def size(self) -> int:
        """How many variables."""
        return int(self.M.shape[1])

    def qp(self) -> qpsolvers.Problem:
        """The same problem as a backend takes it: ``P = M^T M``, ``q = M^T c``."""
        has_rows = len(self.h) > 0
        return qpsolvers.Problem(
            self.M.T @ self.M, self.M.T @ self.c, self.G if has_rows else None,
            self.h if has_rows else None, None, None, self.lb, self.ub,
        )  # fmt: skip

    def meets(self, z: FloatArray) -> bool:
        """Whether ``z`` meets every row and bound (to ``1e-12 (1 + |z|)``)."""
        tolerance = 1e-12 * (1.0 + float(np.abs(z).max()))
        if len(self.h) and float((self.G @ z - self.h).max()) > tolerance:
            return False
        if self.lb is not None and float((self.lb - z).max()) > tolerance:
            return False
        return self.ub is None or float((z - self.ub).max()) <= tolerance

    def unit_rows(self) -> tuple[FloatArray, FloatArray]:
        """Every constraint as rows ``G z <= h`` of unit norm (bounds included).

        Zero rows are dropped (they constrain nothing, or nothing can be done about them).
        """
        norms = np.sqrt((self.G * self.G).sum(axis=1))
        keep = norms > 0.0
        parts, rhs = [self.G[keep] / norms[keep, None]], [self.h[keep] / norms[keep]]
        eye = np.eye(self.size)
        if self.ub is not None:
            finite = np.isfinite(self.ub)
            parts.append(eye[finite])
            rhs.append(self.ub[finite])
        if self.lb is not None:
            finite = np.isfinite(self.lb)
            parts.append(-eye[finite])
            rhs.append(-self.lb[finite])
        return np.concatenate(parts), np.concatenate(rhs)


_ONE = np.ones((1, 1))
_ONE.flags.writeable = False


class SingularValues:
    """The singular value decomposition of a matrix, with its numerical rank.

    A singular value counts when it is above :data:`RANK_TOLERANCE` ``* max(1, sigma_max)``.
    One decomposition gives a task's null space (what the levels below may still move) and its
    least-norm least-squares point. LAPACK's ``dgesdd`` is called directly: through
    ``numpy.linalg`` its wrappers cost more than the decomposition of a small matrix.

    Attributes:
        u: Left singular vectors (as columns; at least the first ``rank``).
        sigma: Singular values, in decreasing order.
        vt: Right singular vectors (as rows, all of them).
        rank: How many singular values count.
    """

    def __init__(self, matrix: FloatArray) -> None:
        rows, cols = matrix.shape
        if rows == 0 or cols == 0:
            self.u, self.sigma, self.vt = np.eye(rows), np.zeros(0), np.eye(cols)
            self.rank = 0
            return
        if cols == 1:  # one column: its norm is its singular value (u: the first column only)
            size = math.sqrt(float((matrix * matrix).sum()))
            self.rank = int(size > RANK_TOLERANCE * max(1.0, size))
            self.u = matrix / size if self.rank else np.zeros((rows, 0))
            self.sigma, self.vt = np.full(1, size), _ONE
            return
        u, sigma, vt, info = lapack.dgesdd(matrix, compute_uv=1, full_matrices=1)
        if info != 0:  # divide and conquer did not converge: NumPy's driver decides (or raises)
            u, sigma, vt = np.linalg.svd(matrix, full_matrices=True)
        self.u, self.sigma, self.vt = u, sigma, vt
        values = sigma.tolist()  # in decreasing order
        cut = RANK_TOLERANCE * max(1.0, values[0])
        rank = len(values)
        while rank and values[rank - 1] <= cut:
            rank -= 1
        self.rank = rank

    def null_space(self) -> FloatArray:
        """An orthonormal basis (as columns) of the matrix's null space."""
        basis: FloatArray = self.vt[self.rank :].T
        return basis

    def least_norm(self, c: FloatArray, damping: float = 0.0) -> FloatArray:
        """The least-norm minimiser of ``||matrix z + c||^2 + damping ||z||^2``."""
        r = self.rank
        sigma = self.sigma[:r]
        weights = sigma / -(sigma * sigma + damping) if damping else -1.0 / sigma
        z: FloatArray = (weights * (c @ self.u[:, :r])) @ self.vt[:r]
        return z

    def least_norm_transposed(self, c: FloatArray) -> FloatArray:
        """The least-norm minimiser of ``||matrix^T z + c||`` (the same decomposition)."""
        r = self.rank
        z: FloatArray = -(self.u[:, :r] @ ((self.vt[:r] @ c) / self.sigma[:r]))
        return z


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
    working face (the minimum-norm step, :func:`least_norm_point`)
    and moves to it or to the first row it would cross, which joins the working set. At the
    face's minimiser the working rows' multipliers are computed; the most negative leaves (after
    more zero-length steps in a row than there are variables, the lowest-indexed negative one:
    Bland's rule against cycling at a degenerate vertex), or, if none is negative, ``z`` is
    certified optimal. Rows of ``G`` must have unit norm
    (:meth:`LeastSquares.unit_rows`).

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
    working = (G @ z >= h - tolerance).nonzero()[0].tolist()
    for _ in range(3):  # a start slightly off its face (a backend's tolerance): onto it
        crossing = G[working] @ z - h[working]
        if not (crossing > 1e-12 * (1.0 + np.abs(h[working]))).any():
            break
        z = z + least_norm_point(G[working], crossing)
        working = sorted(set(working) | set((G @ z >= h - tolerance).nonzero()[0].tolist()))
    stalls = 0  # steps of length zero in a row (a degenerate vertex)
    for iteration in range(max_iterations):
        face = SingularValues(G[working])  # its null space, and the working rows' multipliers
        Z = face.null_space()
        residual = M @ z + c
        p = Z @ least_norm_point(M @ Z, residual) if Z.shape[1] else np.zeros(size)
        if float(np.abs(p).max()) > 1e-14 * (1.0 + float(np.abs(z).max())):
            Gp = G @ p
            room = h - G @ z
            blocking = Gp > 1e-14 * (1.0 + np.abs(room))
            if working:
                blocking[working] = False
            step, joins = 1.0, -1
            if blocking.any():
                candidates = blocking.nonzero()[0]
                ratios = np.maximum(room[candidates], 0.0) / Gp[candidates]
                first = int(ratios.argmin())  # Bland's rule: the lowest index among ties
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
        multipliers = face.least_norm_transposed(gradient)  # E^T lambda = -gradient
        scale = 1.0 + float(np.abs(gradient).max())
        negative = (multipliers < -MULTIPLIER_TOLERANCE * scale).nonzero()[0]
        if not negative.size:
            return Refinement(z, True, iteration + 1)
        if stalls > size:  # degenerate steps in a row: Bland's rule, the lowest row index
            leaving = int(negative[np.asarray(working)[negative].argmin()])
        else:  # the most negative multiplier
            leaving = int(negative[multipliers[negative].argmin()])
        working.pop(leaving)
    return Refinement(z, False, max_iterations)


def _tie_break(P: FloatArray) -> float:
    """``TIE_BREAK`` times the cost's largest diagonal entry, at least 1."""
    return TIE_BREAK * max(1.0, float(P.diagonal().max()))


def regularised(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    """``problem`` with :func:`_tie_break` ``* I`` added to its cost.

    A bounded, well-conditioned minimiser, biased by ``O(TIE_BREAK)`` (which the refinement
    removes).
    """
    P = problem.P
    return qpsolvers.Problem(
        P + _tie_break(P) * np.eye(P.shape[0]), problem.q, problem.G, problem.h, None, None,
        problem.lb, problem.ub,
    )  # fmt: skip


def proximal_point(problem: qpsolvers.Problem) -> tuple[BackendSolution, bool]:
    """DAQP's proximal-point steps on ``problem``, certified by its KKT conditions.

    Step ``k`` solves ``min f(z) + eps |z - z_k|^2 / 2`` (``z_0 = 0``, ``eps`` the
    :func:`_tie_break`): a strictly convex QP, which DAQP solves exactly, with its active set
    and multipliers. The steps converge to a minimiser of ``f`` itself (the proximal term moves
    nothing along the directions ``f`` leaves flat, and contracts the others by ``eps /
    (sigma^2 + eps)`` a step); they stop when the multipliers certify ``z`` for ``problem``
    (:func:`kkt_certified`), after at most :data:`PROXIMAL_STEPS`.

    Returns:
        The last step's solution, and whether it is certified.
    """
    P, q = problem.P, problem.q
    eps = _tie_break(P)
    stepped = DaqpProblem(P + eps * np.eye(P.shape[0]), problem.G, problem.h, problem.lb,
                          problem.ub)  # fmt: skip
    tolerance = STATIONARITY_TOLERANCE * (1.0 + float(np.abs(q).max()))
    solution = BackendSolution(None, "no proximal step")
    z = np.zeros(len(q))
    for _ in range(PROXIMAL_STEPS):
        solution = stepped.solve(q - eps * z, DAQP_OPTIONS)
        x = solution.x
        if x is None:
            return solution, False
        # Where the proximal term's own gradient is above the tolerance, no certificate.
        if eps * float(np.abs(x - z).max()) <= tolerance and kkt_certified(
            problem, stepped.bounded, solution
        ):
            return solution, True
        z = x
    return solution, False


def kkt_certified(problem: qpsolvers.Problem, bounded: int, solution: BackendSolution) -> bool:
    """Whether DAQP's ``solution`` meets the KKT conditions of ``problem`` (a convex QP).

    Stationarity ``P z + q + A^T lambda = 0`` within :data:`STATIONARITY_TOLERANCE` times
    ``1 + |q| + |P z|``, and each non-zero multiplier's side (positive: the upper bound or row;
    negative: the lower bound) finite and active within :data:`ACTIVE_TOLERANCE`. Feasibility
    is DAQP's (``primal_tol``). ``bounded``: how many simple bounds lead the multipliers.
    """
    z, multipliers = solution.x, solution.multipliers
    if z is None or multipliers is None:
        return False
    Pz = problem.P @ z
    gradient = Pz + problem.q
    G = problem.G
    if bounded:
        gradient = gradient + multipliers[:bounded]
    if G is not None:
        gradient = gradient + G.T @ multipliers[bounded:]
    scale = 1.0 + float(np.abs(problem.q).max()) + float(np.abs(Pz).max())
    if float(np.abs(gradient).max()) > STATIONARITY_TOLERANCE * scale:
        return False
    values = multipliers.tolist()
    for i in multipliers.nonzero()[0].tolist():  # the active set: a few rows
        if i < bounded:
            value = float(z[i])
            side = problem.ub if values[i] > 0.0 else problem.lb
            bound = math.inf if side is None else float(side[i])
        elif G is not None and problem.h is not None and values[i] > 0.0:
            value, bound = float(G[i - bounded] @ z), float(problem.h[i - bounded])
        else:  # a row's lower side: there is none
            return False
        tolerance = ACTIVE_TOLERANCE * (1.0 + abs(bound))
        if not (math.isfinite(bound) and abs(value - bound) <= tolerance):
            return False
    return True


_Start = tuple[str, Callable[[], tuple[BackendSolution, bool]]]
"""A start to try: its name, and what gives it (with whether it is already certified)."""


def _starts(problem: qpsolvers.Problem, solver: str) -> Iterator[_Start]:
    """The starts to try, in order (each computed only if it is tried).

    The chosen backend first (on the regularised problem if it needs a positive-definite cost),
    then DAQP (a required dependency): its proximal-point steps (:func:`proximal_point`, which
    certify themselves), then the problem as it is at its tight and its own tolerance, then
    :data:`FALLBACK`.
    """

    def backend(name: str, build: Callable[[], qpsolvers.Problem], options: Mapping[str, float]
                ) -> Callable[[], tuple[BackendSolution, bool]]:  # fmt: skip
        return lambda: (solve_problem(for_backend(build(), name), name, daqp_options=options),
                        False)  # fmt: skip

    if solver in POSITIVE_DEFINITE_ONLY:
        yield solver, backend(solver, lambda: regularised(problem), {})
    elif solver not in ("daqp", FALLBACK):
        yield solver, backend(solver, lambda: problem, {})
    yield "daqp", lambda: proximal_point(problem)
    yield "daqp", backend("daqp", lambda: problem, DAQP_OPTIONS)
    yield "daqp", backend("daqp", lambda: problem, DAQP_LOOSE_OPTIONS)
    yield FALLBACK, backend(FALLBACK, lambda: problem, {})


def solve_least_squares(
    problem: LeastSquares,
    solver: str,
    feasible: FloatArray | None = None,
    unconstrained: FloatArray | None = None,
) -> BackendSolution:
    """The minimiser of ``problem``, certified.

    One variable: in closed form (:func:`_solve_scalar`). Otherwise, where the least-norm
    least-squares point meets every row it is the minimiser, and no backend is called (the
    usual case of a level whose rows are inactive). Otherwise each start (see the module
    docstring) that meets its rows within :data:`LOOSE_FEASIBILITY` is refined, and the first
    certified point is returned. ``feasible``, a point known to meet every row, is the last
    start: the active-set method needs no backend from there. ``unconstrained``, the least-norm
    least-squares point, where the caller has it.

    Returns:
        The certified minimiser, or no solution with the reason (no start, or none certified
        within the steps allowed: then the best point found is not passed off as optimal).
    """
    if problem.size == 1:
        return _solve_scalar(problem)
    M, c = problem.M, problem.c
    if unconstrained is None:
        unconstrained = least_norm_point(M, c)
    if problem.meets(unconstrained):  # the least-squares point is feasible: it is optimal
        return BackendSolution(unconstrained, "", 0)
    qp = problem.qp()
    rows: tuple[FloatArray, FloatArray] | None = None
    reason = "no backend gave a start"
    for backend, start in _starts(qp, solver):
        solution, certified = start()
        if solution.x is None:
            reason = solution.reason
            continue
        if certified:
            return solution
        if rows is None:
            rows = problem.unit_rows()
        G, h = rows
        result = _refined(M, c, G, h, solution.x)
        if result is not None:
            return result
        reason = f"{backend}'s start was not certified"
    if feasible is not None:
        G, h = problem.unit_rows() if rows is None else rows
        result = _refined(M, c, G, h, feasible, max_iterations=20 * (len(feasible) + len(h)))
        if result is not None:
            return result
        reason = "no start certified (the active-set method ran out of steps)"
    return BackendSolution(None, reason)


def _solve_scalar(problem: LeastSquares) -> BackendSolution:
    """One variable: :func:`scalar_minimiser` of the problem's ``p``, ``q``, bounds and rows."""
    column = problem.M[:, 0]
    y = scalar_minimiser(
        float(column @ column),
        float(column @ problem.c),
        -math.inf if problem.lb is None else float(problem.lb[0]),
        math.inf if problem.ub is None else float(problem.ub[0]),
        problem.G[:, 0].tolist(),
        problem.h.tolist(),
    )
    if y is None:
        return BackendSolution(None, INFEASIBLE_INTERVAL)
    return BackendSolution(np.full(1, y))


INFEASIBLE_INTERVAL = "the level's constraints are infeasible"
"""Why a level of one variable has no solution."""


def scalar_minimiser(
    p: float, q: float, low: float, high: float, slopes: list[float], rooms: list[float]
) -> float | None:
    """``min p y^2 / 2 + q y`` over ``low <= y <= high`` and every ``slope y <= room``.

    Exact: the unconstrained minimiser clipped to the interval the rows leave (with ``p = 0``,
    the point of the interval nearest 0); ``None`` where that interval is empty (beyond 1e-12).
    A row at a time: a level of one variable has few.
    """
    for g, h in zip(slopes, rooms, strict=True):
        if g > 0.0:
            high = min(high, h / g)
        elif g < 0.0:
            low = max(low, h / g)
        elif h < -1e-12:
            return None
    if low > high + 1e-12:
        return None
    unconstrained = -q / p if p > 0.0 else 0.0
    return min(max(unconstrained, low), high)


def least_norm_point(M: FloatArray, c: FloatArray) -> FloatArray:
    """The least-norm minimiser of ``||M z + c||`` (:class:`SingularValues`)."""
    return SingularValues(M).least_norm(c)


def _refined(
    M: FloatArray,
    c: FloatArray,
    G: FloatArray,
    h: FloatArray,
    z: FloatArray,
    max_iterations: int | None = None,
) -> BackendSolution | None:
    """The certified refinement of the start ``z``, or ``None``."""
    if (G @ z - h > LOOSE_FEASIBILITY * (1.0 + np.abs(h))).any():
        return None
    refined = active_set_refine(M, c, G, h, z, max_iterations)
    if not refined.certified:
        return None
    if (G @ refined.z - h > LOOSE_FEASIBILITY * (1.0 + np.abs(h))).any():
        return None
    return BackendSolution(refined.z, "", refined.iterations)
