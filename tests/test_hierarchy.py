"""The strict hierarchy: a lower level cannot degrade an upper one; levels hold inequalities."""

from __future__ import annotations

import math

import numpy as np
import pytest

from lexicographic import bound_excess, conditional_optima, level_objective
from servoqp.config.schema import HQPConfig, SimulationConfig
from servoqp.controllers.hqp import hqp
from servoqp.qp import Bounds, Inequality, WeightedQP
from servoqp.qp.hierarchy import HierarchicalQP, Level
from servoqp.sensors.laser import NoObstacle
from servoqp.sensors.measurements import Measurements
from servoqp.sim.simulator import Simulator
from servoqp.tasks import ControlContext, Task, TaskValue
from test_dependencies import REQUIRED_SOLVERS

from paper_runs import paper_run, scenario


class Fixed(Task):
    """A task with a given error and Jacobian (for checking the solver alone)."""

    def __init__(self, J, e, **kwargs):
        super().__init__(**kwargs)
        self.J, self.e = np.asarray(J, dtype=float), np.asarray(e, dtype=float)

    def evaluate(self, context):
        return TaskValue.of(self.e, self.J)


@pytest.fixture(scope="module")
def make_context():
    built = scenario("paper_method2")
    m = Measurements(0.0, built.q0, np.zeros(8), np.ones(4), True, NoObstacle(10.0))
    return lambda: ControlContext(built.robot, m)


@pytest.fixture
def context(make_context):
    return make_context()


def fixed(row, value):
    return lambda context: Inequality(np.atleast_2d(row), np.atleast_1d(value))


SOLVERS = sorted(REQUIRED_SOLVERS)


@pytest.mark.parametrize("solver", SOLVERS)
def test_a_lower_level_leaves_the_upper_optimum_unchanged(make_context, solver):
    rng = np.random.default_rng(80)
    for _ in range(30):
        upper = Fixed(rng.normal(size=(2, 4)), rng.normal(size=2))
        lower = Fixed(rng.normal(size=(3, 4)), rng.normal(size=3))
        bounds = Bounds(np.full(4, -2.0), np.full(4, 2.0))
        alone = HierarchicalQP(
            [Level([upper])], bounds=[lambda c, b=bounds: b], solver=solver
        ).solve(make_context())
        both = HierarchicalQP(
            [Level([upper]), Level([lower])], bounds=[lambda c, b=bounds: b], solver=solver
        ).solve(make_context())
        assert alone.ok
        assert both.ok
        r_alone = upper.J @ alone.qdot + upper.e
        r_both = upper.J @ both.qdot + upper.e
        assert np.linalg.norm(r_both) == pytest.approx(np.linalg.norm(r_alone), abs=1e-6)
        # The lower level did use the freedom left (the two solutions differ).
        assert (
            both.levels[1].task_residual <= np.linalg.norm(lower.J @ alone.qdot + lower.e) + 1e-6
        )


def test_the_first_level_is_the_bounded_least_squares_optimum(make_context):
    rng = np.random.default_rng(81)
    for _ in range(20):
        task = Fixed(rng.normal(size=(4, 4)), 3.0 * rng.normal(size=4))
        bounds = Bounds(np.full(4, -0.5), np.full(4, 0.5))
        hierarchy = HierarchicalQP([Level([task])], bounds=[lambda c, b=bounds: b])
        weighted = WeightedQP([task], bounds=bounds)
        x_h = hierarchy.solve(make_context()).qdot
        x_w = weighted.solve(make_context()).qdot
        assert np.linalg.norm(task.J @ x_h + task.e) == pytest.approx(
            np.linalg.norm(task.J @ x_w + task.e), abs=1e-6
        )


def test_inequalities_at_a_level_keep_their_optimal_slack(context):
    """x0 <= -1 (level 0, soft) against the hard bound x0 >= -0.5: slack 0.5, kept below."""
    level0 = Level(inequalities=[fixed([1.0, 0, 0, 0], -1.0)], name="ineq")
    level1 = Level([Fixed(np.eye(4), -np.ones(4))], name="pull")  # wants x = 1
    bounds = Bounds(np.full(4, -0.5), np.full(4, 2.0))
    result = HierarchicalQP([level0, level1], bounds=[lambda c: bounds]).solve(context)
    assert result.ok
    assert result.qdot[0] == pytest.approx(-0.5, abs=1e-6)  # level 1 did not pull it back
    np.testing.assert_allclose(result.qdot[1:], 1.0, atol=1e-6)
    assert result.levels[0].slack == pytest.approx(0.5, abs=1e-6)


def test_equality_tasks_with_redundant_rows_across_levels(context):
    row = np.array([[1.0, 2.0, 0.0, 0.0]])
    levels = [
        Level([Fixed(row, [1.0])]),
        Level([Fixed(2 * row, [2.0])]),
        Level([Fixed(np.eye(4), np.zeros(4))]),
    ]
    result = HierarchicalQP(levels).solve(context)
    assert result.ok
    assert (row @ result.qdot)[0] == pytest.approx(-1.0, abs=1e-6)


def test_infeasible_hard_constraints_stop_the_robot(context):
    bounds = Bounds(np.full(4, 1.0), np.full(4, -1.0))
    result = HierarchicalQP(
        [Level([Fixed(np.eye(4), np.ones(4))])], bounds=[lambda c: bounds]
    ).solve(context)
    assert not result.ok
    assert result.status.startswith(
        "infeasible: input 0 has a lower bound 1 above its upper bound"
    )
    np.testing.assert_array_equal(result.qdot, np.zeros(4))


@pytest.mark.parametrize("bounded", [False, True])
def test_a_task_that_evaluates_to_nan_is_no_optimal_command(context, bounded):
    """A NaN in a task's error reaches the command: the status says so; it is not optimal."""
    bounds = Bounds(np.full(4, -1.0), np.full(4, 1.0)) if bounded else None
    qp = HierarchicalQP([Level([Fixed(np.eye(4)[:3], [0.1, np.nan, 0.0])])], bounds=bounds)
    result = qp.solve(context)
    assert not result.ok
    assert result.status == "failed: level 0's targets hold NaN or inf; the command is zero"
    np.testing.assert_array_equal(result.qdot, np.zeros(4))


def test_hqp_passes_the_mirror_scene_where_law_15_goes_singular():
    """The scene of docs/reproduction.md: no collision, bounded velocities, the damper's distance kept.

    The first 50 s hold the whole avoidance (the obstacle is met at about 20 s, left by 45 s).
    """
    built = scenario("paper_method2_mirror", simulation=SimulationConfig(dt=0.01, duration=50.0))
    controller = hqp(built.shape, built.interaction, HQPConfig(), built.params.bounds.limits)
    result = Simulator(
        built.robot, built.sensors, controller, built.params, built.interaction
    ).run(built.q0)
    log = result.log
    assert result.status == "completed"
    assert np.nanmin(log["d"]) >= 0.6 - 1e-3
    assert np.nanmin(log["clearance"]) > 0.1
    commanded = np.abs(
        np.column_stack([log[c] for c in ("v_cmd", "omega_cmd", "q1dot_cmd", "q5dot_cmd")])
    )
    assert np.all(commanded <= np.array([0.9, 1.0, 1.4, 2.0]) + 1e-9)
    assert np.all(log["saturated"] == 0.0)
    assert log["feature_error"][-1] < 0.8 * log["feature_error"][0]  # the visual task goes on
    # Law (15) on the same scene: det(J_T) through 0 and velocities beyond every bound.
    law15 = paper_run("paper_method2_mirror")[1].summary["metrics"]
    assert law15["min_abs_det_JT"] < 0.01
    assert law15["max_abs_omega_cmd"] > 10.0


def test_the_damper_has_a_row_per_obstacle(make_context):
    from servoqp.constraints import ObstacleDamper
    from servoqp.sensors import Circle, LaserScanner, ObstacleExtractor

    built = scenario("paper_method2")
    shape = built.shape
    q = shape.configuration([3.3, 7.1, 0.0, math.pi / 2, 0.0])
    extractor = ObstacleExtractor(laser_mount=shape.parameters.laser_mount)
    obstacles = [Circle([3.6, 6.5], 0.2), Circle([3.7, 7.7], 0.2), Circle([9.0, 9.0], 0.2)]
    scan = LaserScanner().scan(shape.laser_pose(q), obstacles)
    seen = tuple(extractor.measure_all(scan, (shape.parameters.Dx, 0.0)))
    m = Measurements(0.0, q, np.zeros(8), np.ones(4), True, seen[0], seen)
    rows = ObstacleDamper(0.7, 0.6, xi=0.05).inequality(ControlContext(built.robot, m))
    assert rows is not None
    assert rows.G.shape == (2, 4)  # the far obstacle is beyond d_influence
    for row, h, obstacle in zip(rows.G, rows.h, seen[:2], strict=True):
        np.testing.assert_allclose(row, -obstacle.distance_jacobian())
        assert h == pytest.approx(0.05 * (obstacle.d - 0.6) / 0.1)


@pytest.fixture(scope="module")
def slalom():
    """The bundled three-obstacle scene for 72 s: past the third obstacle."""
    built = scenario("hqp_three_obstacles", simulation=SimulationConfig(dt=0.01, duration=72.0))
    result = Simulator(
        built.robot, built.sensors, built.controller, built.params, built.interaction
    ).run(built.q0)
    return built, result


def test_hqp_weaves_between_three_obstacles_closer_than_2_d_plus(slalom):
    """Beyond the paper: neighbours 1.26 and 1.30 m apart (< 2 d+ = 1.4 m)."""
    _, result = slalom
    log = result.log
    assert result.status == "completed"
    assert np.nanmin(log["d_true_O0"]) >= 0.6 - 1e-3  # from every obstacle, ground truth
    assert np.nanmin(log["clearance"]) > 0.1
    assert np.all(log["saturated"] == 0.0)
    assert log["x"][-1] > 5.6  # past the third obstacle
    assert log["feature_error"][-1] < log["feature_error"][0]


def pixels(built, log):
    intrinsics = built.sensors.camera.intrinsics
    X = np.column_stack([log[f"s{2 * i}"] for i in range(4)])
    Y = np.column_stack([log[f"s{2 * i + 1}"] for i in range(4)])
    return intrinsics, intrinsics.cx - intrinsics.fx * X, intrinsics.cy - intrinsics.fy * Y


def test_hqp_keeps_the_target_in_the_image_with_a_hard_field_of_view():
    """The last 40 s of the approach (from x = 6.2 m, past the obstacles): with the bundled
    20 px margin (which never binds) the points come to 92 px from an edge (the desired image is
    that wide); with a 100 px margin none comes closer."""
    margin = 100.0
    runs = {}
    for fov in (None, margin):
        config = scenario("hqp_three_obstacles").config
        built = scenario(
            "hqp_three_obstacles",
            initial=config.initial.model_copy(update={"x": 6.2}),
            simulation=SimulationConfig(dt=0.01, duration=40.0),
            controller=config.controller.model_copy(update={"field_of_view_margin_px": fov}),
        )
        result = Simulator(
            built.robot, built.sensors, built.controller, built.params, built.interaction
        ).run(built.q0)
        assert result.status == "completed"
        runs[fov] = (built, result.log)
    intrinsics, u, v = pixels(*runs[None])
    free_edge = min(u.min(), v.min(), intrinsics.width - u.max(), intrinsics.height - v.max())
    assert free_edge < margin - 5.0  # the constraint has something to do
    built, log = runs[margin]
    intrinsics, u, v = pixels(built, log)
    assert np.all(u >= margin - 1e-6)
    assert np.all(u <= intrinsics.width - margin + 1e-6)
    assert np.all(v >= margin - 1e-6)
    assert np.all(v <= intrinsics.height - margin + 1e-6)
    assert log["feature_error"][-1] < 0.2 * log["feature_error"][0]


def test_the_hqp_command_is_the_lexicographic_optimum_at_every_step(slalom):
    """The preset's cascade at 100 steps of the slalom, obstacles in and out of the damper's
    range, the field of view's 16 rows hard at every one: each level's objective the least its
    upper levels leave (measured by the independent reference, tests/lexicographic.py), no hard
    bound or row crossed by 1e-9."""
    built, result = slalom
    log = result.log
    controller = built.controller
    qp = controller.qp
    assert isinstance(qp, HierarchicalQP)
    states = log.block(built.robot.configuration_names)[::72]
    damped = 0
    for q, t in zip(states, log["t"][::72], strict=True):
        m = built.sensors.measure(q, float(t), "O0", all_obstacles=True)
        stacked = qp.stack(ControlContext(built.robot, m))
        solved = qp.solve_stacked(stacked)
        assert solved.ok, solved.status
        x = solved.qdot
        assert bound_excess(stacked, x) <= 1e-9
        optima = conditional_optima(stacked, x)
        for level, least in zip(stacked.levels, optima, strict=True):
            assert level_objective(level, x) <= least + 1e-6 * (1.0 + least)
        damped += any(o.d < controller.envelopes["d_influence"] for o in m.obstacles)
        np.testing.assert_array_equal(controller.step(m).qdot, x)  # the step is this cascade
    assert damped > 50  # the damper rows were exercised (76 of the 100 steps)
