"""The terms of a QP over the inputs ``x`` (``qdot``): what tasks and constraints contribute.

The QP is

    minimise   1/2 x^T H x + c^T x
    subject to G x <= h,   A x = b,   lb <= x <= ub.

These value types sit below the task, constraint and QP layers, which all speak them.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import NamedTuple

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
