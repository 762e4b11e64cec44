"""The QP layer: value types, backends, the weighted QP."""

from servoqp.qp.backends import check_solver
from servoqp.qp.types import Bounds, Equality, Inequality, Objective, QPResult
from servoqp.qp.weighted import WeightedQP

__all__ = [
    "Bounds",
    "Equality",
    "Inequality",
    "Objective",
    "QPResult",
    "WeightedQP",
    "check_solver",
]
