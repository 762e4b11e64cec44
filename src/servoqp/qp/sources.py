"""Where the QPs get their bounds and rows at each step: functions of the control context."""

from __future__ import annotations

import functools
from collections.abc import Callable, Sequence
from typing import NamedTuple

import numpy as np

from servoqp._validation import FloatArray, read_only
from servoqp.constraints.limits import combine_bounds
from servoqp.qp import _kernels
from servoqp.qp._kernels import argument
from servoqp.tasks.base import ControlContext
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


def unique_labels(names: Sequence[str]) -> list[str]:
    """``["frame", "frame", "posture"]`` -> ``["frame", "frame_2", "posture"]``."""
    seen: dict[str, int] = {}
    labels = []
    for name in names:
        seen[name] = seen.get(name, 0) + 1
        labels.append(name if seen[name] == 1 else f"{name}_{seen[name]}")
    return labels


def source_name(source: Callable[..., object]) -> str:
    """A bound or row source's name: its constraint's registry name (``obstacle_damper``).

    The method of a registered constraint is named by its type; a plain function by its own
    name; fixed bounds are ``bounds``.
    """
    owner = getattr(source, "__self__", None)
    registered = getattr(owner, "type_name", None)
    if isinstance(registered, str):
        return registered
    name = getattr(source, "__name__", "")
    return "bounds" if not name or name == "<lambda>" else name


def source_names(sources: Sequence[Callable[..., object]]) -> list[str]:
    """Each source's :func:`source_name`, made unique (``joint_limits``, ``joint_limits_2``)."""
    return unique_labels([source_name(source) for source in sources])


ACTIVE_TOLERANCE = 1e-7
"""A bound or row binds where the command is within this of it (relative)."""


MASK_INPUTS = 53
"""The most inputs whose active bounds a bit mask in a float (the log's type) holds exactly."""


class HardLayout(NamedTuple):
    """Which source each hard bound and row of a step comes from: the key to the active set.

    Attributes:
        bounds: Each bound source's name and its own bounds at this step (``None``: none).
        rows: Each row source's name and its number of rows, in the order they are stacked.
    """

    bounds: tuple[tuple[str, Bounds | None], ...]
    rows: tuple[tuple[str, int], ...]

    def active(self, x: FloatArray, hard: Inequality) -> dict[str, float]:
        """What binds at ``x``, by source name.

        A bound source: the inputs at one of its bounds, as a bit mask (bit ``i``: input
        ``i``), or how many they are beyond :data:`MASK_INPUTS` inputs (a float holds no more
        bits exactly). A row source: how many of its rows are met with equality. Each within
        :data:`ACTIVE_TOLERANCE` (relative to ``1 + |x_i|`` or ``1 + |G x|``).
        """
        masks = len(x) <= MASK_INPUTS
        xs = argument(x)
        found: dict[str, float] = {}
        for name, bounds in self.bounds:
            if bounds is None:
                found[name] = 0.0
                continue
            if not len(bounds.lb) == len(bounds.ub) == len(xs):
                raise ValueError(f"{name}: bounds of {len(bounds.lb)} inputs for {len(xs)}")
            found[name] = _kernels.bound_mask(
                xs, argument(bounds.lb), argument(bounds.ub), masks, ACTIVE_TOLERANCE
            )
        if self.rows:
            Gx, h = argument(hard.G @ x), argument(hard.h)
            start = 0
            for name, count in self.rows:
                found[name] = _kernels.rows_met(Gx, h, start, count, ACTIVE_TOLERANCE)
                start += count
        return found

    def row_owner(self, index: int) -> str:
        """The source of hard row ``index`` and its place among that source's rows."""
        start = 0
        for name, count in self.rows:
            if index < start + count:
                return f"{name}'s row {index - start}"
            start += count
        return "an unnamed row"  # pragma: no cover (the rows stacked are the layout's)


def gather_rows(sources: Sequence[InequalitySource], context: ControlContext) -> Inequality:
    """Every source's rows at this step, stacked (an empty set if there are none)."""
    if not sources:
        return no_rows(context.nu)
    return _stacked([source(context) for source in sources], context.nu)


def _stacked(rows: Sequence[Inequality | None], n: int) -> Inequality:
    """The rows given (``None``: a source with none this step), in one set."""
    found = [row for row in rows if row is not None]
    if not found:
        return no_rows(n)
    if len(found) == 1:
        return found[0]
    return Inequality(np.vstack([r.G for r in found]), np.concatenate([r.h for r in found]))


def hard_names(
    bounds: Sequence[BoundsSource], rows: Sequence[InequalitySource]
) -> tuple[list[str], list[str]]:
    """Each hard bound source's and row source's name, none the same (:func:`source_names`)."""
    names = source_names([*bounds, *rows])
    return names[: len(bounds)], names[len(bounds) :]


def gather_hard(
    bounds: Sequence[BoundsSource],
    bound_names: Sequence[str],
    rows: Sequence[InequalitySource],
    row_names: Sequence[str],
    context: ControlContext,
) -> tuple[Bounds | None, Inequality, HardLayout]:
    """A QP's hard set at this step, and which source (by its name) each part comes from.

    The intersection of every bound source's bounds (``None`` if there are none), every row
    source's rows stacked (:func:`gather_rows`), and their :class:`HardLayout`.
    """
    # (the names are the sources', one each: zipped without the check, at every step)
    each_bounds = [source(context) for source in bounds]
    if not rows:
        layout = HardLayout(tuple(zip(bound_names, each_bounds, strict=False)), ())
        return combine_bounds(each_bounds), no_rows(context.nu), layout
    each_rows = [source(context) for source in rows]
    counts = [0 if r is None else len(r.h) for r in each_rows]
    layout = HardLayout(
        tuple(zip(bound_names, each_bounds, strict=False)),
        tuple(zip(row_names, counts, strict=False)),
    )
    return combine_bounds(each_bounds), _stacked(each_rows, context.nu), layout
