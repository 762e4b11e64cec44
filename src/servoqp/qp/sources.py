"""Where the QPs get their bounds and rows at each step: functions of the control context."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence

import numpy as np

from servoqp._validation import FloatArray, read_only
from servoqp.constraints.limits import combine_bounds
from servoqp.tasks.base import ControlContext, Task
from servoqp.terms import Bounds, Inequality

BoundsSource = Callable[[ControlContext], Bounds | None]
"""``context -> Bounds`` (e.g. ``JointPositionLimits(...).bounds``), or ``None`` for none."""

InequalitySource = Callable[[ControlContext], Inequality | None]
"""``context -> Inequality`` (e.g. ``ObstacleDamper(...).inequality``), or ``None`` for none."""


@functools.cache
def no_rows(n: int) -> Inequality:
    """An empty set of rows over ``n`` variables (read-only, shared)."""
    return Inequality(read_only(np.zeros((0, n))), read_only(np.zeros(0)))


def as_bound_sources(
    bounds: Bounds | BoundsSource | Sequence[BoundsSource] | None,
) -> list[BoundsSource]:
    """Normalise what a QP accepts as bounds: fixed bounds, one source, several, or none."""
    if bounds is None:
        return []
    if isinstance(bounds, Bounds):
        fixed = bounds
        return [lambda context: fixed]
    if callable(bounds):
        return [bounds]
    return list(bounds)


def gather_bounds(sources: Sequence[BoundsSource], context: ControlContext) -> Bounds | None:
    """The intersection of every source's bounds at this step (``None`` if there are none)."""
    return combine_bounds([source(context) for source in sources])


def gather_rows(sources: Sequence[InequalitySource], context: ControlContext) -> Inequality:
    """Every source's rows at this step, stacked (an empty set if there are none)."""
    if not sources:
        return no_rows(context.nu)
    found = [row for row in (source(context) for source in sources) if row is not None]
    if not found:
        return no_rows(context.nu)
    if len(found) == 1:
        return found[0]
    return Inequality(np.vstack([r.G for r in found]), np.concatenate([r.h for r in found]))


def task_rows(tasks: Sequence[Task], context: ControlContext) -> tuple[FloatArray, FloatArray]:
    """``(A, b)`` with ``sum_i w_i ||J_i qdot + gain_i e_i + de_i/dt||^2 = ||A qdot + b||^2``.

    Rows ``sqrt(w_i) J_i`` and residuals ``sqrt(w_i) (gain_i e_i + de_i/dt)`` of every active
    task, in order (none: a ``0 x nu`` matrix).
    """
    rows, residuals = [], []
    for task in tasks:
        value = context.value_of(task)
        if not value.active:
            continue
        J, r = task.weighted_rows(value)
        rows.append(J)
        residuals.append(r)
    if not rows:
        return np.zeros((0, context.nu)), np.zeros(0)
    if len(rows) == 1:
        return rows[0], residuals[0]
    return np.concatenate(rows), np.concatenate(residuals)
