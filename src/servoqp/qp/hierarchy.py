"""Strict hierarchy of any depth, each level with equality tasks and inequalities.

Level ``k`` has task rows ``A_k x + b_k`` (least squares) and soft rows ``C_k x <= d_k``
(satisfied as well as possible). Its *objective* is

    f_k(x) = ||A_k x + b_k||^2 + ||max(C_k x - d_k, 0)||^2

and the cascade's contract is the lexicographic optimum: for every level in order, ``f_k`` is
the least possible over the ``x`` that meet the hard bounds ``lb <= x <= ub`` and hard rows
``G x <= h`` and leave every upper level at its optimum. A level never fails because its own
rows conflict (its slacks take the conflict); only hard constraints that no ``x`` meets make a
hierarchy infeasible. Among the minimisers of the last level, the command is the one of least
norm.

How an upper level is held: its optimal residual ``A_j x + b_j`` and its optimal slacks are
unique, so its minimisers are exactly the ``x`` with ``A_j x = A_j x_j`` (the task rows and
the soft rows it leaves violated, ``w > 0``: these hold as equalities), and ``C_j x <= d_j +
w_j`` for the rows it meets. The equalities are held in a reduced space: level ``k`` solves for
``x = x_p + N y``, ``x_p`` the solution so far and ``N`` an orthonormal basis of the directions
the upper equalities leave free, so a lower level cannot move them and no equality is passed to
a backend. The inequalities are kept as rows whose right-hand sides are computed from ``x_p``
itself (``w = max(C x_p - d, 0)``), so ``y = 0`` always meets every held row exactly: round-off
in an upper level can never make a lower level's QP infeasible.

Each level's QP, a least-squares cost under rows, is solved to a certified minimiser by
:mod:`servoqp.qp.least_squares`; every command stays in the box :data:`REACH`; a last
safeguard keeps every hard bound and row within :data:`BOUND_TOLERANCE`. docs/qp.md states the
contract, the statuses and what the cascade commands on each, and the measured figures.
"""

from __future__ import annotations

import math
import operator
import time
from collections.abc import Sequence
from dataclasses import dataclass
from types import MappingProxyType
from typing import NamedTuple

import numpy as np
import qpsolvers

from servoqp._validation import FloatArray, all_finite, contiguous
from servoqp.exceptions import ConfigError
from servoqp.qp import _kernels
from servoqp.qp._kernels import argument
from servoqp.qp.backends import BackendSolution, check_solver, solve_problem
from servoqp.qp.compiled import CompiledStack
from servoqp.qp.least_squares import (
    INFEASIBLE_INTERVAL,
    RANK_TOLERANCE,
    LeastSquares,
    SingularValues,
    scalar_minimiser,
    solve_least_squares,
)
from servoqp.qp.sources import (
    BoundsSource,
    HardLayout,
    InequalitySource,
    as_bound_sources,
    gather_hard,
    gather_rows,
    hard_names,
)
from servoqp.tasks.base import ControlContext, Task
from servoqp.terms import Bounds, Inequality


@dataclass
class Level:
    """One level of the hierarchy.

    Attributes:
        tasks: Equality tasks, weighted among themselves by their ``weight``.
        inequalities: Inequalities, satisfied as well as possible (least-squares slacks).
        name: A label for results.
    """

    tasks: Sequence[Task] = ()
    inequalities: Sequence[InequalitySource] = ()
    name: str = ""


@dataclass(frozen=True)
class LevelResult:
    """What one level achieved, measured at the returned command.

    Attributes:
        name: The level's label.
        status: ``optimal``; ``empty`` (no rows this step); ``failed`` (its QP could not be
            solved: see the hierarchy's status); ``not solved`` (below a failed level).
        task_residual: ``||A_k x + b_k||`` at the returned command.
        slack: ``||max(C_k x - d_k, 0)||``: how far its soft rows are from being met.
    """

    name: str
    status: str
    task_residual: float
    slack: float

    @property
    def objective(self) -> float:
        """``f_k = ||A_k x + b_k||^2 + ||max(C_k x - d_k, 0)||^2`` (see the module docstring)."""
        return self.task_residual**2 + self.slack**2


class HierarchyResult:
    """The outcome of a cascade.

    Attributes:
        qdot: The command (never NaN): the lexicographic optimum when :attr:`ok`; zeros when
            the hard constraints are infeasible; the solution of the levels above a failed one
            (it meets the hard constraints) otherwise.
        status: ``optimal``; ``infeasible: ...`` (the hard bounds or rows, named, admit no
            command); ``failed at level k (name): ...`` (a backend's numerical failure).
        solve_time: Seconds in the levels' solvers and the projections, in all.
        failed_level: The index of the level that failed, if one did.
    """

    __slots__ = ("_levels", "_residuals", "_stacked", "_statuses", "failed_level", "qdot",
                 "solve_time", "status")  # fmt: skip

    def __init__(
        self,
        stacked: StackedHierarchy,
        qdot: FloatArray,
        status: str,
        statuses: list[str],
        solve_time: float,
        failed_level: int | None = None,
    ) -> None:
        self.qdot = qdot
        self.status = status
        self.solve_time = solve_time
        self.failed_level = failed_level
        self._stacked = stacked
        self._statuses = statuses or ["not solved"] * len(stacked.levels)
        self._levels: list[LevelResult] | None = None
        # Measured now: a compiled stack's rows are its buffers, which the next step rewrites.
        x = contiguous(qdot)
        self._residuals = [
            _kernels.residual_norm(contiguous(level.A), contiguous(level.b), x)
            if len(level.b) else 0.0
            for level in stacked.levels
        ]  # fmt: skip

    @property
    def ok(self) -> bool:
        """Whether every level was solved to its lexicographic optimum."""
        return self.status == "optimal"

    def active(self) -> dict[str, float]:
        """What of the hard set binds at :attr:`qdot`, by source (:meth:`HardLayout.active`).

        Empty where the hierarchy does not know its sources' layout.
        """
        layout = self._stacked.layout
        return layout.active(self.qdot, self._stacked.hard) if layout is not None else {}

    def task_residuals(self) -> list[float]:
        """Every level's ``||A_k x + b_k||`` at :attr:`qdot`, in order (0 for a level of none).

        Measured when the result is made (the rows of a compiled stack are rewritten by the
        next step; the result stays true after it).
        """
        return list(self._residuals)

    @property
    def levels(self) -> list[LevelResult]:
        """Every level's result, in order, measured at :attr:`qdot` (when first asked)."""
        if self._levels is None:
            x = self.qdot
            levels = []
            for level, level_status, residual in zip(
                self._stacked.levels, self._statuses, self.task_residuals(), strict=True
            ):
                slack = (
                    _norm(np.maximum(level.soft.G @ x - level.soft.h, 0.0))
                    if len(level.soft.h)
                    else 0.0
                )
                levels.append(LevelResult(level.name, level_status, residual, slack))
            self._levels = levels
        return self._levels


REACH = 1e6
"""Every command stays in the box ``|x_i| <= REACH * scale`` (:func:`data_scale`), a hard bound
of the cascade beside the given ones. A least violation reached only beyond it (two soft rows
parallel but for round-off, met together at ``|x| ~ 1e15``) is taken at the box: a command of
that size is none a robot can use."""

BOUND_TOLERANCE = 1e-9
"""The most the returned command crosses a hard bound or hard row by (absolute), as computed by
any summation order: a row's crossing plus its round-off (:func:`_row_round_off`)."""

ROUND_OFF = 2.0 * float(np.finfo(float).eps)
"""Twice the unit round-off: ``|fl(g x) - g x| <= n ROUND_OFF |g| |x|`` bounds a dot product of
``n`` terms computed in any order (twice the classical bound, for an ``h`` beside it)."""

PROJECTION_OPTIONS = MappingProxyType({"primal_tol": 1e-12})
"""DAQP's settings for the projections on the hard set (``P = I``: exact active set)."""


SVD_IN_KERNEL = 16
"""A first level whose rows' smaller side is at most this is solved by one compiled call
(:meth:`_Stage.first_level`): there numba's ``dgesdd`` is scipy's to the bit (measured: beyond
about 33 on both sides its blocked path rounds otherwise; docs/qp.md, "Fewer calls a step")."""


def _rows(matrix: FloatArray) -> bool:
    """Whether ``matrix`` is float64 and C-contiguous: rows a compiled call takes as they are."""
    return matrix.dtype == np.float64 and matrix.flags.c_contiguous


def _norm(vector: FloatArray) -> float:
    return math.sqrt(float(vector @ vector))


def _zero_crosses(stacked: StackedHierarchy) -> bool:
    """Whether the zero command crosses a hard bound or row."""
    h = stacked.hard.h
    return (
        max(stacked.lb.tolist()) > 0.0
        or min(stacked.ub.tolist()) < 0.0
        or (len(h) > 0 and min(h.tolist()) < 0.0)
    )


def _crossing(stacked: StackedHierarchy, x: FloatArray, *, certain: bool = False) -> float:
    """How far ``x`` crosses a hard bound or hard row (0 if it meets them all; inf if NaN).

    ``certain``: the most any evaluation can find, each row's crossing plus its round-off
    (:func:`_row_round_off`; bounds compare exactly). Compiled
    (:func:`servoqp.qp._kernels.crossing`) but where ``certain``.
    """
    G, h = stacked.hard.G, stacked.hard.h
    if not certain:
        Gx = G @ x if G.size >= _kernels.SMALL else _NO_VALUES
        lb, ub = argument(stacked.lb), argument(stacked.ub)
        return float(_kernels.crossing(argument(x), lb, ub, argument(G), argument(h), Gx))
    values = x.tolist()
    if not math.isfinite(sum(values)):
        return math.inf
    sub = operator.sub
    excess: float = max(
        0.0, max(map(sub, stacked.lb.tolist(), values)), max(map(sub, values, stacked.ub.tolist()))
    )
    if not len(h):
        return excess
    if G.size >= 32:
        rows = G @ x - h + _row_round_off(stacked, x)
        return max(excess, float(rows.max()))
    scale = (len(values) + 1) * ROUND_OFF
    sizes = [abs(v) for v in values]
    for row, h_i in zip(G.tolist(), h.tolist(), strict=True):
        row_x = sum(map(operator.mul, row, values))
        size = sum(abs(g) * s for g, s in zip(row, sizes, strict=True))
        excess = max(excess, row_x - h_i + scale * (size + abs(h_i)))
    return excess


def _row_round_off(stacked: StackedHierarchy, x: FloatArray) -> FloatArray:
    """How far round-off can move each hard row's value ``G_i x - h_i``, by any summation order.

    ``(n + 1) ROUND_OFF (|G_i| |x| + |h_i|)``: a numpy, a BLAS or a Python sum of the row may
    each give a different value within it (at ``|x| ~ 4e7``, as counterexample D's box edge, it
    is 4e-8, far above :data:`BOUND_TOLERANCE`).
    """
    G, h = stacked.hard.G, stacked.hard.h
    bound: FloatArray = (len(x) + 1) * ROUND_OFF * (np.abs(G) @ np.abs(x) + np.abs(h))
    return bound


_ONE_VECTOR = np.ones(1)
"""The direction of a robot of one input (never written to)."""
_NO_PRODUCTS = np.zeros((0, 0))
_NO_VALUES = np.zeros(0)
"""What a compiled loop is given for a matrix whose products it sums itself."""


def _not_finite(stacked: StackedHierarchy) -> str:
    """Which of a hierarchy's data holds NaN or inf (for a status)."""
    for level in stacked.levels:
        for what, values in (("rows", level.A), ("targets", level.b), ("soft rows", level.soft.G),
                             ("soft bounds", level.soft.h)):  # fmt: skip
            if not np.all(np.isfinite(values)):
                return f"{level.name}'s {what} hold NaN or inf"
    for what, values in (
        ("hard rows", stacked.hard.G),
        ("hard bounds of the rows", stacked.hard.h),
    ):
        if not np.all(np.isfinite(values)):
            return f"the {what} hold NaN or inf"
    if np.any(np.isnan(stacked.lb)) or np.any(np.isnan(stacked.ub)):
        return "the hard bounds hold NaN"
    return "the cascade's command is not finite"


def narrow_interval(low: float, high: float, slope: float, room: float) -> tuple[float, float]:
    """``[low, high]`` intersected with ``{y : slope y <= room}`` (empty: ``low > high``)."""
    if slope > 0.0:
        return low, min(high, room / slope)
    if slope < 0.0:
        return max(low, room / slope), high
    if room < -1e-12:
        return math.inf, -math.inf
    return low, high


class StackedLevel(NamedTuple):
    """One level's rows at one step: tasks ``||A x + b||^2 / 2`` and soft rows ``G x <= h``.

    Attributes:
        name: The level's label.
        A: Task rows, each task's scaled by ``sqrt(weight)`` (k x n).
        b: ``-sqrt(weight) (-gain e - de/dt)``: the residual is ``A x + b`` (k,).
        soft: The level's inequalities (m x n).
    """

    name: str
    A: FloatArray
    b: FloatArray
    soft: Inequality


class StackedHierarchy(NamedTuple):
    """The hierarchy's data at one step, before any solver sees it (save it to replay a step).

    Attributes:
        lb: Hard lower bounds on ``qdot`` (n,), ``-inf`` where none.
        ub: Hard upper bounds (n,), ``inf`` where none.
        hard: Hard rows ``G qdot <= h``.
        levels: The levels, highest priority first.
        layout: Which source each hard bound and row comes from (``None``: not known, as in
            a hierarchy built by hand).
    """

    lb: FloatArray
    ub: FloatArray
    hard: Inequality
    levels: list[StackedLevel]
    layout: HardLayout | None = None


class _Clock:
    """Solves a cascade's problems and keeps the time spent in them.

    A level's problem goes to :func:`~servoqp.qp.least_squares.solve_least_squares` with the
    chosen backend; a projection on the hard set always to DAQP (``P = I``, an exact active
    set, at :data:`PROJECTION_OPTIONS`).
    """

    def __init__(self, solver: str) -> None:
        self.solver = solver
        self.seconds = 0.0

    def level(
        self,
        problem: LeastSquares,
        feasible: FloatArray,
        unconstrained: FloatArray | None = None,
    ) -> BackendSolution:
        """A level's minimiser, certified.

        ``feasible`` meets every row of ``problem``; ``unconstrained`` is its least-norm
        least-squares point, if known.
        """
        start = time.perf_counter()
        solution = solve_least_squares(problem, self.solver, feasible, unconstrained)
        self.seconds += time.perf_counter() - start
        return solution

    def project(self, problem: qpsolvers.Problem) -> BackendSolution:
        """A projection's solution, by DAQP."""
        start = time.perf_counter()
        solution = solve_problem(problem, "daqp", daqp_options=PROJECTION_OPTIONS)
        self.seconds += time.perf_counter() - start
        return solution


def data_scale(stacked: StackedHierarchy) -> float:
    """The size of a hierarchy's data: its targets, soft and hard bounds, finite bounds."""
    parts = [1.0, float(np.max(np.abs(stacked.hard.h), initial=0.0))]
    for level in stacked.levels:
        parts.append(float(np.max(np.abs(level.b), initial=0.0)))
        parts.append(float(np.max(np.abs(level.soft.h), initial=0.0)))
    for bound in (stacked.lb, stacked.ub):
        parts.append(float(np.max(np.abs(bound[np.isfinite(bound)]), initial=0.0)))
    return max(parts)


def _squared_norms(matrix: FloatArray) -> FloatArray:
    """Each row's squared norm."""
    squares: FloatArray = (matrix * matrix).sum(axis=1)
    return squares


def _visible(reduced: FloatArray, original: FloatArray) -> np.ndarray:
    """Which reduced rows are more than round-off of their original norm.

    Round-off is :data:`RANK_TOLERANCE` times the original norm (``original``: squared norms).
    """
    visible: np.ndarray = _squared_norms(reduced) > RANK_TOLERANCE**2 * np.maximum(1.0, original)
    return visible


class _Stage:
    """One QP of the cascade in the reduced variables ``y`` (``x = x_p + N y``) and slacks ``w``.

    Holds what every stage shares: the hard bounds, the rows held so far and the basis ``N``;
    :meth:`level` writes a level's problem from its cost and soft rows, :meth:`one_direction`
    solves a level that has one direction left to move.
    """

    def __init__(self, stacked: StackedHierarchy) -> None:
        self.lb, self.ub = stacked.lb, stacked.ub
        if not (all_finite(self.lb) and all_finite(self.ub)):  # some inf
            reach = REACH * data_scale(stacked)  # the box every command stays in
            self.lb, self.ub = np.maximum(self.lb, -reach), np.minimum(self.ub, reach)
        self.lb, self.ub = argument(self.lb), argument(self.ub)
        self.held_G, self.held_h = (
            argument(stacked.hard.G),
            argument(stacked.hard.h),
        )
        self.N: FloatArray | None = None  # None: the identity
        self._bound_rows: tuple[FloatArray, FloatArray, np.ndarray] | None = None
        """For the current ``N``: it, ``[N; -N]`` on the inputs it moves, and which they are."""
        self._held_norm_cache: tuple[FloatArray, FloatArray] | None = None

    @property
    def free(self) -> int:
        """How many directions the levels so far leave free."""
        return len(self.lb) if self.N is None else self.N.shape[1]

    def reduce(self, matrix: FloatArray) -> FloatArray:
        """``matrix N``: rows over ``x`` as rows over ``y``."""
        return matrix if self.N is None else matrix @ self.N

    def level(
        self,
        x_p: FloatArray,
        AN: FloatArray,
        residual: FloatArray,
        soft_G: FloatArray,
        soft_room: FloatArray,
        damping: float = 0.0,
    ) -> LeastSquares:
        """A level's problem over ``z = [y w]``: ``min ||AN y + residual||^2 + ||w||^2``.

        (With ``damping ||y||^2`` added when damped.) The rows: the hard and held rows, the
        bounds, ``soft_G y - w <= soft_room`` and ``w >= 0``.

        Every held row's room ``h - G x_p`` and every bound's ``ub - x_p``, ``x_p - lb`` is
        clipped at 0: ``y = 0`` meets them even where ``x_p`` crosses one by round-off (the
        final safeguard of the cascade takes that back).
        """
        k, r = AN.shape
        m = soft_G.shape[0]
        held_G, held_h = self.held_G, self.held_h
        if not len(held_h):
            held_rows, held_room = np.zeros((0, r)), held_h
        else:
            held_rows = self.reduce(held_G)
            held_room = np.maximum(held_h - held_G @ x_p, 0.0)
        if self.N is not None and len(held_room):
            # A row in the span of the equalities above reduces to round-off: its room is
            # >= 0, so it holds at every y; passed on, it would be noise scaled up.
            keep = _visible(held_rows, _squared_norms(self.held_G))
            held_rows, held_room = held_rows[keep], held_room[keep]
        G_parts, h_parts = [held_rows], [held_room]
        z_lb: FloatArray | None
        z_ub: FloatArray | None
        if self.N is None:
            z_lb = np.minimum(self.lb - x_p, 0.0)
            z_ub = np.maximum(self.ub - x_p, 0.0)
        else:  # the bounds as rows on the inputs N moves
            if self._bound_rows is None or self._bound_rows[0] is not self.N:
                moving = _squared_norms(self.N) > RANK_TOLERANCE**2  # inputs N moves
                rows = np.concatenate((self.N[moving], -self.N[moving]))
                self._bound_rows = (self.N, rows, np.concatenate((moving, moving)))
            _, rows, moving = self._bound_rows
            G_parts.append(rows)
            h_parts.append(np.maximum(np.concatenate((self.ub - x_p, x_p - self.lb))[moving], 0.0))
            z_lb = z_ub = None
        extra = r if damping else 0
        if m or extra:
            M = np.zeros((k + m + extra, r + m))
            M[:k, :r] = AN
            M[k : k + m, r:] = np.eye(m)
            if extra:
                M[k + m :, :r] = math.sqrt(damping) * np.eye(r)
            c = np.concatenate((residual, np.zeros(m + extra)))
        else:
            M, c = AN, residual
        if m:
            G_parts = [
                np.concatenate((part, np.zeros((part.shape[0], m))), axis=1) for part in G_parts
            ]
            G_parts.append(np.concatenate((soft_G, -np.eye(m)), axis=1))
            h_parts.append(soft_room)
            z_lb = np.concatenate((np.full(r, -np.inf) if z_lb is None else z_lb, np.zeros(m)))
            z_ub = np.concatenate(
                (np.full(r, np.inf) if z_ub is None else z_ub, np.full(m, np.inf))
            )
        G = G_parts[0] if len(G_parts) == 1 else np.concatenate(G_parts)
        h = h_parts[0] if len(h_parts) == 1 else np.concatenate(h_parts)
        return LeastSquares(M, c, G, h, z_lb, z_ub)

    def admits(self, x_p: FloatArray, y: FloatArray) -> bool:
        """Whether ``y`` meets every row of a level without soft rows.

        The test :meth:`~servoqp.qp.least_squares.LeastSquares.meets` makes of the problem
        :meth:`level` writes, without writing it (compiled): with ``N`` the identity, the
        bounds and the held rows with their rooms clipped at 0, exactly as that test
        (:func:`servoqp.qp._kernels.admits`); in a reduced space, the held rows and the bounds
        as the rows :meth:`level` makes of them, within half that test's tolerance
        (:func:`servoqp.qp._kernels.admits_reduced`: ``False`` leaves the point to the
        problem's own test).
        """
        G = self.held_G
        if self.N is not None:
            return bool(_kernels.admits_reduced(
                y, x_p, argument(self.N), G, self.held_h, self.lb, self.ub, RANK_TOLERANCE**2,
                0.5,
            ))  # fmt: skip
        held = _NO_PRODUCTS if G.size < _kernels.SMALL else np.array((G @ y, G @ x_p))
        return bool(_kernels.admits(y, x_p, self.lb, self.ub, G, self.held_h, held))

    def first_level(
        self, A: FloatArray, b: FloatArray, x_p: FloatArray, damping: float = 0.0
    ) -> FloatArray | None:
        """A level of task rows only with ``N`` the identity, solved in one compiled call.

        :func:`servoqp.qp._kernels.first_level`: the level's residual, SVD, least-norm point
        and the test :meth:`admits` makes of it, each as the steps of
        :meth:`HierarchicalQP.solve_stacked` compute them (to the bit: numba's ``dgesdd`` is
        scipy's where the smaller side of ``A`` is at most :data:`SVD_IN_KERNEL`; the products
        numpy's, on C-contiguous rows). Where the point is admitted the level is held (``N``
        its null space) and ``x_p`` moved.

        Returns:
            The moved ``x_p``; ``None`` where the point crosses a row (a QP to solve), the
            data hold NaN or inf, or ``A`` is not of the kernel's shape or layout: the caller
            solves the level itself, nothing held.
        """
        k, n = A.shape
        if not (n >= 2 and 1 <= min(k, n) <= SVD_IN_KERNEL and _rows(A) and _rows(self.held_G)):
            return None
        x_out, vt = np.empty(n), np.empty((n, n), order="F")
        try:
            rank = _kernels.first_level(
                contiguous(A), contiguous(b), x_p, contiguous(self.lb), contiguous(self.ub),
                self.held_G, contiguous(self.held_h), damping, RANK_TOLERANCE, x_out, vt,
            )  # fmt: skip
        except np.linalg.LinAlgError:  # dgesdd did not converge: the caller's path decides
            return None
        if rank < 0:
            return None
        if rank:
            self.N = vt[rank:].T  # the null space, as SingularValues.null_space gives it
        return x_out

    def one_direction(
        self, A: FloatArray, b: FloatArray, x_p: FloatArray, damping: float = 0.0
    ) -> FloatArray | None:
        """A level of task rows only, with one direction ``n`` left: solved, and held.

        The same problem as :meth:`level` writes, in closed form on plain floats: the task's
        rows along ``n`` (those smaller than round-off of their own norm zeroed, as for any
        level), the bounds on the inputs ``n`` moves and the held rows along ``n`` (their
        rooms clipped at 0), and the minimiser of :func:`~servoqp.qp.least_squares.
        scalar_minimiser` on the interval they leave. Holding it leaves no direction free
        unless the level cannot move along ``n``.

        Returns:
            ``x_p + n y``, or ``None`` where the bounds and rows leave no ``y`` (beyond 1e-12).
        """
        reduced = self.N is not None
        n_vector = np.ascontiguousarray(self.N[:, 0]) if self.N is not None else _ONE_VECTOR
        G = self.held_G
        products = held = _NO_PRODUCTS
        if A.size >= _kernels.SMALL:  # numpy's products (below, summed in the loop itself)
            norms = _squared_norms(A) if reduced else A[:, 0]
            products = np.array((A @ n_vector, A @ x_p, norms))
        if len(self.held_h) and G.size >= _kernels.SMALL:
            norms = self._held_norms() if reduced else G[:, 0]
            held = np.array((G @ n_vector, G @ x_p, norms))
        p, q, low, high = _kernels.one_direction(
            argument(A), argument(b), n_vector, x_p, self.lb, self.ub, G, self.held_h, reduced,
            RANK_TOLERANCE**2, products, held,
        )  # fmt: skip
        y = scalar_minimiser(p + damping, q, low, high, [], [])
        if y is None:
            return None
        if math.sqrt(p) > RANK_TOLERANCE * max(1.0, math.sqrt(p)):  # the level moves along n
            self.N = np.zeros((len(x_p), 0))
        return x_p + y * n_vector

    def _held_norms(self) -> FloatArray:
        """The held rows' squared norms (kept while the held rows are the same)."""
        if self._held_norm_cache is None or self._held_norm_cache[0] is not self.held_G:
            self._held_norm_cache = (self.held_G, _squared_norms(self.held_G))
        return self._held_norm_cache[1]

    def hold(self, tasks: SingularValues, rows: FloatArray, room: FloatArray) -> None:
        """Hold a solved level below.

        Its reduced task rows (``tasks``, their SVD) in the basis; ``rows x <= room`` as rows.
        """
        if tasks.rank:
            basis = tasks.null_space()
            self.N = basis if self.N is None else self.N @ basis
        if rows.shape[0]:
            self.held_G = np.concatenate((self.held_G, rows))
            self.held_h = np.concatenate((self.held_h, room))


class HierarchicalQP:
    """A strict hierarchy, solved to its lexicographic optimum (see the module docstring).

    Args:
        levels: From the highest priority to the lowest.
        bounds: Hard bounds on ``qdot``: fixed :class:`Bounds`, or functions of the context
            (intersected).
        inequalities: Hard rows ``G qdot <= h``.
        damping: ``damping ||y||^2 / 2`` added to every level's cost (damped least squares:
            smaller velocities near a singularity, at the price of each level's optimum by
            ``O(damping)``); 0 (the default) keeps the exact lexicographic optimum.
        solver: A qpsolvers backend name (daqp is called directly).
    """

    def __init__(
        self,
        levels: Sequence[Level],
        *,
        bounds: Bounds | BoundsSource | Sequence[BoundsSource] | None = None,
        inequalities: Sequence[InequalitySource] = (),
        damping: float = 0.0,
        solver: str = "daqp",
    ) -> None:
        if not (math.isfinite(damping) and damping >= 0.0):
            raise ConfigError(f"hierarchy: damping must be >= 0 and finite, got {damping}.")
        self.levels = list(levels)
        self._names = [level.name or f"level {index}" for index, level in enumerate(self.levels)]
        self.bound_sources = as_bound_sources(bounds)
        self.hard_sources = list(inequalities)
        self.bound_names, self.hard_names = hard_names(self.bound_sources, self.hard_sources)
        """Each bound source's name (:func:`~servoqp.qp.sources.source_name`), in order; after
        it, each hard row source's."""
        self.damping = float(damping)
        self.solver = check_solver(solver)
        self._regularisation = self.damping
        self._rows = CompiledStack([level.tasks for level in self.levels])

    def reset(self) -> None:
        """A new run: the cascade keeps nothing from one step to the next, so nothing to forget."""

    def stack(self, context: ControlContext) -> StackedHierarchy:
        """Evaluate every task and constraint of this step.

        The levels' task rows are the compiled stack's buffers (:mod:`servoqp.qp.compiled`),
        valid until the next step.
        """
        n = context.nu
        hard_bounds, hard, layout = gather_hard(
            self.bound_sources, self.bound_names, self.hard_sources, self.hard_names, context
        )
        lb = hard_bounds.lb if hard_bounds is not None else np.full(n, -np.inf)
        ub = hard_bounds.ub if hard_bounds is not None else np.full(n, np.inf)
        if len(self._names) != len(self.levels):  # levels added since
            self._names = [level.name or f"level {i}" for i, level in enumerate(self.levels)]
            self._rows = CompiledStack([level.tasks for level in self.levels])
        levels = []
        for name, level, (A, b) in zip(self._names, self.levels, self._rows.rows(context),
                                       strict=True):  # fmt: skip
            levels.append(StackedLevel(name, A, b, gather_rows(level.inequalities, context)))
        return StackedHierarchy(lb, ub, hard, levels, layout)

    def solve(self, context: ControlContext) -> HierarchyResult:
        """Solve the hierarchy for this step."""
        return self.solve_stacked(self.stack(context))

    def solve_stacked(self, stacked: StackedHierarchy) -> HierarchyResult:
        """Solve a hierarchy already evaluated (from :meth:`stack`, or saved and replayed).

        The cascade: a start that meets the hard constraints; one QP per level in the
        directions the levels above leave free (see the module docstring); the least-norm
        command among the last level's minimisers; a last check that no hard bound or row is
        crossed by more than :data:`BOUND_TOLERANCE`.
        """
        n = len(stacked.lb)
        clock = _Clock(self.solver)
        x_p = np.zeros(n)
        if _zero_crosses(stacked):  # zero is not a command the hard constraints allow
            start = self._hard_point(stacked, clock)
            if start is None:
                reason = self._why_infeasible(stacked, clock)
                return self._result(stacked, np.zeros(n), f"infeasible: {reason}", [], clock,
                                    None)  # fmt: skip
            x_p = start
        stage = _Stage(stacked)
        statuses: list[str] = []
        status, failed = "optimal", None
        for index, level in enumerate(stacked.levels):
            A, b, C, d = level.A, level.b, level.soft.G, level.soft.h
            if A.shape[0] == 0 and C.shape[0] == 0:
                statuses.append("empty")
                continue
            r = stage.free
            if r == 0:  # one command is left: it is this level's optimum
                statuses.append("optimal")
                continue
            if r == 1 and C.shape[0] == 0:  # one direction left: in closed form
                moved = stage.one_direction(A, b, x_p, self.damping)
                if moved is None:
                    statuses.append("failed")
                    status = f"failed at level {index} ({level.name}): {INFEASIBLE_INTERVAL}"
                    failed = index
                    break
                x_p = moved
                statuses.append("optimal")
                continue
            if stage.N is None and C.shape[0] == 0:  # a first level of task rows only
                solved = stage.first_level(A, b, x_p, self.damping)
                if solved is not None:  # in closed form: its least-norm point is admitted
                    x_p = solved
                    statuses.append("optimal")
                    continue
            AN = stage.reduce(A)
            if stage.N is not None and A.shape[0]:
                # A row in the span of the equalities above cannot move: numerically zero.
                seen = _visible(AN, _squared_norms(A))
                if not seen.all():
                    AN = AN * seen[:, None]
                if not seen.any() and C.shape[0] == 0:  # fixed by the levels above
                    statuses.append("optimal")
                    continue
            m = C.shape[0]
            soft_room = d - C @ x_p if m else d
            residual = A @ x_p + b
            # One SVD of the level's rows: what it leaves free, and its least-norm point (which
            # a level of one variable, solved in closed form, does not need).
            svd = SingularValues(AN)
            unconstrained = None
            if r + m > 1:
                unconstrained = svd.least_norm(residual, self.damping)
            if unconstrained is not None and m == 0 and stage.admits(x_p, unconstrained):
                y = unconstrained  # it meets every row: the level's minimiser, no QP to solve
            else:
                problem = stage.level(x_p, AN, residual, stage.reduce(C), soft_room, self.damping)
                if unconstrained is not None and m:
                    unconstrained = np.concatenate((unconstrained, np.zeros(m)))
                # y = 0 with the slacks x_p gives the soft rows meets every row of this stage.
                start = (
                    np.concatenate((np.zeros(r), np.maximum(-soft_room, 0.0)))
                    if m
                    else np.zeros(r)
                )
                solution = clock.level(problem, start, unconstrained)
                if solution.x is None:
                    statuses.append("failed")
                    status, failed = (
                        f"failed at level {index} ({level.name}): {solution.reason}",
                        index,
                    )
                    break
                y = solution.x[:r]
            x_p = x_p + (y if stage.N is None else stage.N @ y)
            statuses.append("optimal")
            # Hold this level below: its task rows in the basis, its soft rows as rows at the
            # slack x_p itself gives them.
            stage.hold(svd, C, d + np.maximum(C @ x_p - d, 0.0) if m else d)
        if failed is None and stage.free:
            x_p = self._least_norm(stage, x_p, clock)
        x, crossing = self._safeguard(stacked, x_p, clock)
        if not all_finite(x):  # never a NaN as a command
            x, status = np.zeros(n), f"failed: {_not_finite(stacked)}; the command is zero"
        elif crossing > BOUND_TOLERANCE and status == "optimal":
            status = f"failed: the command crosses a hard bound or row by {crossing:.3g}"
        statuses += ["not solved"] * (len(stacked.levels) - len(statuses))
        return self._result(stacked, x, status, statuses, clock, failed)

    @staticmethod
    def _least_norm(stage: _Stage, x_p: FloatArray, clock: _Clock) -> FloatArray:
        """The command of least norm among the last level's minimisers: ``min ||x_p + N y||``."""
        r = stage.free
        N = np.eye(r) if stage.N is None else stage.N
        problem = stage.level(x_p, N, x_p, np.zeros((0, r)), np.zeros(0))
        solution = clock.level(problem, np.zeros(r))
        if solution.x is None:  # the minimiser found is kept: it is as optimal
            return x_p
        return x_p + N @ solution.x

    def _hard_point(self, stacked: StackedHierarchy, clock: _Clock) -> FloatArray | None:
        """The command nearest zero that meets the hard bounds and rows (``None``: none does)."""
        n = len(stacked.lb)
        if np.any(stacked.lb > stacked.ub):
            return None
        G = stacked.hard.G if len(stacked.hard.h) else None
        h = stacked.hard.h if len(stacked.hard.h) else None
        problem = qpsolvers.Problem(
            np.eye(n), np.zeros(n), G, h, None, None, stacked.lb, stacked.ub
        )
        solution = clock.project(problem)
        if solution.x is None or _crossing(stacked, solution.x) > BOUND_TOLERANCE:
            return None
        return np.clip(solution.x, stacked.lb, stacked.ub)

    def _why_infeasible(self, stacked: StackedHierarchy, clock: _Clock) -> str:
        """Which hard bound or row admits no command (for the status)."""
        lb, ub = stacked.lb, stacked.ub
        crossed = np.flatnonzero(lb > ub)
        if crossed.size:
            i = int(crossed[0])
            return (
                f"input {i} has a lower bound {lb[i]:.6g} above its upper bound {ub[i]:.6g}"
                f" ({crossed.size} such input{'s' if crossed.size > 1 else ''}); the command"
                " is zero"
            )
        # The rows' least violation within the bounds: min ||s||^2 with G x - s <= h.
        G, h = stacked.hard.G, stacked.hard.h
        n, m = G.shape[1], G.shape[0]
        P = np.eye(n + m)
        P[:n, :n] *= 1e-6
        problem = qpsolvers.Problem(
            P, np.zeros(n + m), np.concatenate((G, -np.eye(m)), axis=1), h, None, None,
            np.concatenate((lb, np.full(m, -np.inf))), np.concatenate((ub, np.full(m, np.inf))),
        )  # fmt: skip
        solution = clock.project(problem)
        if solution.x is None:
            return "the hard bounds and rows admit no command; the command is zero"
        violation = G @ solution.x[:n] - h
        worst = int(np.argmax(violation))
        owner = f" ({stacked.layout.row_owner(worst)})" if stacked.layout is not None else ""
        return (
            f"the hard rows cannot all be met within the bounds: row {worst}{owner} by at least"
            f" {max(float(violation[worst]), 0.0):.3g} ({int(np.sum(violation > 1e-9))} row(s)"
            " in conflict); the command is zero"
        )

    def _safeguard(
        self, stacked: StackedHierarchy, x: FloatArray, clock: _Clock
    ) -> tuple[FloatArray, float]:
        """``x`` or its projection on the hard set, and the most any evaluation finds it across.

        A backend's tolerance can leave ``x`` across a bound or row.

        Bounds alone: clipped (each input moves by its own crossing, no more; a bound then
        holds exactly). Hard rows: kept when no summation order can find them crossed by more
        than :data:`BOUND_TOLERANCE` (:func:`_crossing`, ``certain``); otherwise the nearest point
        of the hard set held inward by each row's round-off, ``G x <= h - (n + 1) ROUND_OFF
        (|G| |x| + |h|)``, by DAQP (a strongly convex problem, solved exactly). The margin holds
        the guarantee on any numpy and BLAS: without it a command at ``|x| ~ 4e7`` met its row
        by one summation order and crossed it by 1.03e-9 by another.
        """
        crossing = _crossing(stacked, x)
        if crossing == 0.0:
            return x, crossing
        x = np.clip(x, stacked.lb, stacked.ub)
        crossing = _crossing(stacked, x, certain=True)
        if crossing <= BOUND_TOLERANCE:
            return x, crossing
        n = len(x)
        inward = stacked.hard.h - _row_round_off(stacked, x)
        problem = qpsolvers.Problem(
            np.eye(n), -x, stacked.hard.G, inward, None, None, stacked.lb, stacked.ub
        )
        solution = clock.project(problem)
        if solution.x is not None:
            x = np.clip(solution.x, stacked.lb, stacked.ub)
        return x, _crossing(stacked, x, certain=True)

    @staticmethod
    def _result(
        stacked: StackedHierarchy,
        x: FloatArray,
        status: str,
        statuses: list[str],
        clock: _Clock,
        failed: int | None,
    ) -> HierarchyResult:
        return HierarchyResult(stacked, x, status, statuses, clock.seconds, failed)
