"""Strict hierarchy of any depth, each level with equality tasks and inequalities: a QP cascade.

Level ``k`` solves, over ``x = qdot`` and slacks ``w_k``,

    minimise   ||A_k x + b_k||^2 / 2 + ||w_k||^2 / 2 + eps ||x||^2 / 2
    subject to hard bounds and hard rows,
               G_k x - w_k <= h_k,  w_k >= 0                 (this level's inequalities, soft)
               A_j x = A_j x_j*             for every j < k  (their tasks keep their optimum)
               G_j x <= h_j + w_j*          for every j < k  (their optimal slacks)

``A_j x = A_j x_j*`` is exactly the set of minimisers of level ``j``'s least squares, so a lower
level cannot degrade an upper one. It is enforced by construction, by solving each level in the
null space of the task rows above it (see :meth:`HierarchicalQP.solve`). If a level cannot be
solved, the solution of the levels above it is kept (it satisfies the hard constraints); if the
first level fails, the command is zero and the status says why.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np
import qpsolvers

from servoqp._validation import FloatArray
from servoqp.constraints.limits import combine_bounds
from servoqp.qp.backends import check_solver, settings
from servoqp.qp.types import Bounds, Inequality
from servoqp.tasks.base import ControlContext, Task

BoundsSource = Callable[[ControlContext], Bounds | None]
InequalitySource = Callable[[ControlContext], Inequality | None]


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


def _null_space(matrix: FloatArray, tol: float = 1e-10) -> FloatArray:
    """An orthonormal basis (as columns) of the null space of ``matrix``."""
    if matrix.shape[0] == 0:
        return np.eye(matrix.shape[1])
    _, singular, vt = np.linalg.svd(matrix, full_matrices=True)
    rank = int(np.sum(singular > tol * max(float(singular[0]), 1.0))) if singular.size else 0
    return np.asarray(vt[rank:].T)


class HierarchicalQP:
    """A strict hierarchy solved as a cascade of QPs.

    Args:
        levels: From the highest priority to the lowest.
        bounds: Hard bounds on ``qdot`` (intersected).
        inequalities: Hard rows ``G qdot <= h``.
        epsilon: Regularisation ``eps ||x||^2 / 2`` of every level, keeping each QP strictly
            convex (> 0, small).
        solver: A qpsolvers backend.
    """

    def __init__(
        self,
        levels: Sequence[Level],
        *,
        bounds: Sequence[BoundsSource] = (),
        inequalities: Sequence[InequalitySource] = (),
        epsilon: float = 1e-9,
        solver: str = "daqp",
    ) -> None:
        self.levels = list(levels)
        self.bound_sources = list(bounds)
        self.hard_sources = list(inequalities)
        self.epsilon = float(epsilon)
        self.solver = check_solver(solver)

    @staticmethod
    def _least_squares(level: Level, context: ControlContext) -> tuple[FloatArray, FloatArray]:
        rows, residuals = [], []
        for task in level.tasks:
            value = context.value_of(task)
            if value.active:
                scale = np.sqrt(task.weight)
                rows.append(scale * value.J)
                residuals.append(-scale * task.target_rate(value))
        if not rows:
            return np.zeros((0, context.nu)), np.zeros(0)
        return np.vstack(rows), np.concatenate(residuals)

    @staticmethod
    def _rows(sources: Sequence[InequalitySource], context: ControlContext) -> Inequality:
        found = [row for row in (source(context) for source in sources) if row is not None]
        if not found:
            return Inequality(np.zeros((0, context.nu)), np.zeros(0))
        return Inequality(np.vstack([r.G for r in found]), np.concatenate([r.h for r in found]))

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

    def solve(self, context: ControlContext) -> HierarchyResult:
        """Solve the cascade for this step.

        Level ``k`` solves for ``x = x_p + N y``: ``x_p`` is the solution of the levels above and
        the columns of ``N`` span the directions they leave free (the null space of their task
        rows), so a lower level cannot change what an upper one achieved, and no equality is
        ever passed to a backend. The first level has ``N = I`` and its bounds are passed as
        bounds; below it they become rows in ``y``.
        """
        n = context.nu
        hard_bounds = combine_bounds([source(context) for source in self.bound_sources], n)
        lb = hard_bounds.lb if hard_bounds is not None else np.full(n, -np.inf)
        ub = hard_bounds.ub if hard_bounds is not None else np.full(n, np.inf)
        hard = self._rows(self.hard_sources, context)
        x_p = np.zeros(n)
        N = np.eye(n)
        kept_G, kept_h = hard.G, hard.h  # hard rows, then upper levels' rows with their slacks
        problems: list[qpsolvers.Problem] = []
        records: list[tuple[str, str, FloatArray, FloatArray, FloatArray]] = []
        solve_time = 0.0
        status = "optimal"
        for index, level in enumerate(self.levels):
            name = level.name or f"level {index}"
            A, b = self._least_squares(level, context)
            soft = self._rows(level.inequalities, context)
            m = soft.G.shape[0]
            r = N.shape[1]
            if (A.shape[0] == 0 and m == 0) or r == 0:
                records.append((name, "empty" if r else "optimal", A, b, np.zeros(m)))
                continue
            AN = A @ N
            P = np.zeros((r + m, r + m))
            P[:r, :r] = AN.T @ AN + self.epsilon * np.eye(r)
            P[r:, r:] = np.eye(m)
            q = np.concatenate((AN.T @ (A @ x_p + b), np.zeros(m)))
            G_parts = [np.hstack((kept_G @ N, np.zeros((kept_G.shape[0], m))))]
            h_parts = [kept_h - kept_G @ x_p]
            G_parts.append(np.hstack((soft.G @ N, -np.eye(m))))
            h_parts.append(soft.h - soft.G @ x_p)
            identity = index == 0 or np.array_equal(N, np.eye(n))
            if identity:
                z_lb = np.concatenate((lb - x_p, np.zeros(m)))
                z_ub = np.concatenate((ub - x_p, np.full(m, np.inf)))
            else:
                finite_u, finite_l = np.isfinite(ub), np.isfinite(lb)
                G_parts.append(np.hstack((N[finite_u], np.zeros((int(finite_u.sum()), m)))))
                h_parts.append((ub - x_p)[finite_u])
                G_parts.append(np.hstack((-N[finite_l], np.zeros((int(finite_l.sum()), m)))))
                h_parts.append((x_p - lb)[finite_l])
                z_lb = np.concatenate((np.full(r, -np.inf), np.zeros(m)))
                z_ub = np.full(r + m, np.inf)
            G = np.vstack(G_parts)
            h = np.concatenate(h_parts)
            problem = qpsolvers.Problem(
                P, q, G if G.shape[0] else None, h if G.shape[0] else None, None, None, z_lb, z_ub
            )
            problems.append(problem)
            start = time.perf_counter()
            reason = f"{self.solver} found no solution"
            try:
                solution = qpsolvers.solve_problem(
                    problem, solver=self.solver, **settings(self.solver)
                )
                z = solution.x if solution.found else None
            except Exception as exc:  # a backend's own failure: reported, never NaN
                z, reason = None, f"{self.solver} failed: {exc}"
            solve_time += time.perf_counter() - start
            if z is None or not np.all(np.isfinite(z)):
                status = f"failed at level {index} ({name}): {reason}"
                records.append((name, "failed", A, b, np.zeros(m)))
                if index == 0:
                    x_p = np.zeros(n)
                break
            y = np.asarray(z[:r], dtype=np.float64)
            w = np.maximum(np.asarray(z[r:], dtype=np.float64), 0.0)
            y, w = self._polish(problem, AN, A @ x_p + b, y, w)
            x_p = x_p + N @ y
            records.append((name, "optimal", A, b, w))
            # Keep this level's optimum for the levels below: its rows and its slacks.
            if A.shape[0]:
                N = N @ _null_space(AN)
            if m:
                kept_G = np.vstack((kept_G, soft.G))
                kept_h = np.concatenate((kept_h, soft.h + w))
        results = [
            LevelResult(
                name,
                level_status,
                float(np.linalg.norm(A @ x_p + b)) if A.shape[0] else 0.0,
                float(np.linalg.norm(w)),
            )
            for name, level_status, A, b, w in records
        ]
        return HierarchyResult(x_p, status, results, solve_time, problems)
