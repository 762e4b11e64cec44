"""QP backends by their qpsolvers names, with the settings servoqp uses for each.

:func:`solve_problem` is the one place a backend is called. ``daqp`` is called through its own
interface (the library qpsolvers calls, without the per-call conversions that dominate a small
problem); every other backend goes through ``qpsolvers.solve_problem``, and what it prints to
the console from compiled code is kept out of servoqp's output (logged at debug level).
"""

from __future__ import annotations

import functools
import logging
from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

import daqp
import numpy as np
import qpsolvers
import scipy.sparse

from servoqp._console import captured
from servoqp._validation import FloatArray, all_finite
from servoqp.exceptions import ConfigError, did_you_mean

logger = logging.getLogger(__name__)

SOLVER_SETTINGS: dict[str, dict[str, Any]] = {
    "daqp": {},
    "proxqp": {"eps_abs": 1e-10, "eps_rel": 0.0},
    "osqp": {"eps_abs": 1e-10, "eps_rel": 1e-10, "polishing": True, "max_iter": 20000},
    "quadprog": {},
    "clarabel": {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10},
}
"""Per-backend settings: tight tolerances for the first-order solvers (proxqp, osqp) and for
the interior-point one (clarabel)."""


ACTIVE_SET_BACKENDS = frozenset({"daqp", "quadprog"})
"""Backends whose active constraints hold exactly at the solution."""

SPARSE_BACKENDS = frozenset({"osqp", "clarabel", "scs", "piqp"})
"""Backends that take their matrices in CSC form."""


def for_backend(problem: qpsolvers.Problem, solver: str) -> qpsolvers.Problem:
    """``problem`` in the form ``solver`` takes (CSC matrices for :data:`SPARSE_BACKENDS`)."""
    if solver not in SPARSE_BACKENDS:
        return problem
    G = None if problem.G is None else scipy.sparse.csc_matrix(problem.G)
    A = None if problem.A is None else scipy.sparse.csc_matrix(problem.A)
    return qpsolvers.Problem(
        scipy.sparse.csc_matrix(problem.P), problem.q, G, problem.h, A, problem.b, problem.lb,
        problem.ub,
    )  # fmt: skip


def check_solver(name: str) -> str:
    """Return ``name`` if qpsolvers can use it here.

    Raises:
        ConfigError: naming the installed backends.
    """
    available = list(qpsolvers.available_solvers)
    if name not in available:
        raise ConfigError(
            f"QP solver '{name}' is not available.{did_you_mean(name, available)} "
            f"Installed: {', '.join(available)}."
        )
    return name


def settings(name: str) -> dict[str, Any]:
    """The keyword arguments servoqp passes to ``qpsolvers.solve_problem`` for ``name``."""
    return dict(SOLVER_SETTINGS.get(name, {}))


class BackendSolution(NamedTuple):
    """What a backend returned for one problem.

    Attributes:
        x: The primal solution, finite, or ``None``.
        reason: Why there is none (empty when ``x`` is set).
        iterations: The backend's iteration count, where it reports one (else -1).
        multipliers: DAQP's (only): one per bound of every variable, when the problem has
            bounds, then one per row; positive where the upper side is active, negative where
            the lower side is.
    """

    x: FloatArray | None
    reason: str = ""
    iterations: int = -1
    multipliers: FloatArray | None = None


def _usable(array: np.ndarray) -> bool:
    flags = array.flags
    return bool(flags.c_contiguous and flags.writeable)


DAQP_EXIT_FLAGS = {
    -1: "infeasible: no command meets the hard constraints",
    -2: "cycling",
    -3: "unbounded",
    -4: "iteration limit",
    -5: "non-convex",
    -6: "overdetermined initial working set",
    -7: "time limit",
    -8: "unsupported problem",
}
"""What DAQP's negative exit flags mean (``daqp.h``)."""


DAQP_SUCCESS = frozenset({1, 2})
"""DAQP's exit flags for a solution found (optimal; optimal with soft rows relaxed)."""


@functools.cache
def _no_rows(n: int) -> np.ndarray:
    """An empty ``G`` over ``n`` variables (shared: DAQP reads its buffers, never writes)."""
    return np.zeros((0, n))


@functools.cache
def _inequalities(count: int) -> np.ndarray:
    """DAQP's ``sense`` for ``count`` inequality constraints (shared, as :func:`_no_rows`)."""
    return np.zeros(count, dtype=np.intc)


class DaqpProblem:
    """A problem in DAQP's own form, to be solved for one or more linear terms ``q``.

    The bounds are DAQP's simple bounds, the rows after them; DAQP takes writeable
    C-contiguous buffers (it does not write to them). Building this once and solving it for
    several ``q`` (the proximal-point steps of :mod:`servoqp.qp.least_squares`) saves the
    conversions, which are a large share of a small problem's time.

    Attributes:
        bounded: How many simple bounds lead the multipliers (``n``, or 0 without bounds).
    """

    def __init__(
        self,
        P: FloatArray,
        G: FloatArray | None = None,
        h: FloatArray | None = None,
        lb: FloatArray | None = None,
        ub: FloatArray | None = None,
    ) -> None:
        n = P.shape[0]
        if G is None or h is None or not len(h):
            G, h = _no_rows(n), None
        else:
            G = np.ascontiguousarray(G)
        self.bounded = n
        if lb is None and ub is None:
            self.bounded = 0
            if h is None:
                G, upper, lower = np.zeros((1, n)), np.ones(1), np.full(1, -np.inf)  # one row
            else:
                upper, lower = h, np.full(len(h), -np.inf)
        else:
            lb = lb if lb is not None else np.full(n, -np.inf)
            ub = ub if ub is not None else np.full(n, np.inf)
            if h is None:
                upper, lower = ub, lb
            else:
                upper = np.concatenate((ub, h))
                lower = np.concatenate((lb, np.full(len(h), -np.inf)))
        self.P = P if _usable(P) else np.array(P, order="C")
        self.G = G if _usable(G) else np.array(G, order="C")
        self.upper = upper if upper.flags.writeable else upper.copy()
        self.lower = lower if lower.flags.writeable else lower.copy()
        self.sense = _inequalities(len(upper))  # every row an inequality

    def solve(
        self,
        q: FloatArray,
        options: Mapping[str, Any] = MappingProxyType({}),
        initvals: FloatArray | None = None,
    ) -> BackendSolution:
        """``min x^T P x / 2 + q^T x`` under the rows; only exit flags 1 and 2 count.

        ``options`` are DAQP settings (``primal_tol``, ...); ``initvals`` warm-starts it.
        """
        if not q.flags.writeable:
            q = q.copy()
        if initvals is not None:
            options = {**options, "primal_start": initvals}
        x, _, exitflag, info = daqp.solve(
            self.P, q, self.G, self.upper, self.lower, self.sense, **options
        )
        if exitflag not in DAQP_SUCCESS:
            meaning = DAQP_EXIT_FLAGS.get(exitflag, "not a solution servoqp accepts")
            return BackendSolution(None, f"daqp exit flag {exitflag} ({meaning})")
        if not all_finite(x) and not np.all(np.isfinite(x)):
            return BackendSolution(None, "daqp returned a non-finite solution")
        return BackendSolution(x, "", info["iterations"], info["lam"])


def solve_problem(
    problem: qpsolvers.Problem,
    solver: str,
    initvals: FloatArray | None = None,
    daqp_options: Mapping[str, float] = MappingProxyType({}),
) -> BackendSolution:
    """Solve ``problem`` with the backend ``solver`` and servoqp's settings for it.

    ``daqp`` is called directly (see :class:`DaqpProblem`); every other backend goes through
    ``qpsolvers.solve_problem``. A backend's own exception becomes a reason, never a NaN.

    Args:
        problem: A dense problem (``daqp``), or one in the backend's format.
        solver: A backend name, checked by :func:`check_solver`.
        initvals: A warm start (the previous solution), for backends that use one.
        daqp_options: DAQP settings for this call (e.g. ``primal_tol``), when it is daqp.
    """
    try:
        if solver == "daqp" and type(problem.P) is np.ndarray:
            form = DaqpProblem(problem.P, problem.G, problem.h, problem.lb, problem.ub)
            return form.solve(problem.q, daqp_options, initvals)
        with captured(1) as printed:  # OSQP prints "Polishing not needed", verbose or not
            solution = qpsolvers.solve_problem(
                problem, solver=solver, initvals=initvals, **settings(solver)
            )
        if printed:
            logger.debug("%s printed: %s", solver, " | ".join(printed))
    except Exception as exc:  # a backend's own failure: reported, never NaN
        return BackendSolution(None, f"{solver} failed: {exc}")
    if not solution.found or solution.x is None:
        return BackendSolution(None, f"{solver} found no solution")
    x = np.asarray(solution.x, dtype=np.float64)
    if not np.all(np.isfinite(x)):
        return BackendSolution(None, f"{solver} returned a non-finite solution")
    return BackendSolution(x)
