"""Strict hierarchy of any depth, each level with equality tasks and inequalities.

Level ``k`` minimises, over ``x = qdot`` and slacks ``w_k``,

    ||A_k x + b_k||^2 / 2 + ||w_k||^2 / 2
    subject to hard bounds and hard rows,
               G_k x - w_k <= h_k,  w_k >= 0                 (this level's inequalities, soft)
               A_j x = A_j x_j*             for every j < k  (their tasks keep their optimum)
               G_j x <= h_j + w_j*          for every j < k  (their optimal slacks)

so a lower level cannot degrade an upper one. It is solved as a cascade of QPs: level ``k``
solves for ``x = x_p + N y`` in the null space ``N`` of the task rows above it (``A_j x =
A_j x_j*`` is exactly the set of minimisers of level ``j``'s least squares), with the slack
inequalities above kept as rows and ``eps ||x||^2 / 2`` keeping each QP strictly convex. No
equality is ever passed to a backend.

If a level cannot be solved, the solution of the levels above it is kept (it satisfies the hard
constraints); if the first level fails, the command is zero and the status says why.
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import qpsolvers

from servoqp._validation import FloatArray, read_only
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
    """What one level achieved.

    Attributes:
        name: The level's label.
        status: ``optimal``, ``failed`` or ``empty``.
        task_residual: ``||A_k x + b_k||`` at the final solution.
        slack: ``||w_k||`` of this level's inequalities.
    """

    name: str
    status: str
    task_residual: float
    slack: float


@dataclass(frozen=True)
class HierarchyResult:
    """The outcome of a cascade.

    Attributes:
        qdot: The solution (never NaN).
        status: ``optimal`` if every level was solved, else ``failed at level k: ...``.
        levels: Per-level results, in order.
        solve_time: Seconds in the backends, in all.
        problems: The problem of each level, to save and replay.
    """

    qdot: FloatArray
    status: str
    levels: list[LevelResult]
    solve_time: float
    problems: list[qpsolvers.Problem] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        """Whether every level was solved."""
        return self.status == "optimal"


_NO_SLACK = np.zeros(0)


def _norm(vector: FloatArray) -> float:
    return math.sqrt(float(vector @ vector))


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
    rows (and bounds) leave; infeasible if that interval is empty (beyond 1e-12).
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
    return BackendSolution(np.array([min(max(-q / p, low), high)]))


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


class HierarchicalQP:
    """A strict hierarchy (see the module docstring).

    Args:
        levels: From the highest priority to the lowest.
        bounds: Hard bounds on ``qdot``: fixed :class:`Bounds`, or functions of the context
            (intersected).
        inequalities: Hard rows ``G qdot <= h``.
        epsilon: Regularisation ``eps ||x||^2 / 2`` of every level of the cascade (> 0, small).
        solver: A qpsolvers backend name (daqp is called directly).
        polish: Replace a level's solution by the exact minimum-norm least-squares step when
            nothing is active at it (removes the ``eps`` bias; costs a least-squares solve).
    """

    def __init__(
        self,
        levels: Sequence[Level],
        *,
        bounds: Bounds | BoundsSource | Sequence[BoundsSource] | None = None,
        inequalities: Sequence[InequalitySource] = (),
        epsilon: float = 1e-9,
        solver: str = "daqp",
        polish: bool = True,
    ) -> None:
        self.levels = list(levels)
        self.bound_sources = as_bound_sources(bounds)
        self.hard_sources = list(inequalities)
        self.epsilon = float(epsilon)
        self.solver = check_solver(solver)
        self.polish = polish
        self._eps_eyes: dict[int, FloatArray] = {}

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
        stacked = self.stack(context)
        return self._solve_cascade(stacked)

    @staticmethod
    def _results(stacked: StackedHierarchy, x: FloatArray) -> list[LevelResult]:
        results = []
        for level in stacked.levels:
            if len(level.b) + len(level.soft.h) == 0:
                results.append(LevelResult(level.name, "empty", 0.0, 0.0))
                continue
            residual = float(np.linalg.norm(level.A @ x + level.b)) if len(level.b) else 0.0
            slack = (
                float(np.linalg.norm(np.maximum(level.soft.G @ x - level.soft.h, 0.0)))
                if len(level.soft.h)
                else 0.0
            )
            results.append(LevelResult(level.name, "optimal", residual, slack))
        return results

    @staticmethod
    def _polish(
        problem: qpsolvers.Problem,
        AN: FloatArray,
        residual: FloatArray,
        y: FloatArray,
        w: FloatArray,
    ) -> tuple[FloatArray, FloatArray]:
        """The exact solution of a level where nothing is active, if the backend's is such.

        With no bound, row or slack active, the level's optimum (as ``eps -> 0``) is the
        minimum-norm least-squares step ``y = -(A N)^+ (A x_p + b)``, which backends compute
        poorly when ``A N`` is rank-deficient (the QP's ``P`` is then nearly singular). It is
        kept only if feasible.
        """
        tol = 1e-7
        r = len(y)
        z = np.concatenate((y, w))
        lb = problem.lb if problem.lb is not None else np.full(len(z), -np.inf)
        ub = problem.ub if problem.ub is not None else np.full(len(z), np.inf)
        G, h = problem.G, problem.h
        at_bound = ((z <= lb + tol) & np.isfinite(lb)) | ((z >= ub - tol) & np.isfinite(ub))
        if np.any(w > tol) or np.any(at_bound):
            return y, w
        if G is not None and h is not None and np.any(G @ z >= h - tol):
            return y, w
        exact = np.linalg.lstsq(AN, -residual, rcond=None)[0] if AN.shape[0] else np.zeros(r)
        candidate = np.concatenate((exact, w))
        if np.any(candidate < lb - 1e-12) or np.any(candidate > ub + 1e-12):
            return y, w
        if G is not None and h is not None and np.any(G @ candidate > h + 1e-12):
            return y, w
        return np.asarray(exact, dtype=np.float64), w

    def _eps_eye(self, r: int) -> FloatArray:
        if r not in self._eps_eyes:
            self._eps_eyes[r] = self.epsilon * np.eye(r)
        return self._eps_eyes[r]

    def _solve_cascade(self, stacked: StackedHierarchy) -> HierarchyResult:
        """A cascade of QPs, one per level.

        Level ``k`` solves for ``x = x_p + N y``: ``x_p`` is the solution of the levels above and
        the columns of ``N`` span the directions they leave free (the null space of their task
        rows), so a lower level cannot change what an upper one achieved, and no equality is
        ever passed to a backend. Until a level has task rows, ``N = I`` and the bounds are
        passed as bounds; below, they become rows in ``y``. The last level needs no null space.
        """
        n = len(stacked.lb)
        lb, ub, hard = stacked.lb, stacked.ub, stacked.hard
        x_p = np.zeros(n)
        N: FloatArray | None = None  # None: the identity
        finite: tuple[np.ndarray, np.ndarray] | None = None  # bounds with a limit, when needed
        kept_G, kept_h = hard.G, hard.h  # hard rows, then upper levels' rows with their slacks
        problems: list[qpsolvers.Problem] = []
        records: list[tuple[str, str, FloatArray, FloatArray, FloatArray]] = []
        solve_time = 0.0
        status = "optimal"
        last = len(stacked.levels) - 1
        solved = 0  # levels solved so far (x_p = 0 before the first)
        for index, level in enumerate(stacked.levels):
            name, A, b, soft = level.name, level.A, level.b, level.soft
            m = soft.G.shape[0]
            r = n if N is None else N.shape[1]
            if (A.shape[0] == 0 and m == 0) or r == 0:
                records.append((name, "empty" if r else "optimal", A, b, np.zeros(m)))
                continue
            AN = A if N is None else A @ N
            residual = b if solved == 0 else A @ x_p + b
            kept_GN = kept_G if N is None else kept_G @ N
            if m == 0:
                P = AN.T @ AN + self._eps_eye(r)
                q = AN.T @ residual
                G_parts = [kept_GN]
            else:
                P = np.zeros((r + m, r + m))
                P[:r, :r] = AN.T @ AN + self._eps_eye(r)
                P[r:, r:] = np.eye(m)
                q = np.concatenate((AN.T @ residual, np.zeros(m)))
                soft_GN = soft.G if N is None else soft.G @ N
                G_parts = [
                    np.hstack((kept_GN, np.zeros((kept_G.shape[0], m)))),
                    np.hstack((soft_GN, -np.eye(m))),
                ]
            h_parts = [kept_h - kept_G @ x_p]
            if m:
                h_parts.append(soft.h - soft.G @ x_p)
            z_lb: FloatArray | None
            z_ub: FloatArray | None
            if N is None:
                z_lb = lb - x_p if m == 0 else np.concatenate((lb - x_p, np.zeros(m)))
                z_ub = ub - x_p if m == 0 else np.concatenate((ub - x_p, np.full(m, np.inf)))
            else:
                if finite is None:
                    finite = (np.isfinite(ub), np.isfinite(lb))
                finite_u, finite_l = finite
                upper_rows, lower_rows = N[finite_u], -N[finite_l]
                if m:
                    upper_rows = np.hstack((upper_rows, np.zeros((len(upper_rows), m))))
                    lower_rows = np.hstack((lower_rows, np.zeros((len(lower_rows), m))))
                G_parts.append(upper_rows)
                h_parts.append((ub - x_p)[finite_u])
                G_parts.append(lower_rows)
                h_parts.append((x_p - lb)[finite_l])
                z_lb = np.concatenate((np.full(r, -np.inf), np.zeros(m))) if m else None
                z_ub = None
            G = G_parts[0] if len(G_parts) == 1 else np.vstack(G_parts)
            h = h_parts[0] if len(h_parts) == 1 else np.concatenate(h_parts)
            has_rows = G.shape[0] > 0
            problem = qpsolvers.Problem(
                P, q, G if has_rows else None, h if has_rows else None, None, None, z_lb, z_ub
            )
            problems.append(problem)
            start = time.perf_counter()
            scalar = r == 1 and m == 0
            solution = _solve_scalar(problem) if scalar else solve_problem(problem, self.solver)
            z, reason = solution.x, solution.reason
            solve_time += time.perf_counter() - start
            if z is None:
                status = f"failed at level {index} ({name}): {reason}"
                records.append((name, "failed", A, b, np.zeros(m)))
                if index == 0:
                    x_p = np.zeros(n)
                break
            y = z[:r] if m else z
            w = np.maximum(z[r:], 0.0) if m else _NO_SLACK
            if self.polish:
                y, w = self._polish(problem, AN, residual, y, w)
            x_p = x_p + (y if N is None else N @ y)
            solved += 1
            records.append((name, "optimal", A, b, w))
            if index == last:
                break
            # Keep this level's optimum for the levels below: its rows and its slacks.
            if A.shape[0]:
                basis = _null_space(AN)
                N = basis if N is None else N @ basis
            if m:
                kept_G = np.vstack((kept_G, soft.G))
                kept_h = np.concatenate((kept_h, soft.h + w))
        results = [
            LevelResult(
                name,
                level_status,
                _norm(A @ x_p + b) if A.shape[0] else 0.0,
                _norm(w) if len(w) else 0.0,
            )
            for name, level_status, A, b, w in records
        ]
        return HierarchyResult(x_p, status, results, solve_time, problems)
