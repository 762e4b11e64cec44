"""Value types of the QP layer: what tasks and constraints contribute, what a solve returns.

The QP over the inputs ``x`` (``qdot``) is

    minimise   1/2 x^T H x + c^T x
    subject to G x <= h,   A x = b,   lb <= x <= ub.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np

from servoqp._validation import FloatArray


@dataclass(frozen=True)
class Objective:
    """A quadratic cost ``1/2 x^T H x + c^T x``.

    Attributes:
        H: ``(n, n)`` symmetric positive semi-definite.
        c: ``(n,)``.
    """

    H: FloatArray
    c: FloatArray

    def __add__(self, other: Objective) -> Objective:
        return Objective(self.H + other.H, self.c + other.c)

    @classmethod
    def zero(cls, n: int) -> Objective:
        """The null cost over ``n`` variables."""
        return cls(np.zeros((n, n)), np.zeros(n))


class Inequality(NamedTuple):
    """Linear inequalities ``G x <= h``.

    Attributes:
        G: ``(m, n)``.
        h: ``(m,)``.
    """

    G: FloatArray
    h: FloatArray


class Equality(NamedTuple):
    """Linear equalities ``A x = b``.

    Attributes:
        A: ``(m, n)``.
        b: ``(m,)``.
    """

    A: FloatArray
    b: FloatArray


class Bounds(NamedTuple):
    """Simple bounds ``lb <= x <= ub`` (passed to the solver as bounds, not as rows).

    Attributes:
        lb: ``(n,)``, ``-inf`` where unbounded.
        ub: ``(n,)``, ``inf`` where unbounded.
    """

    lb: FloatArray
    ub: FloatArray


class QPResult(NamedTuple):
    """The outcome of one solve (an immutable record).

    Attributes:
        qdot: The solution, or zeros when the solve failed (never NaN).
        status: ``optimal``, or ``failed`` with :attr:`message`.
        message: Why the solve failed, empty otherwise.
        solver: The backend that solved it.
        task_values: Each task's error ``e`` at this step, by name.
        build_time: Seconds to build the problem.
        solve_time: Seconds in the solver.
        problem: The ``qpsolvers.Problem`` solved, to save and replay.
    """

    qdot: FloatArray
    status: str
    message: str
    solver: str
    task_values: Mapping[str, FloatArray] = MappingProxyType({})
    build_time: float = 0.0
    solve_time: float = 0.0
    problem: Any = None

    @property
    def ok(self) -> bool:
        """Whether the solver found a solution."""
        return self.status == "optimal"

    @property
    def task_errors(self) -> dict[str, float]:
        """``||e||`` of each task, by name (computed when asked)."""
        return {name: float(np.linalg.norm(e)) for name, e in self.task_values.items()}
