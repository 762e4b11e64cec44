"""The joint limits' compiled bounds: the formula of ``JointPositionLimits``, bitwise."""

from __future__ import annotations

import math

import numpy as np
import pytest

from servoqp.constraints import JointPositionLimits
from servoqp.robot import RobotModel
from servoqp.tasks import ControlContext


@pytest.fixture(scope="module")
def talos():
    return RobotModel.from_example_robot_data("talos")


def by_formula(limits: JointPositionLimits, q: np.ndarray, nu: int):
    """``gain (q_min - q)``, ``gain (q_max - q)`` as written: ``gain q_min - gain q``."""
    lb, ub = [-math.inf] * nu, [math.inf] * nu
    spec = limits.limits
    for u, j, low, high in zip(
        spec.input_indices.tolist(), spec.configuration_indices.tolist(),
        spec.lower.tolist(), spec.upper.tolist(), strict=True,
    ):  # fmt: skip
        lb[u] = limits.gain * low - limits.gain * q[j]
        ub[u] = limits.gain * high - limits.gain * q[j]
    return np.array(lb), np.array(ub)


def test_the_compiled_bounds_are_the_formula_bitwise(talos):
    rng = np.random.default_rng(3)
    limits = JointPositionLimits.from_robot(talos, gain=37.5)
    q0 = talos.reference_configuration("half_sitting")
    for _ in range(200):
        q = q0.copy()
        q[7:] += rng.uniform(-0.5, 0.5, len(q) - 7)  # inside and beyond the limits
        bounds = limits.bounds(ControlContext.at(talos, q))
        lb, ub = by_formula(limits, q, talos.nu)
        np.testing.assert_array_equal(bounds.lb, lb)
        np.testing.assert_array_equal(bounds.ub, ub)
    assert np.isinf(bounds.lb[:6]).all()  # the free flyer: no limit


def test_a_configuration_that_is_a_strided_view_is_read_right(talos):
    limits = JointPositionLimits.from_robot(talos)
    q0 = talos.reference_configuration("half_sitting")
    table = np.repeat(q0[:, None], 2, axis=1)  # column 0: q0, a non-contiguous view
    context = ControlContext(talos, None, table[:, 0])
    expected = by_formula(limits, q0, talos.nu)
    bounds = limits.bounds(context)
    np.testing.assert_array_equal(bounds.lb, expected[0])
    np.testing.assert_array_equal(bounds.ub, expected[1])


def test_limits_of_another_robot_are_refused_by_joint_not_read_out_of_range(talos):
    from servoqp.exceptions import ConfigError

    panda = RobotModel.from_example_robot_data(
        "panda", locked_joints={"panda_finger_joint1": 0.0, "panda_finger_joint2": 0.0}
    )
    limits = JointPositionLimits.from_robot(talos)
    context = ControlContext.at(panda, panda.reference_configuration("default"))
    with pytest.raises(
        ConfigError,
        match=r"joint limits: .* is input \d+, coordinate \d+; this robot has 7 inputs",
    ):
        limits.bounds(context)
