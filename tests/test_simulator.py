"""The simulator: integration, saturation, log, stops; with the sensors in the loop."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.config.schema import SimulationConfig
from servoqp.controllers.base import Command
from servoqp.sim.simulator import Bounds, Simulator

from paper_runs import scenario


class Constant:
    """A controller that sends a fixed command (or a bad one)."""

    name = "constant"
    distance_reference = "O0"

    def __init__(self, qdot):
        self.qdot = np.asarray(qdot, dtype=float)

    def reset(self):
        pass

    def step(self, measurements):
        return Command(qdot=self.qdot, phase="visual")


def simulator_with(controller, duration=2.0, **bounds):
    built = scenario(
        "paper_method2",
        bounds=dict(bounds),
        simulation=SimulationConfig(dt=0.01, duration=duration),
    )
    return built, Simulator(
        built.robot, built.sensors, controller, built.params, built.interaction
    )


def test_constant_inputs_follow_the_exact_arc():
    built, sim = simulator_with(Constant([0.3, 0.2, 0.1, -0.05]))
    result = sim.run(built.q0)
    log = result.log
    assert len(log) == 200
    q0 = built.q0
    t = log["t"][-1] + 0.01
    radius = 0.3 / 0.2
    theta0 = math.atan2(q0[3], q0[2])
    expected_x = q0[0] + radius * (math.sin(theta0 + 0.2 * t) - math.sin(theta0))
    # The log row of step k holds the state at the start of the step; integrate the last one.
    final = built.robot.integrate(log.data[-1, 1:7], [0.3, 0.2, 0.1, -0.05], 0.01)
    assert final[0] == pytest.approx(expected_x, abs=1e-9)
    assert final[4] == pytest.approx(q0[4] + 0.1 * t, abs=1e-9)
    assert log["theta"][-1] == pytest.approx(theta0 + 0.2 * (t - 0.01), abs=1e-9)


def test_clip_saturates_each_actuator():
    built, sim = simulator_with(Constant([2.0, -3.0, 0.5, 0.1]), v=0.9, omega=1.0)
    log = sim.run(built.q0).log
    assert np.all(log["v"] == 0.9)
    assert np.all(log["omega"] == -1.0)
    assert np.all(log["q1dot"] == 0.5)
    assert np.all(log["v_cmd"] == 2.0)
    assert np.all(log["saturated"] == 1.0)


def test_scale_keeps_the_direction():
    bounds = Bounds(np.array([0.9, 1.0, math.inf, math.inf]))
    scaled = bounds.saturate(np.array([1.8, -0.5, 0.2, 0.0]), "scale")
    np.testing.assert_allclose(scaled, [0.9, -0.25, 0.1, 0.0])


def test_a_non_finite_command_stops_the_robot():
    built, sim = simulator_with(Constant([0.1, math.nan, 0.0, 0.0]))
    result = sim.run(built.q0)
    assert result.status == "control_error"
    assert "non-finite command" in result.message
    assert len(result.log) == 1
    assert np.all(result.log.block(("v", "omega", "q1dot", "q5dot"))[0] == 0.0)


def test_a_command_of_the_wrong_size_stops_the_robot_and_says_the_inputs():
    built, sim = simulator_with(Constant([0.1, 0.0, 0.0]))
    result = sim.run(built.q0)
    assert result.status == "control_error"
    assert "a command of 3 inputs; the robot has 4 (v, omega, q1dot, q5dot)" in result.message
    assert len(result.log) == 1


def test_a_collision_ends_the_run():
    built, sim = simulator_with(Constant([0.5, 0.0, 0.0, 0.0]), duration=30.0)
    # Straight ahead at y = 7: the base's right side (y = 6.71) meets the obstacle (up to y = 6.75).
    result = sim.run(built.q0)
    assert result.status == "collided"
    assert result.log["clearance"][-1] <= 0.0
    assert result.log["t"][-1] < 29.0


def test_log_columns_and_non_applicable_values():
    built, sim = simulator_with(Constant([0.1, 0.0, 0.0, 0.0]))
    log = sim.run(built.q0).log
    assert log.data.shape[1] == len(sim.columns)
    assert sim.columns[:8] == ("t", "x", "y", "cos_theta", "sin_theta", "q1", "q5", "theta")
    np.testing.assert_allclose(np.cos(log["theta"]), log["cos_theta"], atol=1e-15)
    np.testing.assert_allclose(np.sin(log["theta"]), log["sin_theta"], atol=1e-15)
    assert "det_JT" not in log  # a law's own terms are that law's: this controller has none
    assert np.all(np.isfinite(log["d"]))  # the obstacle is within range
    np.testing.assert_allclose(log["d"], log["d_true_O0"], atol=1e-9)  # scan-based = truth
