"""The QP layer: backends, the weighted QP and the strict hierarchy.

They speak the terms of :mod:`servoqp.terms` (re-exported here).
"""

from __future__ import annotations

from servoqp.qp.backends import check_solver
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.qp.types import QPResult
from servoqp.qp.weighted import WeightedQP
from servoqp.terms import Bounds, Equality, Inequality, Objective

__all__ = [
    "Bounds",
    "Equality",
    "HierarchicalQP",
    "Inequality",
    "Level",
    "Objective",
    "QPResult",
    "WeightedQP",
    "check_solver",
]
