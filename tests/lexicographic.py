"""An independent lexicographic solver, random hierarchies, and how far a solution is from optimal.

The reference shares nothing with :mod:`servoqp.qp.hierarchy`: no null space, no backend of
servoqp's, no regularisation. It solves one QP per level over the full ``x`` (and the level's
slacks) on Clarabel, an interior-point solver that takes semi-definite costs and equality rows:

    level k:  minimise   ||A_k x + b_k||^2 / 2 + ||w_k||^2 / 2
              subject to lb <= x <= ub,  G x <= h                      (hard)
                         C_k x - w_k <= d_k,  w_k >= 0                   (this level's rows)
                         |A_j x - A_j x_j| <= HOLD       for every j < k (residuals held)
                         C_j x <= d_j + w_j + HOLD       for every j < k (slacks held)

where ``x_j`` and ``w_j`` are its own solutions of the levels above, and ``HOLD`` (relative to
each row's scale) leaves the held set an interior, which an interior-point method needs; where
Clarabel still stops short, the level is solved again with a ten times looser ``HOLD`` (up to
1e4 times). Each
level is then a little freer than in the exact lexicographic problem: the reference is, if
anything, optimistic, which makes a comparison against it stricter, never looser. A level's objective is
``||A x + b||^2 + ||max(C x - d, 0)||^2`` (the docs' definition, without the 1/2).
"""

from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction

import clarabel
import numpy as np
from scipy import sparse

from servoqp.qp.hierarchy import StackedHierarchy, StackedLevel
from servoqp.terms import Inequality

HOLD = 1e-12
"""How much the reference lets an upper level's held rows give (relative to their scale)."""


@dataclass(frozen=True)
class Reference:
    """The reference's answer: ``objectives[k]`` the least objective of level k, in order.

    ``feasible`` is False when the hard constraints alone admit no ``x``.
    """

    feasible: bool
    objectives: list[float]
    x: np.ndarray


def level_objective(level: StackedLevel, x: np.ndarray) -> float:
    """``||A x + b||^2 + ||max(C x - d, 0)||^2``."""
    residual = level.A @ x + level.b if len(level.b) else np.zeros(0)
    slack = np.maximum(level.soft.G @ x - level.soft.h, 0.0) if len(level.soft.h) else np.zeros(0)
    return float(residual @ residual + slack @ slack)


def bound_excess(problem: StackedHierarchy, x: np.ndarray) -> float:
    """How far ``x`` crosses a hard bound or hard row (0 if it crosses none)."""
    excess = max(0.0, float(np.max(problem.lb - x)), float(np.max(x - problem.ub)))
    if len(problem.hard.h):
        excess = max(excess, float(np.max(problem.hard.G @ x - problem.hard.h)))
    return excess


def evaluated_excess(problem: StackedHierarchy, x: np.ndarray) -> float:
    """The most any floating-point evaluation of ``G x - h`` can find ``x`` across a hard row.

    The row's exact value (in rationals, no round-off), plus the classical bound on the error of
    a dot product of ``n`` terms summed in any order, ``gamma_n (|G_i| |x| + |h_i|)`` with
    ``gamma_n = n u / (1 - n u)``: what numpy, any BLAS or a Python sum can compute. Bounds
    compare exactly (no arithmetic).
    """
    worst = max(0.0, float(np.max(problem.lb - x)), float(np.max(x - problem.ub)))
    n = len(x) + 1  # the row's terms and h
    u = np.finfo(float).eps / 2
    gamma = n * u / (1 - n * u)
    for g, h in zip(problem.hard.G, problem.hard.h, strict=True):
        exact = sum(Fraction(float(a)) * Fraction(float(b)) for a, b in zip(g, x, strict=True))
        exact -= Fraction(float(h))
        scale = float(np.abs(g) @ np.abs(x) + abs(h))
        worst = max(worst, float(exact) + gamma * scale)
    return worst


def _clarabel(
    P: np.ndarray, q: np.ndarray, eq: tuple[np.ndarray, np.ndarray], ineq: tuple
) -> tuple[str, np.ndarray]:
    A_eq, b_eq = eq
    A_in, b_in = ineq
    A = np.vstack((A_eq, A_in))
    b = np.concatenate((b_eq, b_in))
    cones = []
    if len(b_eq):
        cones.append(clarabel.ZeroConeT(len(b_eq)))
    if len(b_in):
        cones.append(clarabel.NonnegativeConeT(len(b_in)))
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = 1e-11
    settings.tol_feas = 1e-11
    settings.max_iter = 400
    solver = clarabel.DefaultSolver(
        sparse.csc_matrix(np.triu(P)), q, sparse.csc_matrix(A), b, cones, settings
    )
    solution = solver.solve()
    return str(solution.status), np.asarray(solution.x)


def box(problem: StackedHierarchy) -> float:
    """The contract's box, ``|x_i| <= 1e6 scale``, ``scale`` the largest target, soft or hard
    right-hand side or finite bound, at least 1 (docs/qp.md)."""
    parts = [1.0, float(np.max(np.abs(problem.hard.h), initial=0.0))]
    for level in problem.levels:
        parts += [float(np.max(np.abs(level.b), initial=0.0))]
        parts += [float(np.max(np.abs(level.soft.h), initial=0.0))]
    for bound in (problem.lb, problem.ub):
        parts.append(float(np.max(np.abs(bound[np.isfinite(bound)]), initial=0.0)))
    return 1e6 * max(parts)


def _hard_rows(
    problem: StackedHierarchy, boxed: bool = False
) -> tuple[list[np.ndarray], list[np.ndarray]]:
    """The hard rows and bounds (and the box, if ``boxed``) as rows."""
    n = len(problem.lb)
    lb, ub = problem.lb, problem.ub
    if boxed:
        reach = box(problem)
        ub, lb = np.minimum(ub, reach), np.maximum(lb, -reach)
    upper, lower = np.isfinite(ub), np.isfinite(lb)
    rows = [problem.hard.G, np.eye(n)[upper], -np.eye(n)[lower]]
    rhs = [problem.hard.h, ub[upper], -lb[lower]]
    return rows, rhs


def _least_objective(
    problem: StackedHierarchy, level: StackedLevel, held: list[tuple[np.ndarray, ...]]
) -> np.ndarray:
    """The ``x`` of least ``f`` for ``level`` under the hard set and ``held`` upper levels.

    ``held``: ``(A_j, A_j x_j, C_j, d_j + w_j)`` of each upper level.
    """
    x = _least_objective_in(problem, level, held, boxed=False)
    if np.max(np.abs(x)) <= box(problem):
        return x
    return _least_objective_in(problem, level, held, boxed=True)


def _least_objective_in(
    problem: StackedHierarchy,
    level: StackedLevel,
    held: list[tuple[np.ndarray, ...]],
    boxed: bool,
) -> np.ndarray:
    n = len(problem.lb)
    rows, rhs = _hard_rows(problem, boxed)
    A, b, C, d = level.A, level.b, level.soft.G, level.soft.h
    m = len(d)
    P = np.zeros((n + m, n + m))
    P[:n, :n] = A.T @ A
    P[n:, n:] = np.eye(m)
    q = np.concatenate((A.T @ b, np.zeros(m)))

    def pad(M: np.ndarray, m: int = m) -> np.ndarray:
        return np.hstack((M, np.zeros((M.shape[0], m))))

    status = "not run"
    for give in (HOLD, 10 * HOLD, 100 * HOLD, 1e3 * HOLD, 1e4 * HOLD):
        ineq_A = [pad(M) for M in rows]
        ineq_b = list(rhs)
        for A_j, Ax_j, C_j, dw_j in held:
            tol = give * (1.0 + np.abs(Ax_j))
            ineq_A += [pad(A_j), pad(-A_j), pad(C_j)]
            ineq_b += [Ax_j + tol, -Ax_j + tol, dw_j + give * (1.0 + np.abs(dw_j))]
        if m:
            ineq_A += [np.hstack((C, -np.eye(m))), np.hstack((np.zeros((m, n)), -np.eye(m)))]
            ineq_b += [d, np.zeros(m)]
        status, z = _clarabel(
            P, q, (np.zeros((0, n + m)), np.zeros(0)),
            (np.vstack(ineq_A), np.concatenate(ineq_b)),
        )  # fmt: skip
        if status in ("Solved", "AlmostSolved"):
            return np.asarray(z[:n])
    raise RuntimeError(f"the reference failed at a level: Clarabel {status}")


def _held(level: StackedLevel, x: np.ndarray) -> tuple[np.ndarray, ...]:
    C, d = level.soft.G, level.soft.h
    return (level.A, level.A @ x, C, d + np.maximum(C @ x - d, 0.0))


def lexicographic_reference(problem: StackedHierarchy) -> Reference:
    """Solve ``problem`` level by level (see the module docstring)."""
    n = len(problem.lb)
    rows, rhs = _hard_rows(problem)
    status, _ = _clarabel(
        np.zeros((n, n)), np.zeros(n), (np.zeros((0, n)), np.zeros(0)),
        (np.vstack(rows), np.concatenate(rhs)),
    )  # fmt: skip
    if "Infeasible" in status:
        return Reference(False, [], np.zeros(n))
    held: list[tuple[np.ndarray, ...]] = []
    objectives: list[float] = []
    x = np.zeros(n)
    for level in problem.levels:
        x = _least_objective(problem, level, held)
        objectives.append(level_objective(level, x))
        held.append(_held(level, x))
    return Reference(True, objectives, x)


def conditional_optima(problem: StackedHierarchy, x: np.ndarray) -> list[float]:
    """For each level, its least objective with every upper level held where ``x`` has it.

    ``x`` is lexicographically optimal when each of its levels' objectives equals this (the
    sequential reference cannot judge a level below one whose optimum it reached less exactly
    than ``x`` did: on an ill-conditioned hierarchy 1e-10 above can be worth 1e-4 below).
    """
    held = [_held(level, x) for level in problem.levels]
    return [
        level_objective(level, _least_objective(problem, level, held[:k]))
        for k, level in enumerate(problem.levels)
    ]


def random_hierarchy(
    rng: np.random.Generator, n: int, depth: int, decades: float = 1.5
) -> StackedHierarchy:
    """A hierarchy of the kinds a user meets, with a feasible hard set.

    ``n`` variables, ``depth`` levels of 1 to ``n`` rows each, equalities and inequalities
    mixed; levels feasible or not; hard bounds active or not, some infinite; rank-deficient
    levels; rows duplicated within and across levels; rows of very different scales.
    """
    x0 = rng.normal(size=n)  # in the hard set
    width = rng.uniform(0.05, 2.0, size=n)
    lb = np.where(rng.random(n) < 0.7, x0 - width * rng.random(n), -np.inf)
    ub = np.where(rng.random(n) < 0.7, x0 + width * rng.random(n), np.inf)
    k_hard = int(rng.integers(0, 3))
    G = rng.normal(size=(k_hard, n))
    h = G @ x0 + rng.uniform(0.0, 1.0, size=k_hard)
    seen: list[np.ndarray] = [G] if k_hard else []
    levels = []
    for index in range(depth):
        rows = int(rng.integers(1, n + 1))
        k = int(rng.integers(0, rows + 1))  # equality rows; the rest are inequalities
        A = _rows(rng, k, n, seen, decades)
        target = rng.normal(size=k) * 10.0 ** rng.uniform(-decades, decades)
        if k and rng.random() < 0.4:  # reachable from the hard set
            target = A @ (x0 + 0.1 * rng.normal(size=n))
        C = _rows(rng, rows - k, n, seen, decades)
        d = C @ x0 + rng.normal(size=rows - k) * 2.0
        if rows - k >= 2 and rng.random() < 0.3:  # two rows that cannot both hold
            C[1] = -C[0] * rng.uniform(0.5, 2.0)
            d[1] = -d[0] * rng.uniform(0.5, 2.0) - 1.0
        seen += [A, C]
        levels.append(StackedLevel(f"level {index}", A, -target, Inequality(C, d)))
    return StackedHierarchy(lb, ub, Inequality(G, h), levels)


def _rows(
    rng: np.random.Generator, count: int, n: int, seen: list[np.ndarray], decades: float
) -> np.ndarray:
    if count == 0:
        return np.zeros((0, n))
    rank = count if rng.random() < 0.6 else int(rng.integers(1, count + 1))
    M = rng.normal(size=(count, rank)) @ rng.normal(size=(rank, n))
    M *= (10.0 ** rng.uniform(-decades, decades, size=count))[:, None]
    pool = [row for block in seen for row in block]
    if pool and rng.random() < 0.3:  # a row of an upper level (or a hard row), rescaled
        M[int(rng.integers(count))] = pool[int(rng.integers(len(pool)))] * rng.uniform(-3, 3)
    if count >= 2 and rng.random() < 0.2:  # a row twice in this level
        M[1] = M[0]
    return M


def excess(objective: float, reference: float) -> float:
    """How much worse than the reference, relative to the level's scale (0 if not worse)."""
    return max(0.0, objective - reference) / (1.0 + reference)
