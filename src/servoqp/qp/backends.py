"""QP backends through qpsolvers, with the settings servoqp uses for each."""

from __future__ import annotations

from typing import Any

import qpsolvers

from servoqp.exceptions import ConfigError, did_you_mean

SOLVER_SETTINGS: dict[str, dict[str, Any]] = {
    "daqp": {},
    "proxqp": {"eps_abs": 1e-10, "eps_rel": 0.0},
    "osqp": {"eps_abs": 1e-10, "eps_rel": 1e-10, "polishing": True, "max_iter": 20000},
    "quadprog": {},
    "clarabel": {},
}
"""Per-backend settings: tight tolerances for the first-order solvers (proxqp, osqp)."""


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
