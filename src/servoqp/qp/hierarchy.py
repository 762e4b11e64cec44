"""Strict hierarchy of any depth, each level with equality tasks and inequalities.

Level ``k`` has task rows ``A_k x + b_k`` (least squares) and soft rows ``C_k x <= d_k``
(satisfied as well as possible). Its *objective* is

    f_k(x) = ||A_k x + b_k||^2 + ||max(C_k x - d_k, 0)||^2

and the cascade's contract is the lexicographic optimum: for every level in order, ``f_k`` is
the least possible over the ``x`` that meet the hard bounds ``lb <= x <= ub`` and hard rows
``G x <= h`` and leave every upper level at its optimum. A level never fails because its own
rows conflict (its slacks take the conflict); only hard constraints that no ``x`` meets make a
hierarchy infeasible. Among the minimisers of the last level, the command is the one of least
norm.

How an upper level is held: its optimal residual ``A_j x + b_j`` and its optimal slacks are
unique, so its minimisers are exactly the ``x`` with ``A_j x = A_j x_j`` (the task rows and
the soft rows it leaves violated, ``w > 0``: these hold as equalities), and ``C_j x <= d_j +
w_j`` for the rows it meets. The equalities are held in a reduced space: level ``k`` solves for
``x = x_p + N y``, ``x_p`` the solution so far and ``N`` an orthonormal basis of the directions
the upper equalities leave free, so a lower level cannot move them and no equality is passed to
a backend. The inequalities are kept as rows whose right-hand sides are computed from ``x_p``
itself (``w = max(C x_p - d, 0)``), so ``y = 0`` always meets every held row exactly: round-off
in an upper level can never make a lower level's QP infeasible.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import qpsolvers
from scipy import sparse

from servoqp._validation import FloatArray, read_only
from servoqp.exceptions import ConfigError
from servoqp.qp.backends import BackendSolution, check_solver, solve_problem
from servoqp.qp.sources import (
    BoundsSource,
    InequalitySource,
    as_bound_sources,
    gather_bounds,
    gather_rows,
    task_rows,
)
from servoqp.qp.types import Bounds, Inequality
from servoqp.tasks.base import ControlContext, Task


@dataclass
class Level:
    """One level of the hierarchy.

    Attributes:
        tasks: Equality tasks, weighted among themselves by their ``weight``.
        inequalities: Inequalities, satisfied as well as possible (least-squares slacks).
        name: A label for results.
    """

    tasks: Sequence[Task] = ()
    inequalities: Sequence[InequalitySource] = ()
    name: str = ""


@dataclass(frozen=True)
class LevelResult:
    """What one level achieved, measured at the returned command.

    Attributes:
        name: The level's label.
        status: ``optimal``; ``empty`` (no rows this step); ``failed`` (its QP could not be
            solved: see the hierarchy's status); ``not solved`` (below a failed level).
        task_residual: ``||A_k x + b_k||`` at the returned command.
        slack: ``||max(C_k x - d_k, 0)||``: how far its soft rows are from being met.
    """

    name: str
    status: str
    task_residual: float
    slack: float

    @property
    def objective(self) -> float:
        """``f_k = ||A_k x + b_k||^2 + ||max(C_k x - d_k, 0)||^2`` (see the module docstring)."""
        return self.task_residual**2 + self.slack**2


@dataclass(frozen=True)
class HierarchyResult:
    """The outcome of a cascade.

    Attributes:
        qdot: The command (never NaN): the lexicographic optimum when :attr:`ok`; zeros when
            the hard constraints are infeasible; the solution of the levels above a failed one
            (it meets the hard constraints) otherwise.
        status: ``optimal``; ``infeasible: ...`` (the hard bounds or rows, named, admit no
            command); ``failed at level k (name): ...`` (a backend's numerical failure).
        levels: Every level's result, in order, measured at :attr:`qdot`.
        solve_time: Seconds in the backends, in all.
        problems: The QP of each stage solved, to save and replay.
        failed_level: The index of the level that failed, if one did.
    """

    qdot: FloatArray
    status: str
    levels: list[LevelResult]
    solve_time: float
    problems: list[qpsolvers.Problem] = field(default_factory=list)
    failed_level: int | None = None

    @property
    def ok(self) -> bool:
        """Whether every level was solved to its lexicographic optimum."""
        return self.status == "optimal"


RANK_TOLERANCE = 1e-10
"""A direction is free below a level when its singular value is below this (times ``max(1,
sigma_max)``)."""

BOUND_TOLERANCE = 1e-9
"""The most the returned command crosses a hard bound or hard row by (absolute)."""

DAQP_OPTIONS = MappingProxyType({"primal_tol": 1e-9})
"""DAQP's settings for the cascade: a primal tolerance at the contract's bound tolerance."""

DAQP_LOOSE_OPTIONS = MappingProxyType({"primal_tol": 1e-6})
"""DAQP's own primal tolerance: the second try where the tight one fails."""

TIE_BREAK = 1e-8
"""The regularisation of a level's first solve, relative to its cost's largest diagonal entry:
it keeps the minimiser bounded (a semi-definite cost has a set of them) and the QP well
conditioned; the polish then removes its bias."""

ACTIVE_TOLERANCE = 1e-9
"""A row is active at a backend's solution within this of its bound (times ``1 + |bound|``)."""

FACE_TOLERANCE = 1e-9
"""A backend's point is trusted when least squares on its face lowers the objective by less
than this (times ``1 + objective``)."""

LOOSE_FEASIBILITY = 1e-6
"""A backend's point that crosses its rows by more than this (times ``1 + |bound|``) is no
solution (DAQP's own primal tolerance)."""

DRIFT = 1e6
"""A backend's point is not trusted beyond this times the data's scale (a semi-definite cost
lets it drift along a direction no cost or row sees)."""

FALLBACK = "clarabel"
"""The interior-point backend a level falls back to where the chosen one fails or stops short
(semi-definite costs and degenerate faces are its strength)."""

PROJECTION_OPTIONS = MappingProxyType({"primal_tol": 1e-12})
"""DAQP's settings for the projections on the hard set (``P = I``: exact active set)."""

LEVEL, PROJECTION = "level", "projection"
"""The two kinds of stage: a level's QP (the chosen backend), a projection (always DAQP)."""

POSITIVE_DEFINITE_ONLY = frozenset({"quadprog"})
"""Backends that need a positive-definite cost: they get ``1e-12 I`` added (approximate)."""


def _norm(vector: FloatArray) -> float:
    return math.sqrt(float(vector @ vector))


def _crossing(stacked: StackedHierarchy, x: FloatArray) -> float:
    """How far ``x`` crosses a hard bound or hard row (0 if it meets them all)."""
    excess = max(0.0, float(np.max(stacked.lb - x, initial=0.0)))
    excess = max(excess, float(np.max(x - stacked.ub, initial=0.0)))
    if len(stacked.hard.h):
        excess = max(excess, float(np.max(stacked.hard.G @ x - stacked.hard.h)))
    return excess


def _null_space(matrix: FloatArray, tol: float = 1e-10) -> FloatArray:
    """An orthonormal basis (as columns) of the null space of ``matrix``.

    A ``(r - 1) x r`` matrix of full rank (a task one row short of the free directions, as the
    paper's visual task on the four inputs) has the vector of its signed maximal minors as its
    null space, which is cheaper than an SVD; any other shape, or a rank-deficient one, takes the
    SVD.
    """
    rows, cols = matrix.shape
    if rows == 0:
        return np.eye(cols)
    if rows == cols - 1 and cols > 1:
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


def narrow_interval(low: float, high: float, slope: float, room: float) -> tuple[float, float]:
    """``[low, high]`` intersected with ``{y : slope y <= room}`` (empty: ``low > high``)."""
    if slope > 0.0:
        return low, min(high, room / slope)
    if slope < 0.0:
        return max(low, room / slope), high
    if room < -1e-12:
        return math.inf, -math.inf
    return low, high


def _solve_scalar(problem: qpsolvers.Problem) -> BackendSolution:
    """A level with one free direction: ``min p y^2 / 2 + q y`` on an interval, in closed form.

    Exact, whatever the backend: the unconstrained minimiser clipped to the interval that the
    rows (and bounds) leave (with ``p = 0``, the point of the interval nearest 0); infeasible if
    that interval is empty (beyond 1e-12).
    """
    # qpsolvers may hand back a one-variable problem's vectors as 0-d arrays: ravel them.
    p, q = float(np.ravel(problem.P)[0]), float(np.ravel(problem.q)[0])
    low = -math.inf if problem.lb is None else float(np.ravel(problem.lb)[0])
    high = math.inf if problem.ub is None else float(np.ravel(problem.ub)[0])
    if problem.G is not None and problem.h is not None:
        G, h_all = np.reshape(problem.G, (-1, 1)), np.ravel(problem.h)
        for g, h in zip(G[:, 0].tolist(), h_all.tolist(), strict=True):
            low, high = narrow_interval(low, high, g, h)
    if low > high + 1e-12:
        return BackendSolution(None, "the level's constraints are infeasible")
    unconstrained = -q / p if p > 0.0 else 0.0
    return BackendSolution(np.array([min(max(unconstrained, low), high)]))


@functools.cache
def _deleted_columns(cols: int) -> np.ndarray:
    """``[[j for j != i] for i]`` (cols x cols - 1): the columns of each maximal minor."""
    return read_only(np.array([[j for j in range(cols) if j != i] for i in range(cols)]))


@functools.cache
def _alternating_signs(cols: int) -> np.ndarray:
    return read_only(np.array([(-1.0) ** i for i in range(cols)]))


@dataclass(frozen=True)
class StackedLevel:
    """One level's rows at one step: tasks ``||A x + b||^2 / 2`` and soft rows ``G x <= h``.

    Attributes:
        name: The level's label.
        A: Task rows, each task's scaled by ``sqrt(weight)`` (k x n).
        b: ``-sqrt(weight) (-gain e - de/dt)``: the residual is ``A x + b`` (k,).
        soft: The level's inequalities (m x n).
    """

    name: str
    A: FloatArray
    b: FloatArray
    soft: Inequality


@dataclass(frozen=True)
class StackedHierarchy:
    """The hierarchy's data at one step, before any solver sees it (save it to replay a step).

    Attributes:
        lb: Hard lower bounds on ``qdot`` (n,), ``-inf`` where none.
        ub: Hard upper bounds (n,), ``inf`` where none.
        hard: Hard rows ``G qdot <= h``.
        levels: The levels, highest priority first.
    """

    lb: FloatArray
    ub: FloatArray
    hard: Inequality
    levels: list[StackedLevel]


def solve_semidefinite(problem: qpsolvers.Problem) -> BackendSolution:
    """A convex QP whose cost may be only semi-definite, by DAQP.

    DAQP regularises a singular cost itself (proximal iterations); where it fails at the
    cascade's tight primal tolerance, its own (1e-6) is tried (the cascade's last check takes
    back what that crosses).
    """
    solution = solve_problem(problem, "daqp", daqp_options=DAQP_OPTIONS)
    if solution.x is None:
        solution = solve_problem(problem, "daqp", daqp_options=DAQP_LOOSE_OPTIONS)
    return solution


def regularised(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    """``problem`` with ``TIE_BREAK * scale * I`` added to its cost.

    ``scale`` is the cost's largest diagonal entry, at least 1: a bounded, well-conditioned
    minimiser, biased by ``O(TIE_BREAK)``.
    """
    P = problem.P
    scale = max(1.0, float(np.max(np.abs(np.diag(P)))))
    return qpsolvers.Problem(
        P + TIE_BREAK * scale * np.eye(P.shape[0]), problem.q, problem.G, problem.h, None, None,
        problem.lb, problem.ub,
    )  # fmt: skip


def polish_on_active_set(
    problem: qpsolvers.Problem, M: FloatArray, c: FloatArray, z: FloatArray
) -> tuple[FloatArray, bool]:
    """The exact minimiser of ``||M z + c||^2`` on the face of the feasible set ``z`` lies on.

    A backend solves a level's QP through ``P = M^T M``, whose conditioning is ``M``'s squared,
    and a proximal solve of a singular ``P`` stops short: either can leave the level's objective
    far above its optimum when that optimum is small against the data (a residual that
    cancels). The constraints active at ``z`` (rows within :data:`ACTIVE_TOLERANCE` of their
    bound) are held as equalities, and ``||M z + c||`` is minimised on them by least squares
    on ``M`` itself (a basis of their null space, then ``lstsq``). The result is kept only if it
    meets every constraint and lowers the objective; otherwise ``z`` is returned unchanged.

    Returns:
        The polished point, and whether it is trusted: False when least squares on the face
        does better than ``z`` by more than :data:`FACE_TOLERANCE` but leaves the feasible set
        (``z`` then sits on the wrong face: the backend stopped short).
    """
    G, h = problem.G, problem.h
    size = len(z)
    lb = problem.lb if problem.lb is not None else np.full(size, -np.inf)
    ub = problem.ub if problem.ub is not None else np.full(size, np.inf)
    rows, values = [], []
    if G is not None and h is not None:
        active = G @ z >= h - ACTIVE_TOLERANCE * (1.0 + np.abs(h))
        rows.append(G[active])
        values.append(h[active])
    with np.errstate(invalid="ignore"):  # an infinite bound is never active
        at_lower = np.isfinite(lb) & (z <= lb + ACTIVE_TOLERANCE * (1.0 + np.abs(lb)))
        at_upper = np.isfinite(ub) & (z >= ub - ACTIVE_TOLERANCE * (1.0 + np.abs(ub)))
    fixed = at_lower | at_upper
    rows.append(np.eye(size)[fixed])
    values.append(np.where(at_lower, lb, ub)[fixed])
    E, e = np.vstack(rows), np.concatenate(values)
    if E.shape[0]:
        z0 = np.linalg.lstsq(E, e, rcond=RANK_TOLERANCE)[0]
        Z = _null_space(E, RANK_TOLERANCE)
    else:
        z0, Z = np.zeros(size), np.eye(size)
    if Z.shape[1] == 0:
        return z, True
    # The cascade's rank tolerance, not machine precision: a direction the task barely sees
    # is not worth a step that would move the levels above by its round-off.
    t = np.linalg.lstsq(M @ Z, -(M @ z0 + c), rcond=RANK_TOLERANCE)[0]
    candidate = z0 + Z @ t
    r_before, r_after = M @ z + c, M @ candidate + c
    before, after = float(r_before @ r_before), float(r_after @ r_after)
    # No better than z (a tie: the least-norm point of the face is still preferred, a backend
    # may drift along a direction no cost or row sees) or much better (z stopped short).
    tie = after >= before - FACE_TOLERANCE * (1.0 + before)
    if after > before + FACE_TOLERANCE * (1.0 + before):
        return z, True
    slack = 1e-12 * (1.0 + np.abs(candidate))
    feasible = not (np.any(candidate < lb - slack) or np.any(candidate > ub + slack))
    if feasible and G is not None and h is not None:
        feasible = not np.any(G @ candidate > h + 1e-12 * (1.0 + np.abs(h)))
    if not feasible:
        return z, tie
    return np.asarray(np.clip(candidate, lb, ub), dtype=np.float64), True


def _crosses(problem: qpsolvers.Problem, z: FloatArray, tolerance: float) -> bool:
    """Whether ``z`` crosses a row or bound of ``problem`` by more than ``tolerance``.

    The tolerance is relative: times ``1 + |bound|``.
    """
    if problem.G is not None and problem.h is not None:
        h = problem.h
        if np.any(problem.G @ z > h + tolerance * (1.0 + np.abs(h))):
            return True
    with np.errstate(invalid="ignore"):
        if problem.lb is not None and np.any(
            z < problem.lb - tolerance * (1.0 + np.abs(problem.lb))
        ):
            return True
        if problem.ub is not None and np.any(
            z > problem.ub + tolerance * (1.0 + np.abs(problem.ub))
        ):
            return True
    return False


def _data_scale(problem: qpsolvers.Problem, c: FloatArray) -> float:
    """The size of a level's data: its right-hand sides, finite bounds and residual."""
    parts = [1.0, float(np.max(np.abs(c), initial=0.0))]
    if problem.h is not None:
        parts.append(float(np.max(np.abs(problem.h), initial=0.0)))
    for bound in (problem.lb, problem.ub):
        if bound is not None:
            finite = bound[np.isfinite(bound)]
            parts.append(float(np.max(np.abs(finite), initial=0.0)))
    return max(parts)


def _objective(M: FloatArray, c: FloatArray, z: FloatArray) -> float:
    residual = M @ z + c
    return float(residual @ residual)


def _sparse(problem: qpsolvers.Problem) -> qpsolvers.Problem:
    """``problem`` with its matrices in CSC form (what the sparse backends take)."""
    G = None if problem.G is None else sparse.csc_matrix(problem.G)
    return qpsolvers.Problem(
        sparse.csc_matrix(problem.P), problem.q, G, problem.h, None, None, problem.lb, problem.ub
    )


def _least_squares_rows(AN: FloatArray, m: int, regularisation: float) -> FloatArray:
    """``M`` with a level's cost ``||M [y w] + c||^2``.

    ``[[A N, 0], [0, I_m]]``, and ``sqrt(damping) [I_r, 0]`` below when damped.
    """
    k, r = AN.shape
    if m == 0 and regularisation == 0.0:
        return AN
    extra = r if regularisation else 0
    M = np.zeros((k + m + extra, r + m))
    M[:k, :r] = AN
    M[k : k + m, r:] = np.eye(m)
    if extra:
        M[k + m :, :r] = math.sqrt(regularisation) * np.eye(r)
    return M


_Runner = Callable[..., BackendSolution]
"""Solves one stage's problem (and keeps it and its time)."""


class _Stage:
    """One QP of the cascade in the reduced variables ``y`` (``x = x_p + N y``) and slacks ``w``.

    Holds what every stage shares: the hard bounds, the rows held so far and the basis ``N``;
    :meth:`problem` writes a stage's ``qpsolvers.Problem`` from its cost and soft rows.
    """

    def __init__(self, stacked: StackedHierarchy) -> None:
        self.lb, self.ub = stacked.lb, stacked.ub
        self.held_G, self.held_h = stacked.hard.G, stacked.hard.h
        self.N: FloatArray | None = None  # None: the identity
        self._finite: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def free(self) -> int:
        """How many directions the levels so far leave free."""
        return len(self.lb) if self.N is None else self.N.shape[1]

    def reduce(self, matrix: FloatArray) -> FloatArray:
        """``matrix N``: rows over ``x`` as rows over ``y``."""
        return matrix if self.N is None else matrix @ self.N

    def problem(
        self,
        x_p: FloatArray,
        P_y: FloatArray,
        q_y: FloatArray,
        soft_G: FloatArray,
        soft_h: FloatArray,
    ) -> qpsolvers.Problem:
        """``min [y w]^T blkdiag(P_y, I) [y w] / 2 + q_y^T y`` under every row of the stage.

        The rows: the hard and held rows, the bounds, ``soft_G y - w <= soft_h`` and ``w >= 0``.

        Every held row's room ``h - G x_p`` and every bound's ``ub - x_p``, ``x_p - lb`` is
        clipped at 0: ``y = 0`` meets them even where ``x_p`` crosses one by round-off (the
        final safeguard of the cascade takes that back).
        """
        r, m = P_y.shape[0], soft_G.shape[0]
        held_rows = self.reduce(self.held_G)
        held_room = np.maximum(self.held_h - self.held_G @ x_p, 0.0)
        G_parts, h_parts = [held_rows], [held_room]
        z_lb: FloatArray | None
        z_ub: FloatArray | None
        if self.N is None:
            z_lb = np.minimum(self.lb - x_p, 0.0)
            z_ub = np.maximum(self.ub - x_p, 0.0)
        else:
            if self._finite is None:
                self._finite = (np.isfinite(self.ub), np.isfinite(self.lb))
            finite_u, finite_l = self._finite
            G_parts += [self.N[finite_u], -self.N[finite_l]]
            h_parts += [
                np.maximum((self.ub - x_p)[finite_u], 0.0),
                np.maximum((x_p - self.lb)[finite_l], 0.0),
            ]
            z_lb = z_ub = None
        if m:
            P = np.zeros((r + m, r + m))
            P[:r, :r] = P_y
            P[r:, r:] = np.eye(m)
            q = np.concatenate((q_y, np.zeros(m)))
            G_parts = [np.hstack((part, np.zeros((part.shape[0], m)))) for part in G_parts]
            G_parts.append(np.hstack((soft_G, -np.eye(m))))
            h_parts.append(soft_h)
            z_lb = np.concatenate((np.full(r, -np.inf) if z_lb is None else z_lb, np.zeros(m)))
            z_ub = np.concatenate(
                (np.full(r, np.inf) if z_ub is None else z_ub, np.full(m, np.inf))
            )
        else:
            P, q = P_y, q_y
        G = G_parts[0] if len(G_parts) == 1 else np.vstack(G_parts)
        h = h_parts[0] if len(h_parts) == 1 else np.concatenate(h_parts)
        has_rows = G.shape[0] > 0
        return qpsolvers.Problem(
            P, q, G if has_rows else None, h if has_rows else None, None, None, z_lb, z_ub
        )

    def hold(self, equalities: FloatArray, rows: FloatArray, room: FloatArray) -> None:
        """Hold a solved level below: ``equalities`` in the basis, ``rows x <= room`` as rows."""
        if equalities.shape[0]:
            basis = _null_space(self.reduce(equalities), RANK_TOLERANCE)
            self.N = basis if self.N is None else self.N @ basis
        if rows.shape[0]:
            self.held_G = np.vstack((self.held_G, rows))
            self.held_h = np.concatenate((self.held_h, room))


class HierarchicalQP:
    """A strict hierarchy, solved to its lexicographic optimum (see the module docstring).

    Args:
        levels: From the highest priority to the lowest.
        bounds: Hard bounds on ``qdot``: fixed :class:`Bounds`, or functions of the context
            (intersected).
        inequalities: Hard rows ``G qdot <= h``.
        damping: ``damping ||y||^2 / 2`` added to every level's cost (damped least squares:
            smaller velocities near a singularity, at the price of each level's optimum by
            ``O(damping)``); 0 (the default) keeps the exact lexicographic optimum.
        solver: A qpsolvers backend name (daqp is called directly).
    """

    def __init__(
        self,
        levels: Sequence[Level],
        *,
        bounds: Bounds | BoundsSource | Sequence[BoundsSource] | None = None,
        inequalities: Sequence[InequalitySource] = (),
        damping: float = 0.0,
        solver: str = "daqp",
    ) -> None:
        if not (math.isfinite(damping) and damping >= 0.0):
            raise ConfigError(f"hierarchy: damping must be >= 0 and finite, got {damping}.")
        self.levels = list(levels)
        self.bound_sources = as_bound_sources(bounds)
        self.hard_sources = list(inequalities)
        self.damping = float(damping)
        self.solver = check_solver(solver)
        self._regularisation = self.damping + (
            1e-12 if self.solver in POSITIVE_DEFINITE_ONLY else 0.0
        )

    def stack(self, context: ControlContext) -> StackedHierarchy:
        """Evaluate every task and constraint of this step."""
        n = context.nu
        hard_bounds = gather_bounds(self.bound_sources, context)
        lb = hard_bounds.lb if hard_bounds is not None else np.full(n, -np.inf)
        ub = hard_bounds.ub if hard_bounds is not None else np.full(n, np.inf)
        levels = []
        for index, level in enumerate(self.levels):
            A, b = task_rows(level.tasks, context)
            levels.append(
                StackedLevel(
                    level.name or f"level {index}", A, b, gather_rows(level.inequalities, context)
                )
            )
        return StackedHierarchy(lb, ub, gather_rows(self.hard_sources, context), levels)

    def solve(self, context: ControlContext) -> HierarchyResult:
        """Solve the hierarchy for this step."""
        return self.solve_stacked(self.stack(context))

    def _first_try(self, problem: qpsolvers.Problem) -> BackendSolution:
        if self.solver == "daqp":
            return solve_semidefinite(problem)
        return solve_problem(problem, self.solver, daqp_options=DAQP_OPTIONS)

    def _solve_level(
        self, problem: qpsolvers.Problem, M: FloatArray, c: FloatArray
    ) -> BackendSolution:
        """One level's QP ``min ||M z + c||^2 / 2`` under its rows, solved exactly.

        One free direction: in closed form. Otherwise candidates, each polished by
        :func:`polish_on_active_set`: the chosen backend's solution, returned at once when the
        polish trusts it and it stays within :data:`DRIFT` of the data's scale; else DAQP on
        the :func:`regularised` problem and :data:`FALLBACK`. The candidate of least objective
        is kept (of least norm among those within :data:`FACE_TOLERANCE` of it).
        """
        if problem.P.shape[0] == 1:  # one free direction and no slack: in closed form
            return _solve_scalar(problem)
        first = self._first_try(problem)
        if first.x is not None and _crosses(problem, first.x, LOOSE_FEASIBILITY):
            first = BackendSolution(None, f"{self.solver} returned a point that crosses its rows")
        scale = _data_scale(problem, c)
        candidates: list[FloatArray] = []
        if first.x is not None:
            z, trusted = polish_on_active_set(problem, M, c, first.x)
            if trusted and float(np.max(np.abs(z), initial=0.0)) <= DRIFT * scale:
                return BackendSolution(z, "", first.iterations)
            candidates.append(z)
        for retry, solver, options in (
            (regularised(problem), "daqp", DAQP_OPTIONS),
            (_sparse(problem), FALLBACK, DAQP_OPTIONS),
        ):
            solution = solve_problem(retry, solver, daqp_options=options)
            if solution.x is not None:
                candidates.append(polish_on_active_set(problem, M, c, solution.x)[0])
        if not candidates:
            return first
        objectives = [_objective(M, c, z) for z in candidates]
        least = min(objectives)
        near = [
            z
            for z, f in zip(candidates, objectives, strict=True)
            if f <= least + FACE_TOLERANCE * (1.0 + least)
        ]
        return BackendSolution(min(near, key=lambda z: float(z @ z)))

    def solve_stacked(self, stacked: StackedHierarchy) -> HierarchyResult:
        """Solve a hierarchy already evaluated (from :meth:`stack`, or saved and replayed).

        The cascade: a start that meets the hard constraints; one QP per level in the
        directions the levels above leave free (see the module docstring); the least-norm
        command among the last level's minimisers; a last check that no hard bound or row is
        crossed by more than :data:`BOUND_TOLERANCE`.
        """
        n = len(stacked.lb)
        problems: list[qpsolvers.Problem] = []
        clock = [0.0]

        def run(
            problem: qpsolvers.Problem,
            kind: str = LEVEL,
            M: FloatArray | None = None,
            c: FloatArray | None = None,
        ) -> BackendSolution:
            problems.append(problem)
            start = time.perf_counter()
            if kind == PROJECTION:
                solution = solve_problem(problem, "daqp", daqp_options=PROJECTION_OPTIONS)
            elif M is not None and c is not None:
                solution = self._solve_level(problem, M, c)
            else:
                solution = self._first_try(problem)
            clock[0] += time.perf_counter() - start
            return solution

        x_p = np.zeros(n)
        if _crossing(stacked, x_p) > 0.0:  # zero is not a command the hard constraints allow
            start = self._hard_point(stacked, run)
            if start is None:
                reason = self._why_infeasible(stacked, run)
                return self._result(stacked, np.zeros(n), f"infeasible: {reason}", [], problems,
                                    clock[0], None)  # fmt: skip
            x_p = start
        stage = _Stage(stacked)
        statuses: list[str] = []
        status, failed = "optimal", None
        for index, level in enumerate(stacked.levels):
            A, b, C, d = level.A, level.b, level.soft.G, level.soft.h
            if A.shape[0] == 0 and C.shape[0] == 0:
                statuses.append("empty")
                continue
            r = stage.free
            if r == 0:  # one command is left: it is this level's optimum
                statuses.append("optimal")
                continue
            AN = stage.reduce(A)
            if stage.N is not None and A.shape[0]:
                # A row in the span of the equalities above cannot move: numerically zero.
                seen = np.linalg.norm(AN, axis=1) > RANK_TOLERANCE * np.maximum(
                    1.0, np.linalg.norm(A, axis=1)
                )
                if not np.all(seen):
                    AN = AN * seen[:, None]
                if not np.any(seen) and C.shape[0] == 0:  # fixed by the levels above
                    statuses.append("optimal")
                    continue
            residual = A @ x_p + b
            P_y = AN.T @ AN
            if self._regularisation:
                P_y = P_y + self._regularisation * np.eye(r)
            problem = stage.problem(x_p, P_y, AN.T @ residual, stage.reduce(C), d - C @ x_p)
            M = _least_squares_rows(AN, C.shape[0], self._regularisation)
            c = np.concatenate((residual, np.zeros(M.shape[0] - len(residual))))
            solution = run(problem, LEVEL, M, c)
            if solution.x is None:
                statuses.append("failed")
                status, failed = (
                    f"failed at level {index} ({level.name}): {solution.reason}",
                    index,
                )
                break
            y = solution.x[:r]
            x_p = x_p + (y if stage.N is None else stage.N @ y)
            statuses.append("optimal")
            # Hold this level below: its task rows in the basis, its soft rows as rows at the
            # slack x_p itself gives them.
            excess = C @ x_p - d
            stage.hold(A, C, d + np.maximum(excess, 0.0))
        if failed is None and stage.free:
            x_p = self._least_norm(stage, x_p, run)
        x = self._safeguard(stacked, x_p, run)
        crossing = _crossing(stacked, x)
        if crossing > BOUND_TOLERANCE and status == "optimal":
            status = f"failed: the command crosses a hard bound or row by {crossing:.3g}"
        statuses += ["not solved"] * (len(stacked.levels) - len(statuses))
        return self._result(stacked, x, status, statuses, problems, clock[0], failed)

    def _least_norm(self, stage: _Stage, x_p: FloatArray, run: _Runner) -> FloatArray:
        """The command of least norm among the last level's minimisers (``P = I``)."""
        r = stage.free
        N = stage.N
        q = x_p if N is None else N.T @ x_p
        solution = run(stage.problem(x_p, np.eye(r), q, np.zeros((0, r)), np.zeros(0)))
        if solution.x is None:  # the minimiser found is kept: it is as optimal
            return x_p
        return x_p + (solution.x if N is None else N @ solution.x)

    def _hard_point(self, stacked: StackedHierarchy, run: _Runner) -> FloatArray | None:
        """The command nearest zero that meets the hard bounds and rows (``None``: none does)."""
        n = len(stacked.lb)
        if np.any(stacked.lb > stacked.ub):
            return None
        G = stacked.hard.G if len(stacked.hard.h) else None
        h = stacked.hard.h if len(stacked.hard.h) else None
        problem = qpsolvers.Problem(
            np.eye(n), np.zeros(n), G, h, None, None, stacked.lb, stacked.ub
        )
        solution = run(problem, PROJECTION)
        if solution.x is None or _crossing(stacked, solution.x) > BOUND_TOLERANCE:
            return None
        return np.clip(solution.x, stacked.lb, stacked.ub)

    def _why_infeasible(self, stacked: StackedHierarchy, run: _Runner) -> str:
        """Which hard bound or row admits no command (for the status)."""
        lb, ub = stacked.lb, stacked.ub
        crossed = np.flatnonzero(lb > ub)
        if crossed.size:
            i = int(crossed[0])
            return (
                f"input {i} has a lower bound {lb[i]:.6g} above its upper bound {ub[i]:.6g}"
                f" ({crossed.size} such input{'s' if crossed.size > 1 else ''}); the command"
                " is zero"
            )
        # The rows' least violation within the bounds: min ||s||^2 with G x - s <= h.
        G, h = stacked.hard.G, stacked.hard.h
        n, m = G.shape[1], G.shape[0]
        P = np.eye(n + m)
        P[:n, :n] *= 1e-6
        problem = qpsolvers.Problem(
            P, np.zeros(n + m), np.hstack((G, -np.eye(m))), h, None, None,
            np.concatenate((lb, np.full(m, -np.inf))), np.concatenate((ub, np.full(m, np.inf))),
        )  # fmt: skip
        solution = run(problem, PROJECTION)
        if solution.x is None:
            return "the hard bounds and rows admit no command; the command is zero"
        violation = G @ solution.x[:n] - h
        worst = int(np.argmax(violation))
        return (
            f"the hard rows cannot all be met within the bounds: row {worst} by at least"
            f" {max(float(violation[worst]), 0.0):.3g} ({int(np.sum(violation > 1e-9))} row(s)"
            " in conflict); the command is zero"
        )

    def _safeguard(self, stacked: StackedHierarchy, x: FloatArray, run: _Runner) -> FloatArray:
        """``x``, or its projection on the hard set if it crosses it (a backend's tolerance).

        Bounds alone: clipped (each input moves by its own crossing, no more). Hard rows: the
        nearest point of the hard set, by DAQP (a strongly convex problem, solved exactly).
        """
        x = np.clip(x, stacked.lb, stacked.ub)
        if _crossing(stacked, x) <= BOUND_TOLERANCE:
            return x
        n = len(x)
        problem = qpsolvers.Problem(
            np.eye(n), -x, stacked.hard.G, stacked.hard.h, None, None, stacked.lb, stacked.ub
        )
        solution = run(problem, PROJECTION)
        if solution.x is None:
            return np.clip(x, stacked.lb, stacked.ub)
        return np.clip(solution.x, stacked.lb, stacked.ub)

    @staticmethod
    def _result(
        stacked: StackedHierarchy,
        x: FloatArray,
        status: str,
        statuses: list[str],
        problems: list[qpsolvers.Problem],
        solve_time: float,
        failed: int | None,
    ) -> HierarchyResult:
        statuses = statuses or ["not solved"] * len(stacked.levels)
        levels = []
        for level, level_status in zip(stacked.levels, statuses, strict=True):
            residual = _norm(level.A @ x + level.b) if len(level.b) else 0.0
            slack = (
                _norm(np.maximum(level.soft.G @ x - level.soft.h, 0.0))
                if len(level.soft.h)
                else 0.0
            )
            levels.append(LevelResult(level.name, level_status, residual, slack))
        return HierarchyResult(x, status, levels, solve_time, problems, failed)
