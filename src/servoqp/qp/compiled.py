"""A QP's task rows compiled once: buffers allocated for the stack, written in place each step.

Each level of a hierarchy (the one cost of a weighted QP) holds its tasks' rows ``A`` (k x nu)
and residuals ``b`` (k,), ``||A qdot + b||^2`` the level's cost: a task's rows are
``sqrt(weight) J`` and its residual ``sqrt(weight) (gain e + de/dt)``. The stack is compiled at
its first step, when the robot's inputs are known: each task's row count (declared by
:meth:`~servoqp.tasks.Task.row_count`, or read from that step's value) fixes its place in its
level's buffers, and every step after writes into those places, allocating nothing.

A task writes its step in one of two ways (docs/qp.md, "Adding a task"):

- the easy way, :meth:`~servoqp.tasks.Task.evaluate`, returns a new
  :class:`~servoqp.tasks.TaskValue`; the stack copies it into its place (one copy);
- the in-place way, :meth:`~servoqp.tasks.Task.write`, writes ``J`` and ``e`` into the views
  of :class:`TaskRows` it is handed, which for a task of weight 1 are its rows of the level's
  ``A`` itself.

A ``J`` that cannot change (read-only and its own data, as the posture task's selection of
the joints' inputs), returned again at a later step, is not written again.

An inactive task (idle, or unevaluable) contributes no rows: the level's ``A`` is the buffer's
rows up to the last active task, and only where an inactive task lies between active ones are
the active rows gathered in a new array. The arrays handed on are the buffers: what the QPs
read of a step is valid until the next step writes (copy to keep).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray
from servoqp.exceptions import ControlError
from servoqp.tasks.base import ControlContext, Task, TaskRows

__all__ = ["CompiledStack", "TaskRows"]


class _Place(NamedTuple):
    """Where one task's rows sit in its level's buffers, and how they are scaled."""

    task: Task
    start: int
    stop: int
    scale: float
    """``sqrt(weight)``; 1.0: the task's ``J`` view is its rows of ``A`` itself."""
    rows: TaskRows
    """The views the task writes into (``J``: its rows of ``A`` when ``scale`` is 1)."""
    A: FloatArray
    b: FloatArray
    """Its rows of the level's ``A`` and ``b``."""


class _Level:
    """One level's buffers and its tasks' places in them."""

    def __init__(self, tasks: Sequence[Task], sizes: Sequence[int], nu: int) -> None:
        total = sum(sizes)
        self.A = np.zeros((total, nu))
        self.b = np.zeros(total)
        self.empty = (self.A[:0], self.b[:0])
        places = []
        start = 0
        for task, size in zip(tasks, sizes, strict=True):
            stop = start + size
            A, b = self.A[start:stop], self.b[start:stop]
            scale = 1.0 if task.weight == 1.0 else math.sqrt(task.weight)
            J = A if scale == 1.0 else np.zeros((size, nu))
            places.append(_Place(task, start, stop, scale, TaskRows(J, np.zeros(size)), A, b))
            start = stop
        self.places = places
        self._held: list[FloatArray | None] = [None] * len(places)
        """Each place's constant ``J`` already in its rows of ``A`` (see :func:`_constant`)."""

    def write(self, context: ControlContext) -> tuple[FloatArray, FloatArray]:
        """Every active task's rows and residuals at this step (see the module docstring)."""
        end = 0
        gaps = False
        held = self._held
        for index, place in enumerate(self.places):
            value = context.value_of(place.task)
            if not value.active:
                continue
            gaps = gaps or end != place.start
            end = place.stop
            task, A, b = place.task, place.A, place.b
            J = value.J
            if J is held[index]:  # a constant, in its rows already
                pass
            elif J.shape != A.shape:
                raise ControlError(
                    f"task '{task.name}': {J.shape[0]} rows of {J.shape[1]} columns this step; "
                    f"its stack was compiled for {A.shape[0]} of {A.shape[1]} (a task keeps its "
                    "size; an idle one returns as many rows of zeros)."
                )
            else:
                if place.scale != 1.0:
                    np.multiply(J, place.scale, out=A)
                elif J is not place.rows.J:  # the easy way: copied into its place
                    A[...] = J
                held[index] = J if _constant(J) else None
            np.multiply(value.e, task.gain, out=b)
            if value.feedforward is not None:
                np.add(b, value.feedforward, out=b)
            if place.scale != 1.0:
                np.multiply(b, place.scale, out=b)
        if not gaps:
            return self.A[:end], self.b[:end]
        active = [p for p in self.places if context.value_of(p.task).active]
        return np.concatenate([p.A for p in active]), np.concatenate([p.b for p in active])


def _constant(array: FloatArray) -> bool:
    """Whether ``array`` cannot change: read-only, and its own data (the posture's ``J``).

    Such a ``J``, returned again at a later step (the same object), is not written again.
    """
    return not array.flags.writeable and array.base is None


class CompiledStack:
    """The task rows of a hierarchy's levels (or of a weighted QP's one cost), compiled once.

    Args:
        levels: Each level's tasks, in order.
    """

    def __init__(self, levels: Sequence[Sequence[Task]]) -> None:
        self.tasks = [list(tasks) for tasks in levels]
        self._levels: list[_Level] | None = None
        self._nu = -1
        self._views: dict[Task, TaskRows] = {}

    def rows(self, context: ControlContext) -> list[tuple[FloatArray, FloatArray]]:
        """Each level's ``(A, b)`` at this step: the buffers' rows (valid until the next step).

        The first step (or the first on a robot of another number of inputs) compiles the
        stack: each task's declared row count, or its size at that step.
        """
        if self._levels is None or context.nu != self._nu:
            self._compile(context)
        context.provide(self._views)
        return [level.write(context) for level in self._levels]  # type: ignore[union-attr]

    def _compile(self, context: ControlContext) -> None:
        nu = context.nu
        levels = []
        for tasks in self.tasks:
            sizes = []
            for task in tasks:
                size = task.row_count(nu)
                sizes.append(len(context.value_of(task).e) if size is None else size)
            levels.append(_Level(tasks, sizes, nu))
        self._levels, self._nu = levels, nu
        self._views = {p.task: p.rows for level in levels for p in level.places}
