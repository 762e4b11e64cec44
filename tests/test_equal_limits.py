"""URDF joints whose position limits are equal (lower == upper): unlimited or locked, said once."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest

from servoqp.config.loader import scenario_from_mapping
from servoqp.constraints import JointPositionLimits
from servoqp.exceptions import RobotDescriptionError
from servoqp.robot import EqualLimitsWarning, RobotModel
from servoqp.runs.runner import run_scenario
from servoqp.sim.scenario import build_scenario
from servoqp.tasks import ControlContext

pytest.importorskip("example_robot_data")


def test_equal_limits_are_unlimited_by_default_with_one_warning():
    with pytest.warns(
        EqualLimitsWarning, match=r"2 joint\(s\).*joint1 \(0\), joint2 \(0\)"
    ) as seen:
        robot = RobotModel.from_example_robot_data("double_pendulum")
    assert len(seen) == 1
    assert robot.nv == 2
    assert robot.position_limits().names == ()
    limits = JointPositionLimits.from_robot(robot)  # refused before: lower >= upper
    bounds = limits.bounds(ControlContext.at(robot, robot.neutral()))
    assert np.all(np.isinf(bounds.lb))
    assert np.all(np.isinf(bounds.ub))


def test_equal_limits_can_be_locked_where_the_urdf_puts_them():
    with pytest.warns(EqualLimitsWarning, match="locked there") as seen:
        robot = RobotModel.from_example_robot_data("centauro", equal_limits="locked")
    # one warning of servoqp's names them (another library may warn in the block too, once
    # per process: on a fresh machine, its first import in that test worker)
    assert sum(issubclass(w.category, EqualLimitsWarning) for w in seen) == 1
    names = [f"j_wheel_{i}" for i in range(1, 5)]
    assert all(name not in robot.joint_names for name in names)
    assert robot.locked_joints == dict.fromkeys(names, 0.0)
    JointPositionLimits.from_robot(robot)  # every other joint keeps its limits


def test_joints_locked_by_the_user_are_not_named():
    locked = {"joint1": 0.3, "joint2": -0.2}
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning at all
        robot = RobotModel.from_example_robot_data("double_pendulum", locked_joints=locked)
    assert robot.nv == 0
    assert robot.locked_joints == locked


def test_an_unknown_choice_is_refused():
    with pytest.raises(RobotDescriptionError, match="'unlimited' or 'locked'"):
        RobotModel.from_example_robot_data("double_pendulum", equal_limits="free")  # type: ignore[arg-type]


def test_a_scenario_runs_the_pendulum_with_its_joint_limits_constraint():
    """In YAML (robot.equal_limits): the pendulum's joints unlimited, a frame task, joint_limits."""
    data = {
        "name": "pendulum",
        "robot": {"type": "urdf", "example_robot_data": "double_pendulum"},
        "controller": {"law": "qp", "tasks": [
            {"type": "frame", "frame": "link2", "axes": ["y"], "gain": 2.0,
             "target": {"position": [0.0, 0.1, 0.0]}}],
            "constraints": [{"type": "joint_limits"}]},
        "simulation": {"duration": 3.0},
    }  # fmt: skip
    with pytest.warns(EqualLimitsWarning, match="treated as unlimited"):
        scenario = build_scenario(scenario_from_mapping(data, "pendulum.yaml"), Path.cwd())
    output = run_scenario(scenario)
    result, summary = output.result, output.summary
    assert summary["metrics"]["status"] == "completed"
    assert result.log["e_frame"][-1] < 0.01 * result.log["e_frame"][0]  # e^-6 at gain 2
