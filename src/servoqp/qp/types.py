"""What a solve of the QP layer returns."""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.qp.sources import HardLayout
from servoqp.terms import Inequality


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
        layout: Which source each hard bound and row of :attr:`problem` comes from.
    """

    qdot: FloatArray
    status: str
    message: str
    solver: str
    task_values: Mapping[str, FloatArray] = MappingProxyType({})
    build_time: float = 0.0
    solve_time: float = 0.0
    problem: Any = None
    layout: HardLayout | None = None

    @property
    def ok(self) -> bool:
        """Whether the solver found a solution."""
        return self.status == "optimal"

    def active(self) -> dict[str, float]:
        """What of the hard set binds at :attr:`qdot`, by source (:meth:`HardLayout.active`).

        Empty where the solve failed or the layout is not known.
        """
        if not self.ok or self.layout is None or self.problem is None:
            return {}
        G, h = self.problem.G, self.problem.h
        if G is None:
            G, h = np.zeros((0, len(self.qdot))), np.zeros(0)
        return self.layout.active(self.qdot, Inequality(G, h))

    @property
    def task_errors(self) -> dict[str, float]:
        """``||e||`` of each task, by name (computed when asked)."""
        return {name: float(np.linalg.norm(e)) for name, e in self.task_values.items()}
