"""The field-of-view constraint: its rows are the true image velocities; it keeps the target in."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.config.schema import SimulationConfig
from servoqp.constraints import FieldOfView
from servoqp.controllers.base import Command
from servoqp.exceptions import ConfigError
from servoqp.qp import WeightedQP
from servoqp.sim.simulator import Simulator
from servoqp.tasks import ControlContext, JointTask

from conftest import moved
from paper_runs import scenario


@pytest.fixture(scope="module")
def world():
    return scenario("paper_method2", simulation=SimulationConfig(dt=0.01, duration=6.0))


def test_rows_are_the_image_velocities(world):
    fov = FieldOfView(world.sensors.camera.intrinsics, margin=20.0, gain=1.0)
    rng = np.random.default_rng(90)
    for _ in range(10):
        q = moved(
            world.q0,
            [rng.uniform(0, 2), rng.uniform(-0.2, 0.2), rng.uniform(-0.2, 0.2),
             rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)],
        )  # fmt: skip
        rows = fov.inequality(ControlContext(world.robot, world.sensors.measure(q, 0.0, "O0"))).G[
            :8
        ]
        for u in np.eye(4):
            plus = world.sensors.measure(world.robot.integrate(q, u, 1e-6), 0.0, "O0").s
            minus = world.sensors.measure(world.robot.integrate(q, u, -1e-6), 0.0, "O0").s
            np.testing.assert_allclose(rows @ u, (plus - minus) / 2e-6, atol=1e-6)


def test_a_camera_of_one_input_has_the_same_rows(world):
    """One input (numpy's matrix-vector product) and two (the compiled loop) give the same rows
    for the same column, and the same bounds; a depth per point is required."""
    from servoqp.exceptions import SensorConfigError

    fov = FieldOfView(world.sensors.camera.intrinsics, margin=20.0, gain=2.0)
    rng = np.random.default_rng(91)
    s, depths = rng.normal(size=8) * 0.3, rng.uniform(1.0, 5.0, 4)
    column = rng.normal(size=(3, 1))
    one = fov._rows(s, depths, column, reduced=True)
    two = fov._rows(s, depths, np.hstack((column, rng.normal(size=(3, 1)))), reduced=True)
    assert one.G.shape == (16, 1)
    assert two.G.shape == (16, 2)
    np.testing.assert_allclose(one.G[:, 0], two.G[:, 0], rtol=1e-15, atol=1e-15)
    np.testing.assert_array_equal(one.h, two.h)
    with pytest.raises(SensorConfigError, match="one value per point"):
        fov._rows(s, depths[:3], column, reduced=True)


class PanAway:
    """Turns the camera away from the target (q1 up by 1.2 rad), with or without the FOV rows."""

    name = "pan_away"
    distance_reference = "O0"

    def __init__(self, robot, fov):
        self.robot = robot
        task = JointTask("q1", math.pi / 2 + 1.2, gain=1.0)
        self.qp = WeightedQP([task], inequalities=[fov.inequality] if fov else [], damping=1e-6)

    def reset(self):
        pass

    def step(self, measurements):
        result = self.qp.solve(ControlContext(self.robot, measurements))
        return Command(qdot=result.qdot, phase="visual")


def run(world, fov):
    controller = PanAway(world.robot, fov)
    return (
        Simulator(world.robot, world.sensors, controller, world.params, world.interaction)
        .run(world.q0)
        .log
    )


def test_without_the_constraint_the_target_leaves_the_image(world):
    assert not np.all(run(world, None)["visible"] == 1.0)


def test_with_the_constraint_every_point_stays_inside_the_margin(world):
    intrinsics = world.sensors.camera.intrinsics
    log = run(world, FieldOfView(intrinsics, margin=20.0, gain=1.0))
    s = np.column_stack([log[f"s{i}"] for i in range(8)])
    assert np.all(log["visible"] == 1.0)
    for row in s:
        assert np.all(intrinsics.in_image(row, margin=20.0 - 1e-6))
    # The pan did turn away; the QP kept the target in view by turning the base the other way
    # (the redundancy of the robot), so that the camera's heading moved less than the image's
    # half-width.
    assert log["q1"][-1] - log["q1"][0] > 1.0
    heading = log["theta"] + log["q1"] - log["q5"]
    assert abs(heading[-1] - heading[0]) < 0.5 * intrinsics.horizontal_fov


def test_bad_parameters(world):
    with pytest.raises(ConfigError, match="margin must be in"):
        FieldOfView(world.sensors.camera.intrinsics, margin=400.0)
    with pytest.raises(ConfigError, match="gain must be > 0"):
        FieldOfView(world.sensors.camera.intrinsics, gain=0.0)
