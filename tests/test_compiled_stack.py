"""The compiled stack: tasks' rows written in place into buffers allocated once, the same rows as
the tasks' own values; and the cascade's compiled loops against their Python statements."""

from __future__ import annotations

import math
import operator

import numpy as np
import pytest

from lexicographic import random_hierarchy
from servoqp.config.schema import CameraConfig
from servoqp.controllers.base import Diagnostics
from servoqp.exceptions import ControlError
from servoqp.qp import _kernels, hierarchy
from servoqp.qp.compiled import CompiledStack
from servoqp.qp.hierarchy import SVD_IN_KERNEL, HierarchicalQP
from servoqp.qp.least_squares import RANK_TOLERANCE, SingularValues
from servoqp.tasks import (
    ControlContext,
    JointTask,
    PanCentringTask,
    Task,
    TaskRows,
    TaskValue,
    VisualPointsTask,
)
from servoqp.terms import Inequality

from conftest import at
from paper_runs import scenario


@pytest.fixture(scope="module")
def world():
    return scenario("paper_method2", camera=CameraConfig(interaction="current"))


def context_at(world, q, t=0.0):
    return ControlContext(world.robot, world.sensors.measure(q, t, "O0", True))


class Evaluated(Task):
    """A task of the easy way only: another task's value, returned as a new record."""

    def __init__(self, inner: Task, **kwargs) -> None:
        super().__init__(gain=inner.gain, **kwargs)
        self.inner = inner

    def evaluate(self, context):
        value = self.inner.evaluate(context)
        return TaskValue(value.e.copy(), value.J.copy(), value.feedforward)


class Idle(Task):
    """A task with nothing to do (as a detour not engaged): its rows of zeros, inactive."""

    def evaluate(self, context):
        return TaskValue.inactive(2, context.nu)


class Resized(Task):
    """A task that changes its number of rows between steps (refused by a compiled stack)."""

    def __init__(self) -> None:
        super().__init__()
        self.rows_now = 2

    def evaluate(self, context):
        return TaskValue(np.ones(self.rows_now), np.ones((self.rows_now, context.nu)))


def rows_by_formula(tasks, context):
    """``sqrt(w) J`` and ``sqrt(w) (gain e + de/dt)`` of every active task, stacked."""
    A, b = [], []
    for task in tasks:
        value = task.evaluate(context)
        if not value.active:
            continue
        scale = math.sqrt(task.weight)
        rate = task.gain * value.e + (0.0 if value.feedforward is None else value.feedforward)
        A.append(scale * value.J)
        b.append(scale * rate)
    return np.concatenate(A), np.concatenate(b)


def test_in_place_and_adapted_tasks_give_the_same_rows(world):
    """A task written in place (visual) and the same task by the easy way: bitwise the same."""
    in_place = VisualPointsTask(world.interaction, gain=0.7)
    adapted = Evaluated(VisualPointsTask(world.interaction, gain=0.7))
    first, second = CompiledStack([[in_place]]), CompiledStack([[adapted]])
    for q in (at(2.0, 5.0, 0.1, 1.4, 0.2), at(2.5, 6.0, -0.2, 1.7, -0.1)):
        context = context_at(world, q)
        ((A1, b1),) = first.rows(context)
        ((A2, b2),) = second.rows(context_at(world, q))
        np.testing.assert_array_equal(A1, A2)
        np.testing.assert_array_equal(b1, b2)
        value = in_place.evaluate(context_at(world, q))  # the task alone, fresh arrays
        np.testing.assert_array_equal(A1, value.J)
        np.testing.assert_array_equal(b1, 0.7 * value.e)


def test_rows_are_the_weighted_formula_and_written_in_place(world):
    """Weights and gains as ``||A qdot + b||^2`` states; every step writes the same buffers."""
    tasks = [VisualPointsTask(world.interaction, gain=0.5, weight=4.0),
             JointTask("q5", 0.2, gain=2.0, weight=0.25)]  # fmt: skip
    stack = CompiledStack([tasks])
    seen = None
    for q in (at(2.0, 5.0, 0.1, 1.4, 0.2), at(2.2, 5.5, 0.3, 1.2, -0.3)):
        ((A, b),) = stack.rows(context_at(world, q))
        A_ref, b_ref = rows_by_formula(tasks, context_at(world, q))
        np.testing.assert_allclose(A, A_ref, rtol=0, atol=1e-15)
        np.testing.assert_allclose(b, b_ref, rtol=0, atol=1e-15)
        if seen is not None:
            assert np.shares_memory(A, seen)  # the same buffer, written anew
        seen = A


def test_an_idle_task_between_active_ones_leaves_no_rows(world):
    """The rows of the tasks about an idle one: theirs alone, in order."""
    tasks = [JointTask("q1", 1.5), Idle(), VisualPointsTask(world.interaction)]
    q = at(2.0, 5.0, 0.1, 1.4, 0.2)
    ((A, b),) = CompiledStack([tasks]).rows(context_at(world, q))
    A_ref, b_ref = rows_by_formula(tasks, context_at(world, q))
    assert A.shape == (4, 4)
    np.testing.assert_array_equal(A, A_ref)
    np.testing.assert_array_equal(b, b_ref)


def test_a_task_that_changes_its_size_is_refused_by_name(world):
    task = Resized()
    stack = CompiledStack([[task]])
    stack.rows(context_at(world, at(2.0, 5.0, 0.1, 1.4, 0.2)))
    task.rows_now = 3
    with pytest.raises(ControlError, match=r"task 'task': 3 rows .* compiled for 2"):
        stack.rows(context_at(world, at(2.0, 5.0, 0.1, 1.4, 0.2)))


def test_task_rows_new_are_fresh_views():
    rows = TaskRows.new(3, 4)
    assert rows.J.shape == (3, 4)
    assert rows.e.shape == (3,)
    assert not np.shares_memory(rows.J, TaskRows.new(3, 4).J)


# The cascade's compiled loops against the Python they replaced, written out here.


def python_crossing(x, lb, ub, G, h):
    values = x.tolist()
    if not math.isfinite(sum(values)):
        return math.inf
    sub = operator.sub
    excess = max(0.0, max(map(sub, lb.tolist(), values)), max(map(sub, values, ub.tolist())))
    if not len(h):
        return excess
    at_x = [sum(map(operator.mul, row, values)) for row in G.tolist()]
    return max(excess, max(map(sub, at_x, h.tolist())))


def python_admits(y, x, lb, ub, G, h):
    values, xs = y.tolist(), x.tolist()
    tolerance = 1e-12 * (1.0 + max(max(values), -min(values)))
    below = max(min(lo - xi, 0.0) - yi for lo, xi, yi in zip(lb.tolist(), xs, values, strict=True))
    above = max(yi - max(up - xi, 0.0) for up, xi, yi in zip(ub.tolist(), xs, values, strict=True))
    if below > tolerance or above > tolerance:
        return False
    if not len(h):
        return True
    rows = G.tolist()
    at_y = [sum(map(operator.mul, row, values)) for row in rows]
    at_x = [sum(map(operator.mul, row, xs)) for row in rows]
    return (
        max(gy - max(hi - gx, 0.0) for gy, gx, hi in zip(at_y, at_x, h.tolist(), strict=True))
        <= tolerance
    )


def test_compiled_loops_are_the_python_they_replaced():
    """Random small problems, some at their bounds, some with NaN and infinite bounds: every
    value bitwise what the Python statements give."""
    rng = np.random.default_rng(11)
    none = np.zeros((0, 0))
    for trial in range(3000):
        n, m = int(rng.integers(1, 6)), int(rng.integers(0, 5))
        x = rng.normal(size=n)
        y = rng.normal(size=n) * 10.0 ** rng.integers(-3, 3)
        lb, ub = x - rng.uniform(0, 2, n), x + rng.uniform(0, 2, n)
        if trial % 5 == 0:
            lb[rng.integers(n)] = -math.inf
        if trial % 7 == 0:
            y[rng.integers(n)] = math.nan
        if trial % 11 == 0:
            y = np.clip(y, lb - x, ub - x)  # at a bound
        G, h = rng.normal(size=(m, n)), rng.normal(size=m)
        got = _kernels.crossing(y, lb, ub, G, h, np.zeros(0))
        want = python_crossing(y, lb, ub, G, h)
        assert got == want or (math.isnan(got) and math.isnan(want))
        if np.all(np.isfinite(y)):
            assert _kernels.admits(y, x, lb, ub, G, h, none) == python_admits(y, x, lb, ub, G, h)


def python_one_direction(A, b, n, x, lb, ub, G, h, reduced, tolerance):
    """``p, q`` along ``n`` and the interval the bounds and rows leave, as written before."""
    p = q = 0.0
    for row, b_i in zip(A.tolist(), b.tolist(), strict=True):
        a = sum(map(operator.mul, row, n.tolist()))
        ax = sum(map(operator.mul, row, x.tolist()))
        norm = sum(v * v for v in row)
        if not reduced or a * a > tolerance * max(1.0, norm):
            p += a * a
            q += a * (ax + b_i)
    low, high = -math.inf, math.inf
    for n_i, x_i, lo, up in zip(n.tolist(), x.tolist(), lb.tolist(), ub.tolist(), strict=True):
        if n_i * n_i > tolerance:
            room_up, room_lo = max(up - x_i, 0.0), max(x_i - lo, 0.0)
            if n_i > 0.0:
                high, low = min(high, room_up / n_i), max(low, room_lo / -n_i)
            else:
                low, high = max(low, room_up / n_i), min(high, room_lo / -n_i)
    for row, h_i in zip(G.tolist(), h.tolist(), strict=True):
        g = sum(map(operator.mul, row, n.tolist()))
        gx = sum(map(operator.mul, row, x.tolist()))
        norm = sum(v * v for v in row)
        if not reduced or g * g > tolerance * max(1.0, norm):
            room = max(h_i - gx, 0.0)
            if g > 0.0:
                high = min(high, room / g)
            elif g < 0.0:
                low = max(low, room / g)
    return p, q, low, high


def test_the_one_direction_loop_is_the_python_it_replaced():
    rng = np.random.default_rng(12)
    none = np.zeros((0, 0))
    for trial in range(2000):
        n, k, m = int(rng.integers(1, 6)), int(rng.integers(1, 3)), int(rng.integers(0, 5))
        direction = rng.normal(size=n)
        direction[rng.random(n) < 0.2] = 0.0  # inputs the direction does not move
        x = rng.normal(size=n)
        lb, ub = x - rng.uniform(0, 2, n), x + rng.uniform(0, 2, n)
        A, b = rng.normal(size=(k, n)), rng.normal(size=k)
        G, h = rng.normal(size=(m, n)), rng.normal(size=m)
        if trial % 3 == 0:
            G[:, :] *= 1e-12  # rows in the span of the levels above: round-off
        reduced = bool(trial % 2)
        got = _kernels.one_direction(A, b, direction, x, lb, ub, G, h, reduced, 1e-20, none, none)
        want = python_one_direction(A, b, direction, x, lb, ub, G, h, reduced, 1e-20)
        assert got == want


def test_a_stacks_diagnostics_are_one_list_in_the_logged_order():
    """``hqp``'s command: its diagnostics in the order of ``logged`` (the log's columns), each
    what it names: the tasks' ``||e||``, the levels' residuals at the command, the active set."""
    built = scenario("hqp_three_obstacles")
    controller = built.controller
    q = built.q0
    measurements = built.sensors.measure(q, 0.0, "O0", True)
    command = controller.step(measurements)
    diagnostics = command.diagnostics
    assert isinstance(diagnostics, Diagnostics)
    assert tuple(diagnostics) == controller.logged
    assert len(diagnostics.row) == len(controller.logged)
    context = ControlContext(built.robot, measurements)
    for label, task in zip(controller.labels, controller.tasks, strict=True):
        e = task.evaluate(context).e
        assert diagnostics[f"e_{label}"] == pytest.approx(float(np.linalg.norm(e)), rel=1e-14)
    result = controller.qp.solve(context)
    for k, level in enumerate(result.levels):
        assert diagnostics[f"r_level{k + 1}"] == level.task_residual
    for name, value in result.active().items():
        assert diagnostics[f"active_{name}"] == value
    assert diagnostics.get("no such column", -1.0) == -1.0


def test_the_visual_and_the_centring_tasks_share_one_interaction_matrix(world, monkeypatch):
    """``L_red(s, Z)`` of the current features, once a step for every task on that target."""
    import servoqp.sensors.visual as visual

    calls = []
    original = visual.reduced_interaction_matrix

    def counted(s, depths):
        calls.append(1)
        return original(s, depths)

    monkeypatch.setattr(visual, "reduced_interaction_matrix", counted)
    tasks = [VisualPointsTask(world.interaction), PanCentringTask(world.interaction)]
    context = context_at(world, at(2.0, 5.0, 0.1, 1.4, 0.2))
    values = [context.value_of(task) for task in tasks]
    assert len(calls) == 1
    alone = PanCentringTask(world.interaction).evaluate(
        context_at(world, at(2.0, 5.0, 0.1, 1.4, 0.2))
    )
    np.testing.assert_array_equal(values[1].J, alone.J)


def test_a_reduced_levels_feasibility_test_never_admits_what_the_problem_refuses():
    """In a reduced space, ``_Stage.admits`` against the problem ``_Stage.level`` writes: every
    point it admits the problem's own test admits; it leaves only points at the edge."""
    from servoqp.qp.hierarchy import StackedHierarchy, _Stage
    from servoqp.terms import Inequality

    rng = np.random.default_rng(13)
    admitted = agreed = 0
    for trial in range(1500):
        n, m = int(rng.integers(3, 8)), int(rng.integers(0, 6))
        G, h = rng.normal(size=(m, n)), rng.uniform(-0.2, 1.0, m)
        x = rng.normal(size=n) * 0.1
        lb, ub = x - rng.uniform(0.0, 1.0, n), x + rng.uniform(0.0, 1.0, n)
        if trial % 4 == 0:
            lb[0], ub[0] = -math.inf, math.inf
        stacked = StackedHierarchy(lb, ub, Inequality(G, h), [])
        stage = _Stage(stacked)
        Q = np.linalg.qr(rng.normal(size=(n, n)))[0]
        r = int(rng.integers(2, n))
        basis = Q[:, :r].copy()
        if trial % 3 == 0 and m:
            stage.held_G[0] = 3.0 * Q[:, r]  # a row in the span of the levels above
        if trial % 5 == 0:
            basis[0] = 0.0  # an input the basis does not move
        stage.N = basis
        z = rng.normal(size=basis.shape[1]) * 10.0 ** rng.integers(-4, 1)
        AN, residual = np.ones((1, basis.shape[1])), np.zeros(1)
        problem = stage.level(x, AN, residual, np.zeros((0, basis.shape[1])), np.zeros(0))
        fast, exact = stage.admits(x, z), problem.meets(z)
        assert exact or not fast
        admitted += fast
        agreed += fast == exact
    assert admitted > 300
    assert agreed > 1490


def test_a_results_residuals_stay_true_after_the_next_step():
    """The rows are the stack's buffers, rewritten each step; a result measured its residuals
    when it was made, so that it still tells its own step's after another's."""
    built = scenario("hqp_three_obstacles")
    qp = built.controller.qp
    first = ControlContext(built.robot, built.sensors.measure(built.q0, 0.0, "O0", True))
    stacked = qp.stack(first)
    rows = [(level.A.copy(), level.b.copy()) for level in stacked.levels]
    result = qp.solve_stacked(stacked)
    want = [float(np.linalg.norm(A @ result.qdot + b)) if len(b) else 0.0 for A, b in rows]
    moved = built.robot.integrate(built.q0, np.array([0.3, 0.2, 0.1, -0.1]), 1.0)
    qp.solve(ControlContext(built.robot, built.sensors.measure(moved, 1.0, "O0", True)))
    assert not np.array_equal(stacked.levels[0].A, rows[0][0])  # the buffer was rewritten
    got = [level.task_residual for level in result.levels]
    np.testing.assert_allclose(got, want, rtol=1e-14, atol=1e-15)


@pytest.fixture(scope="module")
def panda():
    from servoqp.robot import RobotModel

    return RobotModel.from_example_robot_data(
        "panda", locked_joints={"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    )


@pytest.mark.parametrize("axes", ["all", ["x", "y", "z"], ["rz", "x"]])
def test_a_frame_task_in_place_is_its_value_bitwise(panda, axes):
    """FrameTask writes its rows into its place; they are the value it returns alone."""
    from servoqp.tasks import FrameTask

    q0 = panda.reference_configuration("default")
    goal = panda.frame_placement(q0 + 0.3, "panda_hand_tcp")
    task = FrameTask("panda_hand_tcp", goal, axes=axes, gain=2.0)
    stack = CompiledStack([[task]])
    for step in range(3):
        q = q0 + 0.1 * step
        ((A, b),) = stack.rows(ControlContext.at(panda, q))
        value = task.evaluate(ControlContext.at(panda, q))
        np.testing.assert_array_equal(A, value.J)
        np.testing.assert_array_equal(b, 2.0 * value.e)
        assert A.shape == (task.row_count(panda.nu), panda.nu)


def test_a_constant_jacobian_is_written_once_and_kept(panda, monkeypatch):
    """The posture's J (read-only, its own data) is scaled into A once; A stays right after."""
    from servoqp.tasks import PostureTask

    q0 = panda.reference_configuration("default")
    task = PostureTask(q0, gain=3.0, weight=0.01)
    stack = CompiledStack([[task]])
    written = []
    multiply = np.multiply

    def counting(x, y, out=None):
        if out is not None and out.ndim == 2:
            written.append(out.shape)
        return multiply(x, y, out=out)

    ((A, _),) = stack.rows(ControlContext.at(panda, q0))
    monkeypatch.setattr(np, "multiply", counting)
    for step in range(1, 4):
        q = q0 + 0.05 * step
        ((A, b),) = stack.rows(ControlContext.at(panda, q))
        A_ref, b_ref = rows_by_formula([task], ControlContext.at(panda, q))
        np.testing.assert_array_equal(A, A_ref)
        np.testing.assert_array_equal(b, b_ref)
    assert written == []  # never scaled again


def test_a_jacobian_that_can_change_is_written_every_step(world):
    """A task whose J is a writeable array (the same object each step) is copied every step."""

    class Mutable(Task):
        def __init__(self) -> None:
            super().__init__(weight=4.0)
            self.J = np.ones((1, 4))

        def evaluate(self, context):
            return TaskValue(np.ones(1), self.J)

    task = Mutable()
    stack = CompiledStack([[task]])
    q = at(2.0, 5.0, 0.1, 1.4, 0.2)
    stack.rows(context_at(world, q))
    task.J[0, 2] = 7.0  # written where it lies: the next step reads it anew
    ((A, _),) = stack.rows(context_at(world, q))
    np.testing.assert_array_equal(A, 2.0 * task.J)


def python_first_level(A, b, x, lb, ub, G, h, damping):
    """A first level of task rows by the statements it replaced: ``x + y`` and ``N``, or None."""
    svd = SingularValues(A)
    y = svd.least_norm(A @ x + b, damping)
    held = np.zeros((0, 0)) if G.size < _kernels.SMALL else np.array((G @ y, G @ x))
    if not _kernels.admits(y, x, lb, ub, G, h, held):
        return None
    return x + y, svd.null_space(), svd.rank


@pytest.mark.parametrize("seed", range(4))
def test_the_first_level_in_one_call_is_the_python_it_replaced(seed):
    """Random first levels (1-16 rows over 2-30 inputs, rank-deficient ones, bounds and hard
    rows that cut the least-norm point or not, damped or not): the kernel admits exactly the
    points the Python statements admit, and its command and null space are theirs to the bit
    (the null space in the same memory layout, for the products of the levels below)."""
    rng = np.random.default_rng(seed)
    admitted = 0
    for _ in range(1000):
        n = int(rng.integers(2, 31))
        k = int(rng.integers(1, min(n, SVD_IN_KERNEL) + 1))
        A, b = rng.normal(size=(k, n)), rng.normal(size=k)
        if rng.random() < 0.25:
            A[-1] = A[0]  # rank-deficient
        x = 0.01 * rng.normal(size=n)
        m = int(rng.integers(0, 12))  # 12 x 30 rows: products summed here and by numpy
        G, h = rng.normal(size=(m, n)), rng.uniform(0.0, 3.0, m)
        lb, ub = np.full(n, -3.0), np.full(n, 3.0)
        damping = 0.0 if rng.random() < 0.7 else 1e-6
        x_out, vt = np.empty(n), np.empty((n, n), order="F")
        rank = _kernels.first_level(A, b, x, lb, ub, G, h, damping, RANK_TOLERANCE, x_out, vt)
        want = python_first_level(A, b, x, lb, ub, G, h, damping)
        assert (rank >= 0) == (want is not None)
        if want is None:
            continue
        admitted += 1
        moved, null_space, want_rank = want
        assert rank == want_rank
        assert np.array_equal(x_out, moved)
        assert np.array_equal(vt[rank:].T, null_space)
        assert vt[rank:].T.strides == null_space.strides
    assert 200 < admitted < 1000  # both outcomes met


def test_a_first_level_with_nan_is_left_to_the_cascade():
    n = 4
    A, b, x = np.ones((3, n)), np.ones(3), np.zeros(n)
    A[1, 2] = math.nan
    lb, ub, G, h = np.full(n, -1.0), np.full(n, 1.0), np.zeros((0, n)), np.zeros(0)
    x_out, vt = np.full(n, 7.0), np.empty((n, n), order="F")
    assert _kernels.first_level(A, b, x, lb, ub, G, h, 0.0, RANK_TOLERANCE, x_out, vt) == -1
    assert np.all(x_out == 7.0)  # nothing written


@pytest.mark.parametrize("seed", range(3))
def test_a_cascade_with_its_first_level_in_one_call_is_the_cascade_without(seed, monkeypatch):
    """Random hierarchies of every kind (``lexicographic.random_hierarchy``: soft rows, infinite
    bounds, rank-deficient levels): every command and status bitwise what the cascade gives
    with the compiled first level switched off."""
    rng = np.random.default_rng(100 + seed)
    problems = [
        random_hierarchy(rng, int(rng.integers(2, 12)), int(rng.integers(1, 4)), decades=0.5)
        for _ in range(150)
    ]
    # levels of task rows only, as a controller's (the generator mixes in soft rows)
    for index, problem in enumerate(problems[::2]):
        levels = [level._replace(soft=Inequality(level.soft.G[:0], level.soft.h[:0]))
                  for level in problem.levels]  # fmt: skip
        problem = problem._replace(levels=[lv for lv in levels if len(lv.b)] or levels)
        if index % 2:  # and bounds far enough not to cut the first level's point
            problem = problem._replace(lb=problem.lb - 100.0, ub=problem.ub + 100.0)
        problems[2 * index] = problem
    kernel, solved = _kernels.first_level, []

    def counted(*arguments):
        solved.append(kernel(*arguments) >= 0)
        return kernel(*arguments)

    monkeypatch.setattr(_kernels, "first_level", counted)
    cascade = HierarchicalQP([])
    with_kernel = [cascade.solve_stacked(problem) for problem in problems]
    assert sum(solved) >= 20  # levels the kernel solved (the others crossed a bound or row)
    monkeypatch.setattr(hierarchy, "SVD_IN_KERNEL", 0)
    without = [cascade.solve_stacked(problem) for problem in problems]
    for ours, theirs in zip(with_kernel, without, strict=True):
        assert ours.status == theirs.status
        assert np.array_equal(ours.qdot, theirs.qdot)


def test_a_levels_residual_is_numpys_to_the_bit():
    """``||A x + b||`` as the result measured it before (``sqrt(v @ v)``, ``v = A @ x + b``)."""
    rng = np.random.default_rng(13)
    for _ in range(3000):
        k, n = int(rng.integers(1, 40)), int(rng.integers(1, 40))
        A, b, x = rng.normal(size=(k, n)), rng.normal(size=k), rng.normal(size=n)
        v = A @ x + b
        assert _kernels.residual_norm(A, b, x) == math.sqrt(float(v @ v))
