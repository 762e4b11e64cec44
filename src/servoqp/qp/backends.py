"""QP backends by their qpsolvers names, with the settings servoqp uses for each.

:func:`solve_problem` is the one place a backend is called. ``daqp`` is called through its own
interface (the library qpsolvers calls, without the per-call conversions that dominate a small
problem); every other backend goes through ``qpsolvers.solve_problem``.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

import daqp
import numpy as np
import qpsolvers

from servoqp._validation import FloatArray, all_finite
from servoqp.exceptions import ConfigError, did_you_mean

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
    """

    x: FloatArray | None
    reason: str = ""
    iterations: int = -1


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


def _solve_daqp(
    problem: qpsolvers.Problem, initvals: FloatArray | None, options: Mapping[str, Any]
) -> BackendSolution:
    """DAQP through its own interface: the bounds as DAQP's simple bounds, rows after them.

    The same library qpsolvers calls, without its per-call conversions (a large share of a
    small problem's time). ``initvals`` warm-starts the active set; ``options`` are DAQP
    settings (``primal_tol``, ...). Only exit flags 1 and 2 count as a solution.
    """
    P, q = problem.P, problem.q
    n = len(q)
    if problem.G is None:
        G, h = np.zeros((0, n)), None
    else:
        G, h = np.ascontiguousarray(problem.G), problem.h
    if problem.lb is None and problem.ub is None:
        if h is None:
            G, upper, lower = np.zeros((1, n)), np.ones(1), np.full(1, -np.inf)  # DAQP needs a row
        else:
            upper, lower = h, np.full(len(h), -np.inf)
    else:
        lb = problem.lb if problem.lb is not None else np.full(n, -np.inf)
        ub = problem.ub if problem.ub is not None else np.full(n, np.inf)
        if h is None:
            upper, lower = ub, lb
        else:
            upper = np.concatenate((ub, h))
            lower = np.concatenate((lb, np.full(len(h), -np.inf)))
    # DAQP takes writeable C-contiguous buffers (it does not write to them).
    if not _usable(P):
        P = np.array(P, order="C")
    if not _usable(G):
        G = np.array(G, order="C")
    if not (q.flags.writeable and upper.flags.writeable and lower.flags.writeable):
        q, upper, lower = q.copy(), upper.copy(), lower.copy()
    sense = np.zeros(len(upper), dtype=np.intc)  # every row an inequality
    if initvals is not None:
        options = {**options, "primal_start": initvals}
    x, _, exitflag, info = daqp.solve(P, q, G, upper, lower, sense, **options)
    if exitflag not in DAQP_SUCCESS:
        meaning = DAQP_EXIT_FLAGS.get(exitflag, "not a solution servoqp accepts")
        return BackendSolution(None, f"daqp exit flag {exitflag} ({meaning})")
    if not all_finite(x) and not np.all(np.isfinite(x)):
        return BackendSolution(None, "daqp returned a non-finite solution")
    return BackendSolution(x, "", info["iterations"])


def solve_problem(
    problem: qpsolvers.Problem,
    solver: str,
    initvals: FloatArray | None = None,
    daqp_options: Mapping[str, float] = MappingProxyType({}),
) -> BackendSolution:
    """Solve ``problem`` with the backend ``solver`` and servoqp's settings for it.

    ``daqp`` is called directly (see :func:`_solve_daqp`); every other backend goes through
    ``qpsolvers.solve_problem``. A backend's own exception becomes a reason, never a NaN.

    Args:
        problem: A dense problem (``daqp``), or one in the backend's format.
        solver: A backend name, checked by :func:`check_solver`.
        initvals: A warm start (the previous solution), for backends that use one.
        daqp_options: DAQP settings for this call (e.g. ``primal_tol``), when it is daqp.
    """
    try:
        if solver == "daqp" and type(problem.P) is np.ndarray:
            return _solve_daqp(problem, initvals, daqp_options)
        solution = qpsolvers.solve_problem(
            problem, solver=solver, initvals=initvals, **settings(solver)
        )
    except Exception as exc:  # a backend's own failure: reported, never NaN
        return BackendSolution(None, f"{solver} failed: {exc}")
    if not solution.found or solution.x is None:
        return BackendSolution(None, f"{solver} found no solution")
    x = np.asarray(solution.x, dtype=np.float64)
    if not np.all(np.isfinite(x)):
        return BackendSolution(None, f"{solver} returned a non-finite solution")
    return BackendSolution(x)
