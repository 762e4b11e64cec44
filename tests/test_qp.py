"""The weighted QP: its build against the formula, its KKT conditions on every required backend,
law (15) through it, and its failure path."""

from __future__ import annotations

import math

import numpy as np
import pytest
import qpsolvers

from servoqp.config.loader import load_scenario
from servoqp.config.schema import Paper15QPConfig, Paper16QPConfig
from servoqp.controllers.qp_paper import paper15_qp
from servoqp.exceptions import ConfigError
from servoqp.qp import Bounds, WeightedQP, check_solver
from servoqp.qp.backends import for_backend, solve_problem
from servoqp.runs.runner import run_scenario
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext, DistanceTask, JointTask, VisualPointsTask
from test_dependencies import REQUIRED_SOLVERS

from conftest import at
from paper_runs import paper_run, scenario

SOLVERS = sorted(REQUIRED_SOLVERS | {"quadprog", "clarabel"})


def solver_or_skip(name):
    if name not in qpsolvers.available_solvers:
        pytest.skip(f"QP backend {name} is not installed")
    return name


@pytest.fixture(scope="module")
def world():
    return scenario("paper_method2")


def context_at(world, q):
    return ControlContext(world.robot, world.sensors.measure(q, 0.0, "O0"))


def near_obstacle(rng):
    """A configuration near the obstacle of paper_method2 (x and y at indices 0 and 1)."""
    return at(3.0 + rng.uniform(-0.3, 0.3), 7.05 + rng.uniform(-0.05, 0.1), rng.uniform(-0.3, 0.3),
              math.pi / 2 + rng.uniform(-0.4, 0.4), rng.uniform(-0.3, 0.3))  # fmt: skip


def test_build_is_the_sum_of_the_weighted_task_costs(world):
    visual = VisualPointsTask(world.interaction, gain=0.3, weight=2.0)
    joint = JointTask("q5", 0.2, gain=1.5, weight=0.5)
    distance = DistanceTask(0.6, gain=0.8, weight=3.0)
    qp = WeightedQP([visual, joint, distance], damping=1e-3)
    context = context_at(world, near_obstacle(np.random.default_rng(70)))
    problem = qp.build(context)
    H = 1e-3 * np.eye(4)
    c = np.zeros(4)
    for task in (visual, joint, distance):
        value = task.evaluate(context)
        H += task.weight * value.J.T @ value.J
        c += task.weight * value.J.T @ (task.gain * value.e)
    np.testing.assert_allclose(problem.P, H, atol=1e-14)
    np.testing.assert_allclose(problem.q, c, atol=1e-14)
    assert problem.G is None
    assert problem.A is None


@pytest.mark.parametrize("solver", SOLVERS)
def test_kkt_conditions_with_bounds(world, solver):
    """Stationarity with the bound multipliers, complementarity, feasibility."""
    solver_or_skip(solver)
    rng = np.random.default_rng(71)
    tasks = [VisualPointsTask(world.interaction, gain=2.0), JointTask("q5", 0.3, gain=1.0)]
    bounds = Bounds(np.array([-0.05, -0.2, -0.3, -0.1]), np.array([0.05, 0.2, 0.3, 0.1]))
    qp = WeightedQP(tasks, bounds=bounds, damping=1e-6, solver=solver)
    active_seen = 0
    for _ in range(20):
        context = context_at(world, near_obstacle(rng))
        result = qp.solve(context)
        assert result.ok
        x = result.qdot
        gradient = result.problem.P @ x + result.problem.q
        tol = 1e-6
        assert np.all(x >= bounds.lb - tol)
        assert np.all(x <= bounds.ub + tol)
        free = (x > bounds.lb + tol) & (x < bounds.ub - tol)
        np.testing.assert_allclose(gradient[free], 0.0, atol=1e-6)
        at_lower = x <= bounds.lb + tol
        at_upper = x >= bounds.ub - tol
        assert np.all(gradient[at_lower] >= -1e-6)  # pushing below the lower bound
        assert np.all(gradient[at_upper] <= 1e-6)
        active_seen += int(np.sum(at_lower | at_upper))
    assert active_seen > 0


def test_a_reset_qp_starts_cold_as_its_first_run_did(world):
    """A warm-started backend starts each step from the last solution; a reset forgets it."""
    solver = solver_or_skip("proxqp")
    tasks = [VisualPointsTask(world.interaction, gain=2.0), JointTask("q5", 0.3, gain=1.0)]
    bounds = Bounds(np.array([-0.05, -0.2, -0.3, -0.1]), np.array([0.05, 0.2, 0.3, 0.1]))
    qp = WeightedQP(tasks, bounds=bounds, damping=1e-6, solver=solver, refine=False)
    assert qp.warm_start
    states = [near_obstacle(np.random.default_rng(72 + i)) for i in range(4)]

    def run():
        return [qp.solve(context_at(world, q)).qdot.copy() for q in states]

    first = run()
    assert not np.array_equal(np.array(run()), np.array(first))  # started where it ended
    qp.reset()
    np.testing.assert_array_equal(np.array(run()), np.array(first))


def test_law_15_through_the_qp_equals_the_closed_form_on_1000_states(world):
    same = Paper15QPConfig(**world.controller.params.model_dump(exclude={"law"}))
    qp_controller = paper15_qp(world.shape, world.interaction, same)
    rng = np.random.default_rng(72)
    worst = 0.0
    blends = 0
    for _ in range(1000):
        q = near_obstacle(rng)
        q[0] = rng.uniform(0.7, 6.0)
        m = world.sensors.measure(q, 0.0, "O0")
        closed = world.controller.step(m)
        command = qp_controller.step(m)
        worst = max(worst, float(np.max(np.abs(command.qdot - closed.qdot))))
        assert command.diagnostics["mu"] == pytest.approx(closed.diagnostics["mu"], abs=1e-15)
        det_JT = command.diagnostics["det_JT"]
        assert det_JT == pytest.approx(closed.diagnostics["det_JT"], rel=1e-9)
        blends += 0.0 < closed.diagnostics["mu"] < 1.0
    assert worst < 1e-9
    assert blends > 30  # the J_mu term of (15) is exercised


def test_a_whole_run_of_paper15_qp_follows_law_15():
    path = (
        load_scenario.__globals__["Path"](__file__).resolve().parent.parent
        / "configs"
        / "paper_method2.yaml"
    )
    config = load_scenario(path)
    controller = config.controller.model_dump(by_alias=True)
    controller["law"] = "paper15-qp"
    data = config.model_dump(by_alias=True)
    data["simulation"]["duration"] = 60.0  # the whole avoidance (20 s to 41 s) and beyond
    config = config.model_validate({**data, "controller": controller})
    qp_run = run_scenario(build_scenario(config, path.parent, path)).result.log
    closed = paper_run("paper_method2")[1].result.log
    steps = len(qp_run)
    columns = [qp_run.data[:, i] for i in range(1, 6)]
    reference = [closed.data[:steps, i] for i in range(1, 6)]
    for mine, theirs in zip(columns, reference, strict=True):
        np.testing.assert_allclose(mine, theirs, atol=1e-6)
    assert np.nanmax(qp_run["mu"]) > 0.95


def test_a_failed_solve_returns_zeros_and_the_problem(world):
    bounds = Bounds(np.array([0.1, -1, -1, -1]), np.array([-0.1, 1, 1, 1]))  # lb > ub
    qp = WeightedQP([JointTask("q5", 0.3)], bounds=bounds, damping=1e-6)
    result = qp.solve(context_at(world, world.q0))
    assert result.status == "failed"
    assert result.message
    np.testing.assert_array_equal(result.qdot, np.zeros(4))
    assert result.problem is not None


def test_unknown_solver():
    with pytest.raises(
        ConfigError, match=r"QP solver 'dapq' is not available\. Did you mean 'daqp'\?"
    ):
        check_solver("dapq")


def test_variant_16_through_two_hierarchies_equals_the_closed_form_on_1000_states():
    from servoqp.controllers.qp_law16 import paper16_qp

    world = scenario("paper_law16")
    same = Paper16QPConfig(**world.controller.params.model_dump(exclude={"law"}))
    qp_controller = paper16_qp(world.shape, world.interaction, same)
    rng = np.random.default_rng(73)
    worst = 0.0
    blends = 0
    for _ in range(1000):
        q = near_obstacle(rng)
        q[1] += rng.uniform(0.0, 0.2)
        m = world.sensors.measure(q, 0.0, "O0")
        closed = world.controller.step(m)
        worst = max(worst, float(np.max(np.abs(qp_controller.step(m).qdot - closed.qdot))))
        blends += 0.0 < closed.diagnostics["mu"] < 1.0
    assert worst < 1e-9
    assert blends > 100


@pytest.mark.parametrize("law", ["paper16-qp", "hqp"])
def test_qp_modes_run_from_yaml(law):
    import yaml

    path = (
        load_scenario.__globals__["Path"](__file__).resolve().parent.parent
        / "configs"
        / "paper_method2.yaml"
    )
    data = yaml.safe_load(path.read_text())
    data["controller"] = {"law": law}
    data["simulation"]["duration"] = 3.0
    from servoqp.config.loader import scenario_from_mapping

    built = build_scenario(scenario_from_mapping(data), path.parent, path)
    output = run_scenario(built)
    assert output.result.status == "completed"
    assert output.summary["parameters"]["law"] == law


def test_a_backend_prints_nothing_to_the_console(capfd):
    """OSQP prints "Polishing not needed" from C after a solve with no active row, verbose off.

    Unconstrained at its optimum (the bound far away), the problem makes it print that line.
    """
    problem = qpsolvers.Problem(
        np.eye(2), np.ones(2), np.array([[1.0, 0.0]]), np.array([5.0]), lb=None, ub=None
    )
    solution = solve_problem(for_backend(problem, "osqp"), "osqp")
    printed = capfd.readouterr()
    assert solution.x is not None
    np.testing.assert_allclose(solution.x, -1.0, atol=1e-8)
    assert printed.out == ""
    assert printed.err == ""
