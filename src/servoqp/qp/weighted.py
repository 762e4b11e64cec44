"""The weighted QP: tasks as costs, constraints as hard rows, bounds as bounds.

    minimise   sum_i w_i ||J_i qdot + gain_i e_i + de_i/dt||^2 / 2  +  damping ||qdot||^2 / 2
    subject to G qdot <= h,   lb <= qdot <= ub.

:meth:`WeightedQP.build` returns a ``qpsolvers.Problem`` (testable without a solver);
:meth:`WeightedQP.solve` solves it and returns a :class:`QPResult`, whose ``qdot`` is never NaN.

The cost is kept in least-squares form ``||A qdot + b||^2 / 2`` (rows ``sqrt(w_i) J_i`` and
``sqrt(damping) I``), and the backend gets ``H = A^T A``, ``c = A^T b``. ``H`` has the condition
number of ``A`` squared: near a singularity of a task Jacobian a backend's solution is accurate
to only ``cond(A)^2 eps``. :meth:`WeightedQP.solve` therefore refines it by one Gauss-Newton
step on the variables that are not at a bound, solved by least squares on ``A`` (not on ``H``),
which brings it to ``cond(A) eps``; bounds the backend left within ``1e-5`` are made exact first
(first-order backends stop short of them). The step is taken when no inequality row is active,
and kept only if it is feasible and satisfies the KKT conditions.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence

import numpy as np
import qpsolvers
import scipy.sparse

from servoqp.qp.backends import SPARSE_BACKENDS, check_solver, settings
from servoqp.qp.types import Bounds, Inequality, Objective, QPResult
from servoqp.tasks.base import ControlContext, Task


class WeightedQP:
    """Tasks weighted in one cost.

    Args:
        tasks: The tasks; each contributes its :meth:`Task.objective`.
        inequalities: Hard rows ``G qdot <= h``, as functions of the context.
        bounds: Simple bounds on ``qdot``, as a function of the context, or ``None``.
        damping: Weight of ``||qdot||^2 / 2`` (keeps ``H`` positive definite), >= 0.
        solver: A qpsolvers backend name (``daqp``, ``proxqp``, ``osqp``, ...).
        refine: Refine the backend's solution by one Newton step (see the module docstring).
    """

    def __init__(
        self,
        tasks: Sequence[Task],
        *,
        inequalities: Sequence[Callable[[ControlContext], Inequality]] = (),
        bounds: Bounds | None = None,
        damping: float = 0.0,
        solver: str = "daqp",
        refine: bool = True,
    ) -> None:
        self.tasks = list(tasks)
        self.inequalities = list(inequalities)
        self.bounds = bounds
        self.damping = float(damping)
        self.solver = check_solver(solver)
        self.refine = refine

    @staticmethod
    def _refine(
        problem: qpsolvers.Problem, A: np.ndarray, b: np.ndarray, x: np.ndarray
    ) -> np.ndarray:
        """Polish a backend's solution: exact active bounds, one Gauss-Newton step on the rest.

        Variables within ``1e-5`` of a bound are set on it; the others move by the least-squares
        step on ``A``. The result is kept only if it is feasible and satisfies the KKT signs on
        the bound variables (the gradient pushes them outwards); otherwise ``x`` is returned.
        """
        n = len(x)
        tol = 1e-9
        lb = problem.lb if problem.lb is not None else np.full(n, -np.inf)
        ub = problem.ub if problem.ub is not None else np.full(n, np.inf)
        G, h = problem.G, problem.h
        if G is not None and h is not None and np.any(G @ x >= h - 1e-7):
            return x  # an inequality row is active: the step would need its multiplier
        near = 1e-5 * (1.0 + np.abs(x))
        at_lower = np.isfinite(lb) & (x <= lb + near)
        at_upper = np.isfinite(ub) & (x >= ub - near) & ~at_lower
        free = ~(at_lower | at_upper)
        refined = np.where(at_lower, lb, np.where(at_upper, ub, x))
        if np.any(free):
            step = np.linalg.lstsq(A[:, free], -(A @ refined + b), rcond=None)[0]
            refined[free] += step
        gradient = A.T @ (A @ refined + b)
        feasible = bool(np.all(refined >= lb - tol) and np.all(refined <= ub + tol))
        kkt = bool(np.all(gradient[at_lower] >= -1e-9) and np.all(gradient[at_upper] <= 1e-9))
        if G is not None and h is not None:
            feasible = feasible and bool(np.all(G @ refined <= h + tol))
        return refined if feasible and kkt and np.all(np.isfinite(refined)) else x

    def least_squares(self, context: ControlContext) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` with cost ``||A qdot + b||^2 / 2``: every active task, and the damping."""
        rows = []
        residuals = []
        for task in self.tasks:
            value = context.value_of(task)
            if not value.active:
                continue
            scale = np.sqrt(task.weight)
            rows.append(scale * value.J)
            residuals.append(-scale * task.target_rate(value))
        if self.damping > 0.0:
            rows.append(np.sqrt(self.damping) * np.eye(context.nu))
            residuals.append(np.zeros(context.nu))
        if not rows:
            return np.zeros((0, context.nu)), np.zeros(0)
        return np.vstack(rows), np.concatenate(residuals)

    def objective(self, context: ControlContext) -> Objective:
        """The summed cost of every task, plus the damping."""
        total = Objective(self.damping * np.eye(context.nu), np.zeros(context.nu))
        for task in self.tasks:
            total = total + task.objective(context)
        return total

    def build(self, context: ControlContext) -> qpsolvers.Problem:
        """The QP of this step."""
        A, b = self.least_squares(context)
        cost = Objective(A.T @ A, A.T @ b)
        rows = [source(context) for source in self.inequalities]
        G = np.vstack([r.G for r in rows]) if rows else None
        h = np.concatenate([r.h for r in rows]) if rows else None
        lb = self.bounds.lb if self.bounds is not None else None
        ub = self.bounds.ub if self.bounds is not None else None
        P = 0.5 * (cost.H + cost.H.T)
        if self.solver in SPARSE_BACKENDS:
            return qpsolvers.Problem(
                scipy.sparse.csc_matrix(P),
                cost.c,
                None if G is None else scipy.sparse.csc_matrix(G),
                h,
                None,
                None,
                lb,
                ub,
            )
        return qpsolvers.Problem(P, cost.c, G, h, None, None, lb, ub)

    def solve(self, context: ControlContext) -> QPResult:
        """Build and solve; on failure, zeros with the reason and the problem attached."""
        start = time.perf_counter()
        problem = self.build(context)
        built = time.perf_counter()
        errors = {
            task.name: float(np.linalg.norm(context.value_of(task).e)) for task in self.tasks
        }
        try:
            solution = qpsolvers.solve_problem(
                problem, solver=self.solver, **settings(self.solver)
            )
            found = (
                bool(solution.found) and solution.x is not None and np.all(np.isfinite(solution.x))
            )
            message = "" if found else f"{self.solver} found no solution"
        except Exception as exc:  # a backend's own failure, reported, never raised as NaN
            found, message, solution = False, f"{self.solver} failed: {exc}", None
        if found and solution is not None and self.refine:
            A, b = self.least_squares(context)
            solution.x = self._refine(problem, A, b, np.asarray(solution.x, dtype=np.float64))
        done = time.perf_counter()
        if not found:
            return QPResult(
                np.zeros(context.nu),
                "failed",
                message,
                self.solver,
                errors,
                built - start,
                done - built,
                problem,
            )
        assert solution is not None
        return QPResult(
            np.asarray(solution.x, dtype=np.float64), "optimal", "", self.solver, errors,
            built - start, done - built, problem,
        )  # fmt: skip
