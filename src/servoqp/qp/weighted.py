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
and kept only if it is feasible and satisfies the KKT conditions. By default it runs after the
first-order backends (proxqp, osqp), which stop short of active bounds, and not after the
active-set ones (daqp, quadprog), whose bounds are exact; ``paper15-qp`` always refines (law
(15) is inverted near the singularity of ``J_T``).

With ``warm_start`` each solve starts from the previous step's solution (by default after the
first-order backends only; a new run, :meth:`WeightedQP.reset`, starts cold).
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence

import numpy as np
import qpsolvers

from servoqp.exceptions import ConfigError
from servoqp.qp.backends import ACTIVE_SET_BACKENDS, check_solver, for_backend, solve_problem
from servoqp.qp.compiled import CompiledStack
from servoqp.qp.sources import (
    BoundsSource,
    HardLayout,
    InequalitySource,
    as_bound_sources,
    gather_hard,
    hard_names,
)
from servoqp.qp.types import QPResult
from servoqp.tasks.base import ControlContext, Task
from servoqp.terms import Bounds, Objective


class WeightedQP:
    """Tasks weighted in one cost.

    Args:
        tasks: The tasks; each contributes ``weight ||J qdot + gain e + de/dt||^2 / 2``.
        inequalities: Hard rows ``G qdot <= h``, as functions of the context (``None``: none).
        bounds: Simple bounds on ``qdot``: fixed :class:`Bounds`, or functions of the context
            (intersected), or ``None``.
        damping: Weight of ``||qdot||^2 / 2`` (keeps ``H`` positive definite), >= 0.
        solver: A qpsolvers backend name (``daqp``, ``proxqp``, ``osqp``, ...).
        refine: Refine the backend's solution by one Gauss-Newton step (module docstring);
            ``None``: for the first-order backends (proxqp, osqp, ...), which stop short of
            active bounds, and not for the active-set ones (daqp, quadprog).
        warm_start: Start each solve from the previous step's solution; ``None``: for the
            first-order backends (their iterate), not for the active-set ones (on the problems
            of ``benchmarks/bench_pink.py`` a warm-started daqp was no faster, from the previous
            solution or from the constraints active at it).
    """

    def __init__(
        self,
        tasks: Sequence[Task],
        *,
        inequalities: Sequence[InequalitySource] = (),
        bounds: Bounds | BoundsSource | Sequence[BoundsSource] | None = None,
        damping: float = 0.0,
        solver: str = "daqp",
        refine: bool | None = None,
        warm_start: bool | None = None,
    ) -> None:
        self.tasks = list(tasks)
        self.inequalities = list(inequalities)
        self.bound_sources = as_bound_sources(bounds)
        self.bound_names, self.hard_names = hard_names(self.bound_sources, self.inequalities)
        """Each bound source's name (:func:`~servoqp.qp.sources.source_name`), in order; after
        it, each row source's."""
        if not damping >= 0.0:
            raise ConfigError(f"weighted QP: damping must be >= 0, got {damping}.")
        self.damping = float(damping)
        self.solver = check_solver(solver)
        self.refine = self.solver not in ACTIVE_SET_BACKENDS if refine is None else refine
        self.warm_start = (
            self.solver not in ACTIVE_SET_BACKENDS if warm_start is None else warm_start
        )
        self._previous: np.ndarray | None = None
        """The previous step's solution (the start of the next, with ``warm_start``)."""
        self._rows = CompiledStack([self.tasks])

    def reset(self) -> None:
        """Forget the previous step's solution (a new run starts cold, as the first did)."""
        self._previous = None

    def task_rows(self, context: ControlContext) -> tuple[np.ndarray, np.ndarray]:
        """``(A, b)`` of every active task (the compiled stack's buffers, until the next step).

        ``sum_i w_i ||J_i qdot + gain_i e_i + de_i/dt||^2 = ||A qdot + b||^2``.
        """
        return self._rows.rows(context)[0]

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
        A, b = self.task_rows(context)
        if self.damping > 0.0:
            n = context.nu
            A = np.concatenate((A, math.sqrt(self.damping) * np.eye(n)))
            b = np.concatenate((b, np.zeros(n)))
        return A, b

    def objective(self, context: ControlContext) -> Objective:
        """The summed cost of every task, plus the damping."""
        total = Objective(self.damping * np.eye(context.nu), np.zeros(context.nu))
        for task in self.tasks:
            total = total + task.objective(context)
        return total

    def build(self, context: ControlContext) -> qpsolvers.Problem:
        """The QP of this step."""
        return self._problem(context, *self.task_rows(context))[0]

    def _problem(
        self, context: ControlContext, A: np.ndarray, b: np.ndarray
    ) -> tuple[qpsolvers.Problem, HardLayout]:
        """The QP of this step and which source each bound and row comes from.

        ``P = A^T A + damping I``, ``c = A^T b``, the rows and the bounds of this step.
        """
        P = A.T @ A
        if self.damping > 0.0:
            P.flat[:: len(P) + 1] += self.damping  # its diagonal, in place (P is new)
        c = A.T @ b
        bounds, rows, layout = gather_hard(
            self.bound_sources, self.bound_names, self.inequalities, self.hard_names, context
        )
        G = rows.G if len(rows.h) else None
        h = rows.h if len(rows.h) else None
        lb = bounds.lb if bounds is not None else None
        ub = bounds.ub if bounds is not None else None
        problem = qpsolvers.Problem(P, c, G, h, None, None, lb, ub)
        return for_backend(problem, self.solver), layout

    def solve(self, context: ControlContext) -> QPResult:
        """Build and solve; on failure, zeros with the reason and the problem attached."""
        start = time.perf_counter()
        problem, layout = self._problem(context, *self.task_rows(context))
        built = time.perf_counter()
        initvals = self._previous if self.warm_start else None
        solution = solve_problem(problem, self.solver, initvals)
        x = solution.x
        if x is not None and self.refine:
            x = self._refine(problem, *self.least_squares(context), x)
        done = time.perf_counter()
        errors = {task.name: context.value_of(task).e for task in self.tasks}
        self._previous = x
        if x is None:
            return QPResult(
                np.zeros(context.nu),
                "failed",
                solution.reason,
                self.solver,
                errors,
                built - start,
                done - built,
                problem,
                layout,
            )
        return QPResult(
            x, "optimal", "", self.solver, errors, built - start, done - built, problem, layout
        )
