"""The QP layer: value types, backends, the weighted QP and the strict hierarchy.

The value types and backends load eagerly; :class:`WeightedQP` and :class:`HierarchicalQP`,
which depend on the task layer (itself built on the value types), load on first use.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from servoqp.qp.backends import check_solver
from servoqp.qp.types import Bounds, Equality, Inequality, Objective, QPResult

if TYPE_CHECKING:
    from servoqp.qp.hierarchy import HierarchicalQP, Level
    from servoqp.qp.weighted import WeightedQP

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


def __getattr__(name: str) -> Any:
    if name == "WeightedQP":
        from servoqp.qp.weighted import WeightedQP

        return WeightedQP
    if name in ("HierarchicalQP", "Level"):
        from servoqp.qp import hierarchy

        return getattr(hierarchy, name)
    raise AttributeError(f"module 'servoqp.qp' has no attribute '{name}'")
