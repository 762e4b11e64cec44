"""The cascade's contract (docs/qp.md): each level at its lexicographic optimum, no bound crossed.

Checked against an independent sequential solver (``lexicographic.py``: Clarabel, full space,
no null space), on the counterexamples an independent check found in the earlier cascade, and
on random hierarchies drawn by Hypothesis.
"""

from __future__ import annotations

import numpy as np
import pytest
import qpsolvers
from hypothesis import HealthCheck, given, reject, settings
from hypothesis import strategies as st
from qpsolvers.warnings import SparseConversionWarning

from lexicographic import (
    bound_excess,
    conditional_optima,
    evaluated_excess,
    excess,
    level_objective,
    lexicographic_reference,
    random_hierarchy,
)
from servoqp.qp.hierarchy import HierarchicalQP, StackedHierarchy, StackedLevel
from servoqp.terms import Inequality
from test_dependencies import REQUIRED_SOLVERS

SOLVERS = sorted(REQUIRED_SOLVERS & set(qpsolvers.available_solvers))
INF = np.inf


def hierarchy(n, levels, lb=None, ub=None, G=None, h=None) -> StackedHierarchy:
    """Levels as ``(A, b, C, d)``: residual ``A x - b``, soft rows ``C x <= d``."""
    stacked = []
    for index, (A, b, C, d) in enumerate(levels):
        stacked.append(
            StackedLevel(
                f"L{index}",
                np.array(A, float).reshape(-1, n),
                -np.array(b, float),
                Inequality(np.array(C, float).reshape(-1, n), np.array(d, float)),
            )
        )
    return StackedHierarchy(
        np.full(n, -INF) if lb is None else np.array(lb, float),
        np.full(n, INF) if ub is None else np.array(ub, float),
        Inequality(
            np.zeros((0, n)) if G is None else np.array(G, float),
            np.zeros(0) if h is None else np.array(h, float),
        ),
        stacked,
    )


# What an independent lexicographic solver found wrong in the earlier cascade (daqp): a level
# "failed" though it had a least-violation solution (A, B, D), a bound crossed (C), a polish
# that blew up (E), a level worse than its optimum (F), a slack reported as 0 (G), HiGHS hanging
# (I). Each is now solved to its optimum on every backend.
COUNTEREXAMPLES = {
    "A_optimum_lost": hierarchy(
        3,
        [
            ([[-0.1391, 0.3509, 0.4988]], [-0.0985], [], []),
            ([[12.61, -11.34, 47.71]], [122.1], [], []),
        ],
        ub=[INF, INF, 1.8103],
        G=[[0.9209, -0.8520, -0.3465]],
        h=[-0.9521],
    ),
    "B_false_failure": hierarchy(
        2,
        [
            ([], [], [[-0.4020, 2.2396], [0.4195, -1.3688]], [-5.0826, 2.1115]),
            ([], [], [[-0.6985, -0.4088]], [-0.9452]),
        ],
    ),
    "C_bound_crossed": hierarchy(
        3,
        [
            ([[0.40813, 0.55345, 0.46698]], [0.12714], [[-4.1774, 2.4304, 1.3139]], [-3.2696]),
            ([[0.40813, 0.55345, 0.46698]], [0.12714], [], []),
        ],
        ub=[0.17584, INF, 0.11977],
    ),
    "D_level_0_infeasible": hierarchy(
        3,
        [
            (
                [],
                [],
                [[2.15757333, 4.20822887, -2.46019117], [-24.51901557, -47.82299994, 27.95801415]],
                [1.6931028, -41.6974074],
            ),
            ([], [], [[0.91429306, -1.29663802, -0.564044]], [0.80166157]),
        ],
        G=[[-0.37184932, -0.80247425, -0.20438534]],
        h=[-1.44103807],
    ),
    "E_polish_blows_up": hierarchy(2, [([[1, 0.5]], [1], [], []), ([[0.3, 0.15]], [2], [], [])]),
    "F_better_below_worse_above": hierarchy(
        2,
        [
            ([[0.03124, 0.01497]], [0.01274], [[1.1080, 0.1679]], [-0.9795]),
            ([[-0.8914, -0.4483]], [1.2290], [], []),
        ],
    ),
    "G_slack_reported": hierarchy(
        2, [([[1, 0], [0, 1]], [1, 1], [], []), ([], [], [[1, 0]], [0])]
    ),
    "I_highs_hung": hierarchy(
        3,
        [
            ([], [], [[-0.1405, 1.4096, 0.2135]], [3.1197]),
            ([[-0.8692, 0.8283, 1.3005]], [-1.42], [], []),
        ],
        lb=[-0.7635, -1.9598, -2.8411],
        ub=[-0.4792, 3.6322, 3.2710],
    ),
}

CASE_TOLERANCE = 1e-6
"""Each level of a counterexample within this (relative to ``1 + optimum``) of its optimum."""


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("name", sorted(COUNTEREXAMPLES))
def test_the_counterexamples_reach_every_level_s_optimum(name, solver, recwarn):
    problem = COUNTEREXAMPLES[name]
    result = HierarchicalQP([], solver=solver).solve_stacked(problem)
    assert result.ok, result.status
    assert bound_excess(problem, result.qdot) <= 1e-9
    # ... and by any summation order of any numpy or BLAS (D's command is at |x| ~ 4e7, where
    # round-off alone is 4e-8): the guarantee holds with a margin, not on round-off.
    assert evaluated_excess(problem, result.qdot) <= 1e-9
    reference = lexicographic_reference(problem)
    for level, reported, optimum in zip(
        problem.levels, result.levels, reference.objectives, strict=True
    ):
        objective = level_objective(level, result.qdot)
        if name == "D_level_0_infeasible" and level.name == "L0":
            # The two rows are not quite parallel: their violation falls towards 0 as |x| grows
            # (0 at |x| ~ 2e10). Within the cascade's box (docs/qp.md) it is 3.698 at its edge,
            # below the 3.875 where the interior-point reference stops; the earlier cascade
            # returned 1738.7.
            assert objective <= optimum
            assert objective == pytest.approx(3.698, abs=1e-3)
            continue
        assert excess(objective, optimum) <= CASE_TOLERANCE, (level.name, objective, optimum)
        # What a level reports is what the command gives it (G: a slack of 1 reported as 0).
        assert reported.objective == pytest.approx(objective, rel=1e-9, abs=1e-12)
    # osqp and clarabel are handed CSC matrices on every path (qpsolvers warns on a conversion)
    converted = [w for w in recwarn if issubclass(w.category, SparseConversionWarning)]
    assert not converted, converted[0].message if converted else ""


def test_a_slack_is_reported_where_it_is():
    result = HierarchicalQP([]).solve_stacked(COUNTEREXAMPLES["G_slack_reported"])
    assert result.levels[1].slack == pytest.approx(1.0, abs=1e-9)
    assert result.levels[0].task_residual == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize(
    ("lb", "ub", "status"),
    [
        (
            [1.0, 1.0],
            [-1.0, -1.0],
            "infeasible: input 0 has a lower bound 1 above its upper bound",
        ),
        ([0.5, 0.5], [1.0, 1.0], "optimal"),
    ],
)
@pytest.mark.parametrize("levels", [[], [([], [], [], [])]], ids=["no level", "an empty level"])
def test_bounds_are_checked_with_no_level_or_empty_ones(lb, ub, status, levels):
    """H: with no level (or only empty ones) the bounds still decide the status and command."""
    problem = hierarchy(2, levels, lb=lb, ub=ub)
    result = HierarchicalQP([]).solve_stacked(problem)
    assert result.status.startswith(status)
    if result.ok:
        np.testing.assert_allclose(result.qdot, [0.5, 0.5])  # the least-norm command allowed
    else:
        np.testing.assert_array_equal(result.qdot, np.zeros(2))  # the documented safe command


def test_infeasible_hard_rows_name_the_row():
    problem = hierarchy(2, [([[1, 0]], [0], [], [])], G=[[1, 0], [-1, 0]], h=[-1.0, -1.0])
    result = HierarchicalQP([]).solve_stacked(problem)
    assert result.status.startswith("infeasible: the hard rows cannot all be met")
    assert "row" in result.status
    np.testing.assert_array_equal(result.qdot, np.zeros(2))
    assert [level.status for level in result.levels] == ["not solved"]


def test_levels_below_a_failure_are_reported_at_the_command():
    """Every level has a result, measured at the returned command, whatever happens above."""
    problem = hierarchy(
        2, [([[1, 0]], [1], [], []), ([[0, 1]], [2], [], [])], lb=[1, 0], ub=[0, 1]
    )
    result = HierarchicalQP([]).solve_stacked(problem)
    assert not result.ok
    assert len(result.levels) == 2
    assert result.levels[1].task_residual == pytest.approx(2.0)


# Hypothesis draws the structure (size, depth, rows) and a seed for the numbers; derandomised so
# that a run in CI is the run measured here. ``decades = 0.5``: rows and targets within half a
# decade of 1 (docs/qp.md gives the figures at 1.5 decades too). Each level is judged against
# its least objective with the levels above held where the cascade put them
# (``conditional_optima``): the lexicographic optimum, measured without the sequential
# reference's sensitivity to its own round-off above.
PROPERTY_TOLERANCE = {"daqp": 1e-6, "proxqp": 1e-6, "osqp": 1e-6, "clarabel": 1e-6}
"""Each level within this of its least objective (relative to ``1 + optimum``), per backend."""


@pytest.mark.parametrize("solver", SOLVERS)
@settings(
    max_examples=40,
    derandomize=True,
    deadline=None,
    suppress_health_check=[
        HealthCheck.function_scoped_fixture,
        HealthCheck.too_slow,
        HealthCheck.filter_too_much,
    ],
)
@given(n=st.integers(4, 30), depth=st.integers(2, 5), seed=st.integers(0, 2**32 - 1))
def test_random_hierarchies_reach_the_lexicographic_optimum(solver, n, depth, seed):
    problem = random_hierarchy(np.random.default_rng(seed), n, depth, decades=0.5)
    result = HierarchicalQP([], solver=solver).solve_stacked(problem)
    assert result.ok, result.status  # the generator's hard sets are feasible
    assert bound_excess(problem, result.qdot) <= 1e-9
    assert evaluated_excess(problem, result.qdot) <= 1e-9
    try:
        optima = conditional_optima(problem, result.qdot)
    except RuntimeError:  # the judge itself stalled: this example cannot be judged
        reject()
    for level, optimum in zip(problem.levels, optima, strict=True):
        objective = level_objective(level, result.qdot)
        assert excess(objective, optimum) <= PROPERTY_TOLERANCE[solver], level.name


@pytest.mark.parametrize("seed", range(30))
def test_a_level_with_one_direction_left_reaches_its_optimum(seed):
    """The paper's shape: 3 task rows over 4 inputs, then a level along the one direction left
    (solved in closed form), with bounds and hard rows that bind; judged as any level is."""
    rng = np.random.default_rng(seed)
    n = 4
    G = rng.normal(size=(3, n))
    problem = hierarchy(
        n,
        [
            (rng.normal(size=(3, n)), 3.0 * rng.normal(size=3), np.zeros((0, n)), []),
            (rng.normal(size=(1, n)), 3.0 * rng.normal(size=1), np.zeros((0, n)), []),
            (np.eye(n), np.zeros(n), np.zeros((0, n)), []),  # nothing left: already optimal
        ],
        lb=np.full(n, -0.4),
        ub=np.full(n, 0.4),
        G=G,
        h=rng.uniform(0.05, 0.3, size=3),
    )
    result = HierarchicalQP([]).solve_stacked(problem)
    assert result.ok, result.status
    assert bound_excess(problem, result.qdot) <= 1e-9
    optima = conditional_optima(problem, result.qdot)
    for level, optimum in zip(problem.levels, optima, strict=True):
        assert excess(level_objective(level, result.qdot), optimum) <= 1e-6, level.name
